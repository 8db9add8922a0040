#include "server/lru_cache.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "server/content_hash.h"
#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

std::shared_ptr<const int> Value(int v) { return std::make_shared<const int>(v); }

TEST(LruCacheTest, SameIdReturnsSameEntry) {
  LruCache<int> cache("robot", 100);
  ASSERT_OK_AND_ASSIGN(auto a, cache.Insert("a", "A", Value(1), 10));
  ASSERT_OK_AND_ASSIGN(auto again, cache.Insert("a", "A", Value(2), 10));
  EXPECT_EQ(a.get(), again.get());
  EXPECT_EQ(*again, 1);
  EXPECT_EQ(cache.Stats().bytes, 10u);
}

TEST(LruCacheTest, EvictsLeastRecentlyUsedWhenOverBudget) {
  LruCache<int> cache("robot", 30);
  ASSERT_OK(cache.Insert("a", "A", Value(1), 10).status());
  ASSERT_OK(cache.Insert("b", "B", Value(2), 10).status());
  ASSERT_OK(cache.Insert("c", "C", Value(3), 10).status());
  ASSERT_OK(cache.Get("a").status());  // a is now newer than b
  ASSERT_OK(cache.Insert("d", "D", Value(4), 10).status());
  EXPECT_THAT(cache.Ids(), UnorderedElementsAre("a", "c", "d"));
  EXPECT_THAT(cache.Get("b"), StatusIs(absl::StatusCode::kNotFound, HasSubstr("was evicted")));
  EXPECT_THAT(cache.Get("zzz"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("unknown robot id 'zzz'")));
  const CacheStats stats = cache.Stats();
  EXPECT_EQ(stats.entries, 3u);
  EXPECT_EQ(stats.bytes, 30u);
  EXPECT_EQ(stats.evictions, 1u);
}

TEST(LruCacheTest, HeldEntriesAreNeverEvicted) {
  LruCache<int> cache("scene", 20);
  ASSERT_OK_AND_ASSIGN(auto held, cache.Insert("a", "A", Value(1), 10));
  ASSERT_OK(cache.Insert("b", "B", Value(2), 10).status());
  ASSERT_OK(cache.Insert("c", "C", Value(3), 10).status());  // over budget: b goes, a is held
  EXPECT_TRUE(cache.Contains("a"));
  EXPECT_FALSE(cache.Contains("b"));
  EXPECT_FALSE(cache.Evict("a"));
  EXPECT_EQ(cache.Entries().back().in_use + cache.Entries().front().in_use, 1u);
  held.reset();
  EXPECT_TRUE(cache.Evict("a"));
}

TEST(LruCacheTest, OversizeEntryIsResourceExhausted) {
  LruCache<int> cache("scene", 20);
  EXPECT_THAT(
      cache.Insert("big", "kitchen", Value(1), 21),
      StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("more than the cache budget")));
}

TEST(LruCacheTest, ConcurrentUseKeepsAccounting) {
  LruCache<int> cache("vkc", 50);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&cache, t] {
      for (int i = 0; i < 500; ++i) {
        const std::string id = std::to_string((t * 7 + i) % 13);
        auto got = cache.Insert(id, id, Value(i), 5);
        ASSERT_TRUE(got.ok());
        (void)cache.Get(std::to_string(i % 13));
      }
    });
  }
  for (auto& th : threads) th.join();
  const CacheStats stats = cache.Stats();
  EXPECT_LE(stats.bytes, 50u);
  EXPECT_EQ(stats.bytes, stats.entries * 5);
}

TEST(ContentIdTest, StableAndSeparated) {
  EXPECT_EQ(ContentId("robot", {"abc", "opts"}), ContentId("robot", {"abc", "opts"}));
  EXPECT_NE(ContentId("robot", {"ab", "c"}), ContentId("robot", {"a", "bc"}));
  EXPECT_NE(ContentId("robot", {"abc"}), ContentId("scene", {"abc"}));
  EXPECT_THAT(ContentId("robot", {"x"}), ::testing::MatchesRegex("robot-[0-9a-f]{32}"));
}

}  // namespace
}  // namespace automoma::server
