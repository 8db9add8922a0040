#pragma once
// Status propagation helpers. Debian 12's Abseil (20220623) has no
// ABSL_RETURN_IF_ERROR / ABSL_ASSIGN_OR_RETURN, so the project keeps one pair here.

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define AUTOMOMA_STATUS_CONCAT_INNER_(a, b) a##b
#define AUTOMOMA_STATUS_CONCAT_(a, b) AUTOMOMA_STATUS_CONCAT_INNER_(a, b)

/// Evaluates `expr` (an absl::Status); returns it from the caller if not OK.
#define AUTOMOMA_RETURN_IF_ERROR(expr)                   \
  do {                                                   \
    const ::absl::Status automoma_status_ = (expr);      \
    if (!automoma_status_.ok()) return automoma_status_; \
  } while (0)

/// `AUTOMOMA_ASSIGN_OR_RETURN(auto x, Foo());` evaluates a StatusOr<T>,
/// returns its status from the caller on error, else moves the value into `lhs`.
#define AUTOMOMA_ASSIGN_OR_RETURN(lhs, expr) \
  AUTOMOMA_ASSIGN_OR_RETURN_IMPL_(AUTOMOMA_STATUS_CONCAT_(automoma_statusor_, __LINE__), lhs, expr)

#define AUTOMOMA_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                                    \
  if (!statusor.ok()) return std::move(statusor).status();   \
  lhs = std::move(statusor).value()
