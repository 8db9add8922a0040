// CacheBudget (server/memory_budget.h): one budget over several caches —
// the global least-recently-used order across kinds, held entries never
// evicted, derived entries dropped with their sources — the accounting
// behind ServerCore's caches (memory_budget_test.cc drives those).
#include "server/memory_budget.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "server/derived_cache.h"
#include "server/lru_cache.h"
#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

std::shared_ptr<const int> Value(int v) { return std::make_shared<const int>(v); }

TEST(CacheBudgetTest, OneBudgetOverAllKindsEvictsTheGloballyOldest) {
  CacheBudget budget(30);
  LruCache<int> robots("robot", &budget);
  LruCache<int> scenes("scene", &budget);
  ASSERT_OK(robots.Insert("r1", "R1", Value(1), 10).status());
  ASSERT_OK(scenes.Insert("s1", "S1", Value(2), 10).status());
  ASSERT_OK(robots.Insert("r2", "R2", Value(3), 10).status());
  ASSERT_OK(robots.Get("r1").status());  // r1 now newer than s1 and r2
  // A budget per kind would hold 30 + 30 bytes; one budget holds 30: the
  // globally oldest entry (s1, another kind) makes room.
  ASSERT_OK(scenes.Insert("s2", "S2", Value(4), 10).status());
  EXPECT_THAT(robots.Ids(), UnorderedElementsAre("r1", "r2"));
  EXPECT_THAT(scenes.Ids(), UnorderedElementsAre("s2"));
  EXPECT_EQ(budget.used_bytes(), 30u);
  EXPECT_EQ(robots.Stats().bytes + scenes.Stats().bytes, 30u);
  EXPECT_EQ(scenes.Stats().evictions, 1u);
  EXPECT_THAT(scenes.Get("s1"), StatusIs(absl::StatusCode::kNotFound, HasSubstr("was evicted")));
  ASSERT_OK(robots.Insert("r3", "R3", Value(5), 10).status());  // r2 is now the oldest
  EXPECT_THAT(robots.Ids(), UnorderedElementsAre("r1", "r3"));
  EXPECT_LE(budget.peak_bytes(), 30u);
}

TEST(CacheBudgetTest, HeldEntriesAreNeverEvictedAndAFullHeldBudgetRefuses) {
  CacheBudget budget(20);
  LruCache<int> robots("robot", &budget);
  LruCache<int> scenes("scene", &budget);
  ASSERT_OK_AND_ASSIGN(auto a, robots.Insert("a", "A", Value(1), 10));
  ASSERT_OK_AND_ASSIGN(auto b, scenes.Insert("b", "B", Value(2), 10));
  EXPECT_EQ(budget.held_bytes(), 20u);
  EXPECT_THAT(scenes.Insert("c", "kitchen", Value(3), 10),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("held by calls in flight")));
  EXPECT_TRUE(robots.Contains("a"));
  EXPECT_TRUE(scenes.Contains("b"));
  EXPECT_EQ(budget.used_bytes(), 20u);
  // MakeRoom (before a build) refuses the same way, evicting nothing.
  EXPECT_THAT(budget.MakeRoom(5, "scene 'x' needs ~5 B"),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("scene 'x' needs")));
  a.reset();
  ASSERT_OK(budget.MakeRoom(5, "scene 'x'"));
  EXPECT_FALSE(robots.Contains("a"));
  EXPECT_TRUE(scenes.Contains("b"));
  EXPECT_EQ(budget.used_bytes(), 10u);
  EXPECT_THAT(
      budget.MakeRoom(21, "scene 'huge' needs ~21 B"),
      StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("more than the cache budget")));
}

