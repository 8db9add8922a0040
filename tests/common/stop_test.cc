#include "engine/common/stop.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace automoma {
namespace {

using Clock = std::chrono::steady_clock;

TEST(StopCondition, DefaultNeverStops) {
  const StopCondition never;
  EXPECT_EQ(never.Check(), StopReason::kNone);
  EXPECT_EQ(never.RemainingSeconds(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(never.WithBudget(std::numeric_limits<double>::infinity()).deadline.has_value());
  EXPECT_FALSE(never.WithBudget(std::nan("")).deadline.has_value());
}

TEST(StopCondition, BudgetsAndDeadlinesOnlyTighten) {
  const StopCondition one_hour = StopCondition{}.WithBudget(3600.0);
  ASSERT_TRUE(one_hour.deadline.has_value());
  EXPECT_NEAR(one_hour.RemainingSeconds(), 3600.0, 1.0);
  // A longer budget or a later deadline keeps the earlier one.
  EXPECT_EQ(one_hour.WithBudget(7200.0).deadline, one_hour.deadline);
  EXPECT_EQ(one_hour.WithDeadline(*one_hour.deadline + std::chrono::hours(1)).deadline,
            one_hour.deadline);
  EXPECT_EQ(one_hour.WithDeadline(std::nullopt).deadline, one_hour.deadline);
  // A shorter one wins; zero and negative budgets stop at once.
  EXPECT_LT(one_hour.WithBudget(1.0).RemainingSeconds(), 2.0);
  EXPECT_EQ(one_hour.WithBudget(0.0).Check(), StopReason::kTimedOut);
  EXPECT_EQ(one_hour.WithBudget(-5.0).Check(), StopReason::kTimedOut);
  // Huge budgets do not overflow the clock.
  EXPECT_EQ(StopCondition{}.WithBudget(1e300).Check(), StopReason::kNone);
  EXPECT_EQ(StopCondition{}.WithBudget(-1e300).Check(), StopReason::kTimedOut);
}

TEST(StopCondition, FlagsAndCallbacksCombine) {
  std::atomic<bool> a{false}, b{false};
  bool c = false;
  const StopCondition s =
      StopCondition{}.WithFlag(&a).WithFlag(&b).WithCallback([&c] { return c; });
  EXPECT_EQ(s.flag, &a);  // the first flag keeps the cheap check
  EXPECT_EQ(s.Check(), StopReason::kNone);
  b = true;
  EXPECT_EQ(s.Check(), StopReason::kCancelled);
  b = false;
  c = true;
  EXPECT_EQ(s.Check(), StopReason::kCancelled);
  c = false;
  a = true;
  EXPECT_EQ(s.Check(), StopReason::kCancelled);
  // Cancel wins over an expired deadline.
  EXPECT_EQ(s.WithBudget(0.0).Check(), StopReason::kCancelled);
  a = false;
  EXPECT_EQ(s.WithBudget(0.0).Check(), StopReason::kTimedOut);
  EXPECT_EQ(s.WithFlag(nullptr).callback != nullptr, true);
}

TEST(StopPoller, LatchesTheFirstReasonForEveryThread) {
  std::atomic<bool> flag{false};
  const StopCondition s = StopCondition{}.WithFlag(&flag);
  std::atomic<int> latch{0};
  std::vector<std::thread> threads;
  std::atomic<int> stopped{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      StopPoller poller(s, &latch);
      while (!poller.ShouldStop()) std::this_thread::yield();
      ++stopped;
    });
  }
  flag = true;
  for (auto& t : threads) t.join();
  EXPECT_EQ(stopped.load(), 4);
  EXPECT_EQ(LatchedReason(latch), StopReason::kCancelled);
  // Latched: a later poller stops even though the flag is cleared.
  flag = false;
  StopPoller late(s, &latch);
  EXPECT_TRUE(late.ShouldStop());
}

TEST(StopPoller, SeesDeadlinesAndCallbacksWithinTheirStrides) {
  std::atomic<int> latch{0};
  const StopCondition past = StopCondition{}.WithBudget(-1.0);
  StopPoller p(past, &latch);
  EXPECT_TRUE(p.ShouldStop());  // the first call reads the clock
  EXPECT_EQ(LatchedReason(latch), StopReason::kTimedOut);

  std::atomic<int> latch2{0};
  int calls = 0;
  const StopCondition cb = StopCondition{}.WithCallback([&calls] { return ++calls > 1; });
  StopPoller q(cb, &latch2);
  int polls = 0;
  while (!q.ShouldStop()) ++polls;
  EXPECT_EQ(polls, 64);  // callback at poll 0 (false) and poll 64 (true)
  EXPECT_EQ(LatchedReason(latch2), StopReason::kCancelled);
}

}  // namespace
}  // namespace automoma
