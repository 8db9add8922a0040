#pragma once
// GoogleTest matchers for absl::Status / absl::StatusOr (Debian 12's Abseil ships none).
//   EXPECT_THAT(status, IsOk());
//   EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 3")));

#include <gmock/gmock.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace automoma::testing {

inline const absl::Status& GetStatus(const absl::Status& s) { return s; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& s) {
  return s.status();
}

MATCHER(IsOk, "is OK") {
  const absl::Status& s = GetStatus(arg);
  if (!s.ok()) *result_listener << "status is " << s;
  return s.ok();
}

MATCHER_P2(StatusIs, code, message_matcher,
           "has code " + std::string(absl::StatusCodeToString(code))) {
  const absl::Status& s = GetStatus(arg);
  *result_listener << "status is " << s;
  return s.code() == code &&
         ::testing::ExplainMatchResult(message_matcher, std::string(s.message()), result_listener);
}

}  // namespace automoma::testing

/// ASSERT that a StatusOr is OK and move its value into `lhs`.
#define ASSERT_OK_AND_ASSIGN(lhs, expr)                        \
  auto AUTOMOMA_TEST_CONCAT_(statusor_, __LINE__) = (expr);    \
  ASSERT_TRUE(AUTOMOMA_TEST_CONCAT_(statusor_, __LINE__).ok()) \
      << AUTOMOMA_TEST_CONCAT_(statusor_, __LINE__).status();  \
  lhs = std::move(AUTOMOMA_TEST_CONCAT_(statusor_, __LINE__)).value()
#define AUTOMOMA_TEST_CONCAT_INNER_(a, b) a##b
#define AUTOMOMA_TEST_CONCAT_(a, b) AUTOMOMA_TEST_CONCAT_INNER_(a, b)
#define ASSERT_OK(expr) ASSERT_THAT((expr), ::automoma::testing::IsOk())
#define EXPECT_OK(expr) EXPECT_THAT((expr), ::automoma::testing::IsOk())
