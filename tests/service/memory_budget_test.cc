// ServerCore's one cache budget (issue #14, defect 9): everything cached —
// robots, objects, VKCs, scenes and the contexts derived from them by
// SolveIk, Validate and Plan — stays within config.cache_budget_bytes, in
// accounted bytes and in process RSS (plus a stated overhead); evicting a
// scene frees what was built from it; Evict(all) returns the memory; and an
// oversize scene or context is refused from its estimate, before any ESDF
// build starts.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <future>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "server/server_core.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

constexpr uint64_t kMiB = 1 << 20;
constexpr uint64_t kBudget = 32 * kMiB;
// What RSS may grow by beyond the budget: allocator slack (arenas of the
// batch workers, fragmentation between evictions), thread stacks, FCL and
// Eigen temporaries of the builds in progress.
constexpr uint64_t kRssOverhead = 48 * kMiB;

uint64_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

// A scene of its own content (so its own cache id): a 4 × 4 × 2 m room at
// 4 cm (100 × 100 × 50 voxels, ~2 MiB of ESDF) with a floor and a box whose
// size and place depend on `i`.
std::string SceneYaml(int i, double extent = 2.0) {
  const double x = -1.0 + 0.05 * (i % 20), y = 1.0 - 0.04 * (i / 20);
  return absl::StrCat("name: room_", i, "\nbounds: {min: [", -extent, ", ", -extent,
                      ", -0.05], max: [", extent, ", ", extent, ", 1.95]}\n",
                      "elements:\n"
                      "  - {name: floor, type: box, size: [4.0, 4.0, 0.05], xyz: [0, 0, -0.025], "
                      "tags: [floor]}\n"
                      "  - {name: crate, type: box, size: [",
                      0.2 + 0.01 * i, ", 0.3, 0.4], xyz: [", x, ", ", y, ", 0.2]}\n");
}

AssetRequest Inline(std::string text) {
  AssetRequest request;
  request.inline_text = std::move(text);
  return request;
}

class MemoryBudgetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerConfig config;
    config.asset_roots = {ProjectFile("configs")};
    config.worker_threads = 2;
    config.cache_budget_bytes = kBudget;
    core_ = std::make_unique<ServerCore>(config);
    ASSERT_OK_AND_ASSIGN(
        robot_, core_->LoadRobot({.path = ProjectFile("configs/robots/summit_franka.yaml")}));
    ASSERT_OK_AND_ASSIGN(
        object_, core_->LoadObject({.path = ProjectFile("configs/objects/wall_cabinet.yaml")}));
    BuildVkcSpec spec;
    spec.robot_id = robot_.id;
    spec.object_id = object_.id;
    spec.grasp_index = 0;
    spec.X_WO.translation() = Eigen::Vector3d(1.2, 0.0, 0.8);
    ASSERT_OK_AND_ASSIGN(vkc_, core_->BuildVkc(spec));
  }

  // SolveIk with check_collision on `model_id` in `scene_id`: builds (or
  // finds) its collision context, then the call is stopped at once (the
  // solve is not what is measured).
  absl::Status CollisionIk(const std::string& model_id, const std::string& scene_id) {
    IkCall call;
    call.model_id = model_id;
    AUTOMOMA_ASSIGN_OR_RETURN(call.model, core_->FindModel(model_id));
    IkGoal goal;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = Eigen::Vector3d(0.6, 0, 1.0);
    goal.poses.push_back(PoseTarget{call.model.robot().end_effector, Eigen::Isometry3d::Identity(),
                                    target, kFullPose});
    call.goals = {goal};
    call.options.num_seeds = 1;
    call.check_collision = true;
    call.scene_id = scene_id;
    call.stop = StopCondition{}.WithFlag(&stopped_);
    auto done = std::make_shared<std::promise<absl::Status>>();
    auto finished = done->get_future();
    AUTOMOMA_RETURN_IF_ERROR(core_->SubmitIk(
        std::move(call),
        [done](absl::StatusOr<std::vector<IkResult>> r) { done->set_value(r.status()); }));
    (void)finished.get();  // CANCELLED: stopped before solving
    return absl::OkStatus();
  }

  absl::Status ValidateIn(const std::string& scene_id) {
    AUTOMOMA_ASSIGN_OR_RETURN(const ValidationHandle handle,
                              core_->GetValidationContext(vkc_.id, scene_id, ""));
    const int n = handle.vkc->vkc.num_dofs();
    std::vector<TimedWaypoints> one = {{Eigen::MatrixXd::Zero(n, 2), 0.1}};
    return core_->ValidateTrajectories(handle, one, {}, {}).status();
  }

  absl::Status PlanIn(const std::string& scene_id) {
    PlanCall call;
    call.vkc_id = vkc_.id;
    call.scene_id = scene_id;
    call.items.resize(1);
    call.stop = StopCondition{}.WithFlag(&stopped_);
    auto done = std::make_shared<std::promise<absl::Status>>();
    auto finished = done->get_future();
    AUTOMOMA_RETURN_IF_ERROR(core_->SubmitPlan(
        std::move(call),
        [done](absl::StatusOr<std::vector<tasks::PlanResult>> r) { done->set_value(r.status()); }));
    (void)finished.get();
    return absl::OkStatus();
  }

  uint64_t DerivedEntries() {
    uint64_t n = 0;
    for (const auto& kind : {"ik_collision_model", "validation_context", "planning_context"}) {
      for (const auto& view : core_->ListCache(kind)) n += view.stats.entries;
    }
    return n;
  }

  std::atomic<bool> stopped_{true};
  std::unique_ptr<ServerCore> core_;
  Loaded<LoadedRobot> robot_;
  Loaded<ObjectDescription> object_;
  Loaded<LoadedVkc> vkc_;
};