TEST(CacheBudgetTest, DerivedEntriesCountAndGoWithTheirSources) {
  CacheBudget budget(100);
  LruCache<int> models("vkc", &budget);
  LruCache<int> scenes("scene", &budget);
  DerivedCache<int, int, int> contexts("planning_context", &budget);
  ASSERT_OK_AND_ASSIGN(auto model, models.Insert("vkc-1", "M", Value(1), 10));
  ASSERT_OK_AND_ASSIGN(auto scene, scenes.Insert("scene-1", "S", Value(2), 20));
  ASSERT_OK_AND_ASSIGN(auto scene2, scenes.Insert("scene-2", "S2", Value(3), 20));
  ASSERT_OK_AND_ASSIGN(auto context, contexts.Insert("vkc-1|scene-1|", "C1", Value(4), 30,
                                                     {"vkc-1", "scene-1"}, model, scene));
  ASSERT_OK(
      contexts.Insert("vkc-1|scene-2|", "C2", Value(5), 15, {"vkc-1", "scene-2"}, model, scene2)
          .status());
  EXPECT_EQ(budget.used_bytes(), 95u);
  EXPECT_EQ(contexts.Find("vkc-1|scene-1|", model, scene), context);
  EXPECT_EQ(contexts.Find("vkc-1|scene-1|", model, scene2), nullptr);  // other sources: a miss
  const std::weak_ptr<const int> watch = context;
  context.reset();
  scene.reset();
  // Evicting the scene drops the context built from it, and frees both.
  EXPECT_TRUE(scenes.Evict("scene-1"));
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(contexts.cache().Stats().entries, 1u);
  EXPECT_EQ(budget.used_bytes(), 45u);
  // Budget pressure on the model drops its remaining context too.
  model.reset();
  scene2.reset();
  ASSERT_OK(scenes.Insert("scene-3", "S3", Value(6), 70).status());
  EXPECT_FALSE(models.Contains("vkc-1"));
  EXPECT_EQ(contexts.cache().Stats().entries, 0u);
  EXPECT_LE(budget.used_bytes(), 100u);
  EXPECT_LE(budget.peak_bytes(), 100u);
}

TEST(CacheBudgetTest, AHeldContextKeepsItsSourcesAndEvictAllEmptiesTheRest) {
  CacheBudget budget(100);
  LruCache<int> robots("robot", &budget);
  LruCache<std::shared_ptr<const int>> vkcs("vkc", &budget);  // a VKC holds its robot
  DerivedCache<int, std::shared_ptr<const int>, int> contexts("validation_context", &budget);
  {
    ASSERT_OK_AND_ASSIGN(auto robot, robots.Insert("robot-1", "R", Value(1), 10));
    ASSERT_OK(
        vkcs.Insert("vkc-1", "V", std::make_shared<const std::shared_ptr<const int>>(robot), 10)
            .status());
  }
  ASSERT_OK_AND_ASSIGN(auto vkc, vkcs.Get("vkc-1"));
  ASSERT_OK_AND_ASSIGN(auto held, contexts.Insert("vkc-1||", "C", Value(2), 20, {"vkc-1", ""}, vkc,
                                                  std::shared_ptr<const int>()));
  // The call holds the VKC and its context: only the robot would be free,
  // and the VKC holds it.
  auto evicted = budget.EvictAllUnheld();
  EXPECT_TRUE(evicted.empty());
  EXPECT_EQ(budget.used_bytes(), 40u);
  held.reset();
  vkc.reset();
  // Rounds: the VKC goes (with its context), which frees the robot.
  evicted = budget.EvictAllUnheld();
  EXPECT_EQ(evicted.size(), 3u);  // context, VKC, robot
  EXPECT_EQ(budget.used_bytes(), 0u);
  EXPECT_EQ(robots.Stats().entries + vkcs.Stats().entries + contexts.cache().Stats().entries, 0u);
}

TEST(CacheBudgetTest, ConcurrentCachesKeepTheSumWithinTheBudget) {
  // Primary and derived inserts, lookups and evictions from 8 threads on one
  // budget: no deadlock (eviction drops entries of other caches under the
  // one lock), and the accounted sum never passes the budget.
  CacheBudget budget(200);
  LruCache<int> scenes("scene", &budget);
  LruCache<int> robots("robot", &budget);
  DerivedCache<int, int, int> contexts("planning_context", &budget);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 300; ++i) {
        const std::string s = "scene-" + std::to_string((t * 5 + i) % 11);
        const std::string r = "robot-" + std::to_string((t + i) % 3);
        auto scene = scenes.Insert(s, s, Value(i), 20);
        auto robot = robots.Insert(r, r, Value(i), 5);
        if (scene.ok() && robot.ok()) {
          auto context =
              contexts.Insert(r + "|" + s + "|", "c", Value(i), 10, {r, s}, *robot, *scene);
          (void)context;
        }
        if (i % 17 == 0) (void)scenes.Evict(s);
        EXPECT_LE(budget.used_bytes(), 200u);
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_LE(budget.peak_bytes(), 200u);
  EXPECT_EQ(budget.used_bytes(),
            scenes.Stats().bytes + robots.Stats().bytes + contexts.cache().Stats().bytes);
  budget.EvictAllUnheld();
  EXPECT_EQ(budget.used_bytes(), 0u);
}

}  // namespace
}  // namespace automoma::server
