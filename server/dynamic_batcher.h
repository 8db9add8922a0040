#pragma once
// Dynamic batching, as inference servers do it: items from concurrent calls
// that share a context (same kind of work on the same cached model) wait in
// one queue and are solved together, up to `max_batch_size` items or until
// the oldest has waited `max_wait`, on a fixed pool of worker threads.
//
//   DynamicBatcher<IkGoal, IkResult> batcher(options, solve_batch);
//   batcher.Submit("vkc-1f…", goals, cancel_flag, [](std::vector<IkResult> r) { … });
//
// Results go back to each caller in the order of its items. A full queue
// sheds load: Submit answers UNAVAILABLE with a retry hint (overload.h), the
// time the workers need to drain the queue at the measured per-item speed. A call whose cancel flag is set
// (client cancel or deadline) is dropped from batches that have not started
// and its items are marked cancelled for the solver to skip; the other items
// of a batch are unaffected.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "server/overload.h"

namespace automoma::server {

struct BatcherOptions {
  int max_batch_size = 64;                   // items per solver call
  std::chrono::microseconds max_wait{2000};  // oldest item's wait before a partial batch runs
  int max_queued_items = 65536;              // across all contexts
  int num_workers = 2;
  bool enabled = true;  // false: every call is solved on its own (for benchmarks)
};

/// What the solver sees of one item.
template <typename Item>
struct BatchItem {
  const Item* item;
  const std::atomic<bool>* cancelled;  // the owning call's flag
};

/// Observations for metrics (called on worker threads).
struct BatcherObserver {
  std::function<void(int batch_size)> on_batch;
  std::function<void(double queue_wait_s)> on_queue_wait;
  std::function<void(int queued_items)> on_queue_depth;
  std::function<void(int busy_workers)> on_busy_workers;
};

template <typename Item, typename Result>
class DynamicBatcher {
 public:
  /// Solves one batch: results[i] for items[i]. Called on a worker thread
  /// with items that all share `context`.
  using SolveFn =
      std::function<void(const std::string& context, std::span<const BatchItem<Item>> items,
                         std::span<Result> results)>;
  using DoneFn = std::function<void(std::vector<Result>)>;

  DynamicBatcher(BatcherOptions options, SolveFn solve, BatcherObserver observer = {})
      : options_(options), solve_(std::move(solve)), observer_(std::move(observer)) {
    for (int i = 0; i < std::max(1, options_.num_workers); ++i)
      workers_.emplace_back([this] { WorkerLoop(); });
  }