TEST_F(MemoryBudgetTest, FortyScenesWithDerivedContextsStayWithinTheBudget) {
  auto use_scene = [&](int i) -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(const Loaded<LoadedScene> scene,
                              core_->LoadScene(Inline(SceneYaml(i)), 0.04));
    if (scene.cache_hit) return absl::InternalError("scenes must be distinct");
    AUTOMOMA_RETURN_IF_ERROR(CollisionIk(robot_.id, scene.id));  // ik_collision_model
    AUTOMOMA_RETURN_IF_ERROR(CollisionIk(vkc_.id, scene.id));    // planning_context
    AUTOMOMA_RETURN_IF_ERROR(ValidateIn(scene.id));              // validation_context
    return PlanIn(scene.id);                                     // planning_context (hit)
  };
  // One scene first: thread pools, FCL's and the allocator's first arenas.
  ASSERT_OK(use_scene(1000));
  EXPECT_EQ(DerivedEntries(), 3u);
  const uint64_t rss_before = ResidentBytes();
  uint64_t rss_peak = rss_before;
  for (int i = 0; i < 40; ++i) {
    ASSERT_OK(use_scene(i)) << "scene " << i;
    EXPECT_LE(core_->cache_bytes(), kBudget) << "after scene " << i;
    rss_peak = std::max(rss_peak, ResidentBytes());
  }
  std::printf("RSS before %.1f MiB, peak %.1f MiB (+%.1f); cached %.1f MiB, peak %.1f MiB\n",
              rss_before / double(kMiB), rss_peak / double(kMiB),
              (rss_peak - rss_before) / double(kMiB), core_->cache_bytes() / double(kMiB),
              core_->cache_budget().peak_bytes() / double(kMiB));
  for (const auto& view : core_->ListCache("")) {
    std::printf("  %-20s %3llu entries %8.2f MiB %3llu evictions\n", view.kind.c_str(),
                static_cast<unsigned long long>(view.stats.entries),
                view.stats.bytes / double(kMiB),
                static_cast<unsigned long long>(view.stats.evictions));
  }
  // Every kind counts: the derived contexts are cached, and accounted.
  uint64_t sum = 0;
  for (const auto& view : core_->ListCache("")) sum += view.stats.bytes;
  EXPECT_EQ(sum, core_->cache_bytes());
  EXPECT_GT(DerivedEntries(), 0u);
  EXPECT_LE(core_->cache_budget().peak_bytes(), kBudget);
  // Measured: +24 MiB. Before the one budget (scenes alone up to 32 MiB,
  // derived contexts uncounted and alive as long as their scenes, a VKC's IK
  // model a second planning context) this grew by ~130 MiB; 40 scenes ×
  // ~6.5 MiB would be ~260 MiB if nothing were ever freed.
  EXPECT_LE(rss_peak, rss_before + kBudget + kRssOverhead)
      << "RSS grew by " << (rss_peak - rss_before) / kMiB << " MiB under a " << kBudget / kMiB
      << " MiB budget";

  // Evict(all) with nothing held: nothing stays accounted, the memory goes
  // back to the OS.
  robot_ = {};
  object_ = {};
  vkc_ = {};
  // (Retried: a batch worker may still be dropping the last call's holds.)
  for (int attempt = 0; attempt < 200; ++attempt) {
    ASSERT_OK(core_->Evict({}, true).status());
    if (core_->cache_bytes() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(core_->cache_bytes(), 0u);
  EXPECT_EQ(DerivedEntries(), 0u);
  std::printf("RSS after Evict(all) %.1f MiB\n", ResidentBytes() / double(kMiB));
  EXPECT_LE(ResidentBytes(), rss_before + kRssOverhead);
}

TEST_F(MemoryBudgetTest, EvictingASceneFreesTheContextsBuiltFromIt) {
  ASSERT_OK_AND_ASSIGN(Loaded<LoadedScene> scene, core_->LoadScene(Inline(SceneYaml(7)), 0.04));
  ASSERT_OK(CollisionIk(robot_.id, scene.id));
  ASSERT_OK(CollisionIk(vkc_.id, scene.id));
  ASSERT_OK(ValidateIn(scene.id));
  EXPECT_EQ(DerivedEntries(), 3u);
  const uint64_t with_scene = core_->cache_bytes();
  const std::string id = scene.id;
  const std::weak_ptr<const LoadedScene> watch = scene.value;
  scene.value.reset();
  // A batch worker may still be releasing the last call's hold on the scene
  // just after that call answered: then Evict reports it in use; retry.
  std::pair<std::vector<std::string>, std::vector<std::string>> evicted;
  for (int attempt = 0; attempt < 200; ++attempt) {
    ASSERT_OK_AND_ASSIGN(evicted, core_->Evict({id}, false));
    if (!evicted.first.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(evicted.first, std::vector<std::string>{id});
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(DerivedEntries(), 0u);
  EXPECT_LT(core_->cache_bytes(), with_scene / 2);
}

TEST_F(MemoryBudgetTest, AnOversizeSceneIsRefusedBeforeItsEsdfIsBuilt) {
  const uint64_t builds = core_->esdf_builds_started();
  // 10 × 10 × 3 m at 1 cm: 1000 × 1000 × 300 voxels, ~1.1 GiB of ESDF.
  const std::string huge =
      "name: warehouse\nbounds: {min: [0, 0, 0], max: [10, 10, 3]}\n"
      "elements:\n  - {name: crate, type: box, size: [1, 1, 1], xyz: [5, 5, 0.5]}\n";
  EXPECT_THAT(core_->LoadScene(Inline(huge), 0.01),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       ::testing::AllOf(HasSubstr("scene 'warehouse' needs ~114"),
                                        HasSubstr("(ESDF 1000×1000×300 at 0.01 m), more than "
                                                  "the cache budget of 32.0 MiB"))));
  EXPECT_EQ(core_->esdf_builds_started(), builds);

  // A scene that fits, but whose IK collision model (a second field of the
  // same size) cannot fit beside it while a call holds the scene: refused
  // from the estimate, before building.
  ASSERT_OK_AND_ASSIGN(
      const Loaded<LoadedScene> big,
      core_->LoadScene(Inline(SceneYaml(3, 2.3)), 0.02));  // 230 × 230 × 100: ~20 MiB
  ASSERT_GT(core_->cache_bytes(), kBudget / 2);
  const uint64_t after_load = core_->esdf_builds_started();
  EXPECT_THAT(CollisionIk(robot_.id, big.id),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("held by calls in flight")));
  EXPECT_EQ(core_->esdf_builds_started(), after_load);
  EXPECT_LE(core_->cache_bytes(), kBudget);
}

}  // namespace
}  // namespace automoma::server
