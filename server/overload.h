#pragma once
// Load shedding, as Triton and TF Serving do it: bounded queues and a
// bounded number of calls in flight, and beyond them UNAVAILABLE with a
// retry hint rather than an unbounded wait. UNAVAILABLE (not
// RESOURCE_EXHAUSTED) because the call itself is fine and the same request
// succeeds later or on another replica: it is the code clients and gRPC's
// retry policy retry. The hint travels as an absl::Status payload from the
// core to the handler, which sends it as gRPC's standard
// "grpc-retry-pushback-ms" trailer (gRFC A6).

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/numbers.h"

namespace automoma::server {

inline constexpr char kRetryPushbackPayload[] = "type.automoma.dev/retry-pushback-ms";
inline constexpr char kRetryPushbackTrailer[] = "grpc-retry-pushback-ms";

/// UNAVAILABLE carrying a retry hint (ms, clamped to [1, 60000]).
inline absl::Status Overloaded(const std::string& message, int64_t retry_after_ms) {
  absl::Status status = absl::UnavailableError(message);
  status.SetPayload(kRetryPushbackPayload,
                    absl::Cord(std::to_string(std::clamp<int64_t>(retry_after_ms, 1, 60000))));
  return status;
}

/// The retry hint of an Overloaded status, if any.
inline std::optional<int64_t> RetryPushbackMs(const absl::Status& status) {
  const auto payload = status.GetPayload(kRetryPushbackPayload);  // absl::optional<absl::Cord>
  int64_t ms = 0;
  if (!payload || !absl::SimpleAtoi(std::string(*payload), &ms)) return std::nullopt;
  return ms;
}

}  // namespace automoma::server
