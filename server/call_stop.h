#pragma once
// How a batched client call stops (internal to the dispatch files): each
// call latches its own stop; the engine call serving a batch stops when all
// of its calls have.

#include <atomic>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "engine/common/stop.h"

namespace automoma::server {

// Latches the stop of a batched call: once its deadline passes or its client
// goes away it stays stopped, and says which of the two it was.
struct CallStopLatch {
  bool Stopped(const StopCondition& stop) {
    if (stopped.load(std::memory_order_relaxed)) return true;
    if (stop.Cancelled()) {
      client_cancelled = true;
      stopped = true;
    } else if (stop.Expired()) {
      stopped = true;
    }
    return stopped.load(std::memory_order_relaxed);
  }
  absl::Status Status(const char* rpc, size_t num_items, const char* what) const {
    if (client_cancelled)
      return absl::CancelledError(absl::StrCat(rpc, " was cancelled by the client"));
    return absl::DeadlineExceededError(
        absl::StrCat(rpc, " deadline passed before its ", num_items, " ", what));
  }

  std::atomic<bool> stopped{false};  // also the batcher's cancel flag for the call's items
  std::atomic<bool> client_cancelled{false};
};

// The stop of one engine call serving several client calls: it stops once
// every call has stopped (each by its own deadline or cancel), and at the
// latest of their deadlines when all have one.
template <typename CallState>
StopCondition BatchStop(const std::vector<CallState*>& calls) {
  StopCondition stop;
  bool all_have_deadlines = true;
  for (const CallState* c : calls) {
    if (!c->call.stop.deadline) {
      all_have_deadlines = false;
    } else if (!stop.deadline || *stop.deadline < *c->call.stop.deadline) {
      stop.deadline = c->call.stop.deadline;
    }
  }
  if (!all_have_deadlines) stop.deadline.reset();
  stop.callback = [calls] {
    for (CallState* c : calls) {
      if (!c->Stopped()) return false;
    }
    return true;
  };
  return stop;
}

}  // namespace automoma::server