  ~DynamicBatcher() {
    {
      std::lock_guard lock(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (auto& w : workers_) w.join();
  }

  /// Queues one call's items. `done` runs exactly once, on a worker thread,
  /// with one result per item, after the last of its items is solved.
  /// `cancelled` must outlive the call (the handler owns it).
  absl::Status Submit(const std::string& context, std::vector<Item> items,
                      const std::atomic<bool>* cancelled, DoneFn done) {
    auto call = std::make_shared<Call>();
    call->items = std::move(items);
    call->results.resize(call->items.size());
    call->remaining = call->items.size();
    call->cancelled = cancelled;
    call->done = std::move(done);
    if (call->items.empty()) {
      call->done({});
      return absl::OkStatus();
    }
    {
      std::lock_guard lock(mu_);
      if (queued_items_ + static_cast<int>(call->items.size()) > options_.max_queued_items) {
        const int64_t retry_ms = RetryAfterMsLocked();
        return Overloaded(
            absl::StrCat("server overloaded: ", queued_items_, " items queued, ",
                         call->items.size(), " more do not fit (max_queued_items = ",
                         options_.max_queued_items, "); retry after ~", retry_ms, " ms"),
            retry_ms);
      }
      auto& queue = queues_[context];
      const auto now = Clock::now();
      for (size_t i = 0; i < call->items.size(); ++i) queue.push_back(Slot{call, i, now});
      queued_items_ += call->items.size();
      if (observer_.on_queue_depth) observer_.on_queue_depth(queued_items_);
    }
    cv_.notify_all();
    return absl::OkStatus();
  }

  int queued_items() {
    std::lock_guard lock(mu_);
    return queued_items_;
  }

  /// Time (ms) the workers need to solve what is queued at the measured
  /// per-item speed (100 ms before anything was solved).
  int64_t RetryAfterMs() {
    std::lock_guard lock(mu_);
    return RetryAfterMsLocked();
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Call {
    std::vector<Item> items;
    std::vector<Result> results;
    std::atomic<size_t> remaining{0};
    const std::atomic<bool>* cancelled = nullptr;
    DoneFn done;
  };
  struct Slot {
    std::shared_ptr<Call> call;
    size_t index;
    Clock::time_point enqueued;
  };

  int64_t RetryAfterMsLocked() const {
    if (item_seconds_ <= 0) return 100;
    const double s = item_seconds_ * queued_items_ / std::max(1, options_.num_workers);
    return std::clamp<int64_t>(static_cast<int64_t>(s * 1000.0 + 0.5), 1, 60000);
  }

  // Picks the context whose batch is ready: full, or its oldest item waited
  // max_wait (or batching is off). Returns false and the time to wait otherwise.
  bool PickReady(std::string& context, Clock::time_point& wake) {
    const auto now = Clock::now();
    wake = Clock::time_point::max();
    Clock::time_point oldest = Clock::time_point::max();
    bool found = false;
    for (auto& [key, queue] : queues_) {
      if (queue.empty()) continue;
      const auto due = queue.front().enqueued + options_.max_wait;
      const bool ready = !options_.enabled ||
                         static_cast<int>(queue.size()) >= options_.max_batch_size || due <= now;
      if (ready && queue.front().enqueued < oldest) {
        oldest = queue.front().enqueued;
        context = key;
        found = true;
      }
      wake = std::min(wake, due);
    }
    return found;
  }

  void WorkerLoop() {
    std::vector<Slot> batch;
    std::vector<BatchItem<Item>> view;
    std::vector<Result> results;
    for (;;) {
      std::string context;
      {
        std::unique_lock lock(mu_);
        for (;;) {
          Clock::time_point wake;
          if (PickReady(context, wake)) break;
          if (stopping_ && queued_items_ == 0) return;
          if (wake == Clock::time_point::max())
            cv_.wait(lock);
          else
            cv_.wait_until(lock, wake);
        }
        auto& queue = queues_[context];
        // Without batching a call's items still travel together (one call = one batch).
        const size_t limit =
            options_.enabled ? options_.max_batch_size : queue.front().call->items.size();
        batch.clear();
        const Call* first_call = queue.front().call.get();
        while (!queue.empty() && batch.size() < limit) {
          if (!options_.enabled && queue.front().call.get() != first_call) break;
          batch.push_back(std::move(queue.front()));
          queue.pop_front();
        }
        if (queue.empty()) queues_.erase(context);
        queued_items_ -= batch.size();
        ++busy_;
        if (observer_.on_queue_depth) observer_.on_queue_depth(queued_items_);
        if (observer_.on_busy_workers) observer_.on_busy_workers(busy_);
      }
      const auto start = Clock::now();
      view.clear();
      for (const auto& slot : batch) {
        view.push_back({&slot.call->items[slot.index], slot.call->cancelled});
        if (observer_.on_queue_wait)
          observer_.on_queue_wait(std::chrono::duration<double>(start - slot.enqueued).count());
      }
      if (observer_.on_batch) observer_.on_batch(static_cast<int>(batch.size()));
      results.assign(batch.size(), Result{});
      solve_(context, view, results);
      for (size_t i = 0; i < batch.size(); ++i) {
        Call& call = *batch[i].call;
        call.results[batch[i].index] = std::move(results[i]);
        if (call.remaining.fetch_sub(1) == 1) call.done(std::move(call.results));
      }
      const double per_item =
          std::chrono::duration<double>(Clock::now() - start).count() / batch.size();
      batch.clear();  // drop call references before sleeping
      {
        std::lock_guard lock(mu_);
        // Moving average of the solve time per item, for the retry hint.
        item_seconds_ = item_seconds_ <= 0 ? per_item : 0.8 * item_seconds_ + 0.2 * per_item;
        --busy_;
        if (observer_.on_busy_workers) observer_.on_busy_workers(busy_);
      }
    }
  }

  BatcherOptions options_;
  SolveFn solve_;
  BatcherObserver observer_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, std::deque<Slot>> queues_;
  int queued_items_ = 0;
  int busy_ = 0;
  double item_seconds_ = 0;  // moving average of solve time per item
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace automoma::server
