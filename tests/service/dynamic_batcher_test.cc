#include "server/dynamic_batcher.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <future>

#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::StatusIs;
using namespace std::chrono_literals;

// Doubles each item and records the batch sizes it saw.
struct Recorder {
  std::mutex mu;
  std::vector<int> batch_sizes;
  std::vector<std::string> contexts;
  std::atomic<int> skipped{0};
  void Solve(const std::string& context, std::span<const BatchItem<int>> items,
             std::span<int> results) {
    {
      std::lock_guard lock(mu);
      batch_sizes.push_back(items.size());
      contexts.push_back(context);
    }
    for (size_t i = 0; i < items.size(); ++i) {
      if (items[i].cancelled && items[i].cancelled->load()) {
        ++skipped;
        results[i] = -1;
        continue;
      }
      results[i] = *items[i].item * 2;
    }
  }
};

std::future<std::vector<int>> SubmitAsync(DynamicBatcher<int, int>& batcher, const std::string& ctx,
                                          std::vector<int> items,
                                          const std::atomic<bool>* cancelled = nullptr) {
  auto promise = std::make_shared<std::promise<std::vector<int>>>();
  auto future = promise->get_future();
  EXPECT_OK(batcher.Submit(ctx, std::move(items), cancelled,
                           [promise](std::vector<int> r) { promise->set_value(std::move(r)); }));
  return future;
}

TEST(DynamicBatcherTest, ConcurrentCallsShareBatchesAndGetTheirOwnResultsInOrder) {
  Recorder recorder;
  // A wait far longer than the test: only a full batch can start the solver.
  BatcherOptions options{.max_batch_size = 16, .max_wait = 3600s, .num_workers = 1};
  DynamicBatcher<int, int> batcher(
      options, [&](auto& c, auto items, auto results) { recorder.Solve(c, items, results); });
  std::vector<std::future<std::vector<int>>> futures;
  for (int call = 0; call < 8; ++call)
    futures.push_back(SubmitAsync(batcher, "model-a", {call * 10, call * 10 + 1}));
  for (int call = 0; call < 8; ++call) {
    EXPECT_THAT(futures[call].get(), ::testing::ElementsAre(call * 20, call * 20 + 2));
  }
  // 16 items from 8 calls in one context: exactly one full batch.
  EXPECT_THAT(recorder.batch_sizes, ::testing::ElementsAre(16));
}

TEST(DynamicBatcherTest, ContextsAreNeverMixed) {
  Recorder recorder;
  BatcherOptions options{.max_batch_size = 100, .max_wait = 5ms, .num_workers = 2};
  DynamicBatcher<int, int> batcher(options, [&](auto& c, auto items, auto results) {
    for (const auto& it : items) EXPECT_EQ((*it.item) % 2 == 0, c == "even");
    recorder.Solve(c, items, results);
  });
  auto a = SubmitAsync(batcher, "even", {0, 2, 4});
  auto b = SubmitAsync(batcher, "odd", {1, 3});
  EXPECT_THAT(a.get(), ::testing::ElementsAre(0, 4, 8));
  EXPECT_THAT(b.get(), ::testing::ElementsAre(2, 6));
}

TEST(DynamicBatcherTest, PartialBatchRunsAfterMaxWait) {
  Recorder recorder;
  BatcherOptions options{.max_batch_size = 1000, .max_wait = 20ms, .num_workers = 1};
  DynamicBatcher<int, int> batcher(
      options, [&](auto& c, auto items, auto results) { recorder.Solve(c, items, results); });
  auto f = SubmitAsync(batcher, "m", {1, 2, 3});
  ASSERT_EQ(f.wait_for(5s),
            std::future_status::ready);  // far fewer than 1000 items: the wait releases them
  EXPECT_THAT(f.get(), ::testing::ElementsAre(2, 4, 6));
}

TEST(DynamicBatcherTest, LargeCallsAreSplitIntoMaxSizeBatches) {
  Recorder recorder;
  BatcherOptions options{.max_batch_size = 8, .max_wait = 1ms, .num_workers = 2};
  DynamicBatcher<int, int> batcher(
      options, [&](auto& c, auto items, auto results) { recorder.Solve(c, items, results); });
  std::vector<int> items(50);
  for (int i = 0; i < 50; ++i) items[i] = i;
  auto f = SubmitAsync(batcher, "m", items);
  const auto results = f.get();
  for (int i = 0; i < 50; ++i) EXPECT_EQ(results[i], 2 * i);
  for (int s : recorder.batch_sizes) EXPECT_LE(s, 8);
}

TEST(DynamicBatcherTest, FullQueueIsUnavailableWithARetryHint) {
  std::promise<void> release;
  auto gate = release.get_future().share();
  BatcherOptions options{
      .max_batch_size = 4, .max_wait = 0ms, .max_queued_items = 10, .num_workers = 1};
  DynamicBatcher<int, int> batcher(options, [gate](auto&, auto, auto) { gate.wait(); });
  std::atomic<int> done{0};
  auto count = [&done](std::vector<int>) { ++done; };
  ASSERT_OK(batcher.Submit("m", std::vector<int>(4, 1), nullptr, count));
  while (batcher.queued_items() > 0)
    std::this_thread::sleep_for(1ms);  // the worker took them and blocks
  ASSERT_OK(batcher.Submit("m", std::vector<int>(10, 1), nullptr, count));
  const absl::Status full = batcher.Submit("m", std::vector<int>(1, 1), nullptr, count);
  EXPECT_THAT(full,
              StatusIs(absl::StatusCode::kUnavailable,
                       ::testing::HasSubstr("server overloaded: 10 items queued, 1 more do "
                                            "not fit (max_queued_items = 10); retry after ~")));
  // Nothing solved yet: the default hint.
  EXPECT_EQ(RetryPushbackMs(full), std::optional<int64_t>(100));
  release.set_value();
  while (done.load() < 2) std::this_thread::sleep_for(1ms);
}

TEST(DynamicBatcherTest, CancelledCallsAreSkippedOthersUnaffected) {
  Recorder recorder;
  BatcherOptions options{.max_batch_size = 64, .max_wait = 30ms, .num_workers = 1};
  DynamicBatcher<int, int> batcher(
      options, [&](auto& c, auto items, auto results) { recorder.Solve(c, items, results); });
  std::atomic<bool> cancelled{true}, live{false};
  auto dead = SubmitAsync(batcher, "m", {5, 6}, &cancelled);
  auto alive = SubmitAsync(batcher, "m", {7}, &live);
  EXPECT_THAT(dead.get(), ::testing::ElementsAre(-1, -1));
  EXPECT_THAT(alive.get(), ::testing::ElementsAre(14));
  EXPECT_EQ(recorder.skipped.load(), 2);
}

TEST(DynamicBatcherTest, DisabledBatchingSolvesEachCallAlone) {
  Recorder recorder;
  BatcherOptions options{
      .max_batch_size = 64, .max_wait = 50ms, .num_workers = 1, .enabled = false};
  DynamicBatcher<int, int> batcher(
      options, [&](auto& c, auto items, auto results) { recorder.Solve(c, items, results); });
  std::vector<std::future<std::vector<int>>> futures;
  for (int call = 0; call < 5; ++call) futures.push_back(SubmitAsync(batcher, "m", {call, call}));
  for (auto& f : futures) f.get();
  EXPECT_THAT(recorder.batch_sizes, ::testing::Each(2));
}

}  // namespace
}  // namespace automoma::server
