#pragma once
// StopCondition: when a long computation must give up. One value passed from
// the RPC handler down to the solver loops (OMPL's PlannerTerminationCondition
// is the model), so that a client's cancel or deadline reaches the innermost
// iteration directly, with no watcher thread in between.
//
// It is three optional signals:
//   flag      an atomic the owner sets (a batch's "every call stopped" latch,
//             a job's cancel button): checked on every poll, one relaxed load;
//   deadline  an absolute steady-clock time (the gRPC deadline, a budget);
//   callback  polled less often, for a signal only the caller can read
//             (grpc::ServerContext::IsCancelled, a set of calls).
// Every layer may tighten it (WithBudget, WithDeadline, WithFlag) and none can
// loosen it: budgets of nested stages are min-merged with the caller's.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

namespace automoma {

enum class StopReason { kNone = 0, kCancelled = 1, kTimedOut = 2 };

struct StopCondition {
  using Clock = std::chrono::steady_clock;

  const std::atomic<bool>* flag = nullptr;
  std::optional<Clock::time_point> deadline;
  std::function<bool()> callback;

  /// The same condition that also stops `seconds` from now. A non-finite
  /// budget (∞, the "no budget" value of every options struct) adds nothing;
  /// zero or negative stops at once.
  [[nodiscard]] StopCondition WithBudget(double seconds) const {
    if (!std::isfinite(seconds)) return *this;
    const auto end = Clock::now() +
                     std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                         std::clamp(seconds, -1e9, 1e9)));  // clamp: no overflow of the tick count
    return WithDeadline(end);
  }

  /// The same condition with the earlier of its deadline and `at` (unset: unchanged).
  [[nodiscard]] StopCondition WithDeadline(std::optional<Clock::time_point> at) const {
    StopCondition s = *this;
    if (at.has_value()) s.deadline = s.deadline.has_value() ? std::min(*s.deadline, *at) : *at;
    return s;
  }

  /// The same condition that also stops when `other` is set (null: unchanged).
  /// A second flag joins the callback, so the first keeps its cheap check.
  [[nodiscard]] StopCondition WithFlag(const std::atomic<bool>* other) const {
    StopCondition s = *this;
    if (other == nullptr) return s;
    if (s.flag == nullptr) {
      s.flag = other;
    } else {
      s.callback = [previous = std::move(s.callback), other] {
        return other->load(std::memory_order_relaxed) || (previous && previous());
      };
    }
    return s;
  }

  /// The same condition that also stops when `also` returns true.
  [[nodiscard]] StopCondition WithCallback(std::function<bool()> also) const {
    StopCondition s = *this;
    if (!also) return s;
    if (!s.callback) {
      s.callback = std::move(also);
    } else {
      s.callback = [previous = std::move(s.callback), also = std::move(also)] {
        return also() || previous();
      };
    }
    return s;
  }

  [[nodiscard]] bool Cancelled() const {
    return (flag != nullptr && flag->load(std::memory_order_relaxed)) || (callback && callback());
  }
  [[nodiscard]] bool Expired() const { return deadline.has_value() && Clock::now() >= *deadline; }

  /// Why it should stop now (cancel wins over the deadline), or kNone.
  [[nodiscard]] StopReason Check() const {
    if (Cancelled()) return StopReason::kCancelled;
    if (Expired()) return StopReason::kTimedOut;
    return StopReason::kNone;
  }
  [[nodiscard]] bool ShouldStop() const { return Check() != StopReason::kNone; }

  /// Seconds to the deadline (∞ without one; may be negative).
  [[nodiscard]] double RemainingSeconds() const {
    if (!deadline.has_value()) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(*deadline - Clock::now()).count();
  }
};

/// Polls a StopCondition from a hot loop at a cost of one or two relaxed
/// loads per call: the flag on every call, the clock every 8th call and the
/// callback every 64th. The first poller (of any thread) that sees a stop
/// records why in the shared `latch`; every poller sharing it stops at its
/// next call. One poller per thread; the latch is shared.
class StopPoller {
 public:
  StopPoller(const StopCondition& stop, std::atomic<int>* latch) : stop_(stop), latch_(latch) {}

  bool ShouldStop() {
    if (latch_->load(std::memory_order_relaxed) != 0) return true;
    if (stop_.flag != nullptr && stop_.flag->load(std::memory_order_relaxed))
      return Latch(StopReason::kCancelled);
    const unsigned c = counter_++;
    if ((c & 7u) == 0 && stop_.Expired()) return Latch(StopReason::kTimedOut);
    if ((c & 63u) == 0 && stop_.callback && stop_.callback()) return Latch(StopReason::kCancelled);
    return false;
  }

 private:
  bool Latch(StopReason reason) {
    int expected = 0;
    latch_->compare_exchange_strong(expected, static_cast<int>(reason));
    return true;
  }

  const StopCondition& stop_;
  std::atomic<int>* latch_;
  unsigned counter_ = 0;
};

/// The reason a shared latch recorded.
inline StopReason LatchedReason(const std::atomic<int>& latch) {
  return static_cast<StopReason>(latch.load(std::memory_order_relaxed));
}

}  // namespace automoma
