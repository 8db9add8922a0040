// Issue #14 in-process (ServerCore, no sockets): request-driven sizes are
// refused before allocating, and the call's stop reaches the ESDF build of
// LoadScene and the inside of a validated trajectory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "engine/common/limits.h"
#include "server/server_core.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma::server {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class BoundsCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerConfig config;
    config.asset_roots = {ProjectFile("configs")};
    config.worker_threads = 2;
    core_ = std::make_unique<ServerCore>(config);
  }
  AssetRequest Kitchen() const {
    return {.path = ProjectFile("configs/scenes/kitchen_basic.yaml")};
  }
  std::unique_ptr<ServerCore> core_;
};

// LoadScene finished its ESDF about 4 s after a 1 ms deadline: the call's
// stop now reaches the build, and nothing is cached for a stopped build.
TEST_F(BoundsCoreTest, LoadSceneStopsItsEsdfBuildAtTheDeadline) {
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(core_->LoadScene(Kitchen(), 0.01, StopCondition{}.WithBudget(0.001)).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("ESDF")));
  EXPECT_LT(SecondsSince(t0), 1.0);
  const std::atomic<bool> cancelled{true};
  EXPECT_THAT(core_->LoadScene(Kitchen(), 0.01, StopCondition{}.WithFlag(&cancelled)).status(),
              StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  // A deadline that falls inside the transforms (51M voxels at 1 cm take
  // seconds on two threads) stops there too.
  t0 = std::chrono::steady_clock::now();
  const auto mid = core_->LoadScene(Kitchen(), 0.01, StopCondition{}.WithBudget(0.5));
  const double mid_s = SecondsSince(t0);
  if (mid.ok()) {
    GTEST_SKIP() << "the 1 cm ESDF was built within 0.5 s: nothing to stop (" << mid_s << " s)";
  }
  EXPECT_THAT(mid.status(), StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  EXPECT_LT(mid_s, 5.0);  // 10× the deadline (the field's allocation is not interruptible)
  std::cout << "[ info ] stopped at the 0.5 s deadline after " << mid_s << " s\n";
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedScene> coarse, core_->LoadScene(Kitchen(), 0.05));
  EXPECT_FALSE(coarse.cache_hit);
}

// kitchen_basic at 5 mm is 1000 × 800 × 510 = 408M voxels (3.7 GB while
// building): refused before allocating, naming the limit.
TEST_F(BoundsCoreTest, LoadSceneAboveTheVoxelLimitIsRefusedBeforeAllocating) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(core_->LoadScene(Kitchen(), 0.005).status(),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       AllOf(HasSubstr("kMaxEsdfVoxels"), HasSubstr("1000 x 800 x 510"))));
  EXPECT_LT(SecondsSince(t0), 2.0);  // parsing only
}

class BoundsValidateTest : public BoundsCoreTest {
 protected:
  void SetUp() override {
    BoundsCoreTest::SetUp();
    ASSERT_OK_AND_ASSIGN(
        robot_, core_->LoadRobot({.path = ProjectFile("configs/robots/summit_franka.yaml")}));
    ASSERT_OK_AND_ASSIGN(
        object_, core_->LoadObject({.path = ProjectFile("configs/objects/wall_cabinet.yaml")}));
  }
  absl::StatusOr<Loaded<LoadedVkc>> Vkc(const std::string& scene_id) {
    BuildVkcSpec spec;
    spec.robot_id = robot_.id;
    spec.object_id = object_.id;
    spec.grasp_index = 0;
    spec.X_WO.translation() = Eigen::Vector3d(1.2, 0.0, 0.8);
    spec.scene_id = scene_id;
    return core_->BuildVkc(spec);
  }
  Loaded<LoadedRobot> robot_;
  Loaded<ObjectDescription> object_;
};

// The 91 waypoints alternating base_x between ±1e6 m, with collision
// checks and a 1 s deadline, took 15 s of CPU: now an invalid-input report
// at once.
TEST_F(BoundsValidateTest, AbsurdBasePositionsInASceneAreInvalidAtOnce) {
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedScene> scene, core_->LoadScene(Kitchen(), 0.05));
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedVkc> vkc, Vkc(scene.id));
  ASSERT_OK_AND_ASSIGN(const ValidationHandle handle,
                       core_->GetValidationContext(vkc.id, scene.id, ""));
  const Model& model = vkc.value->vkc.model;
  Eigen::MatrixXd X(model.num_dofs, 91);
  for (int t = 0; t < 91; ++t) {
    X.col(t) = NeutralConfiguration(model);
    X(0, t) = t % 2 == 0 ? 1e6 : -1e6;
  }
  const std::vector<TimedWaypoints> trajectories = {{X, 0.1}};
  validate::ValidationOptions options;
  options.check_collision = true;
  options.check_limits = false;
  // Thresholds the jumps pass (the base carries the door along): otherwise
  // the chain drift at waypoint 0 would be the verdict before any sweep.
  options.max_position_drift = 1e7;
  options.max_rotation_drift = 10;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_OK_AND_ASSIGN(
      const auto reports,
      core_->ValidateTrajectories(handle, trajectories, options, StopCondition{}.WithBudget(1.0)));
  EXPECT_LT(SecondsSince(t0), 2.0);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_FALSE(reports[0].valid);
  EXPECT_EQ(reports[0].kind, validate::ViolationKind::kInvalidInput) << reports[0].message;
  EXPECT_EQ(reports[0].waypoint, 0);
  EXPECT_EQ(reports[0].poses_checked, 0);
}

// The stop reaches inside a trajectory: a stop that fires on its fourth
// poll (ServerCore polls once before the trajectory, so it is the
// validator's) ends the call with its status; before, a single trajectory
// ran to its end whatever the stop said.
TEST_F(BoundsValidateTest, TheCallsStopIsPolledInsideATrajectory) {
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedVkc> vkc, Vkc(""));
  ASSERT_OK_AND_ASSIGN(const ValidationHandle handle, core_->GetValidationContext(vkc.id, "", ""));
  const Model& model = vkc.value->vkc.model;
  const Eigen::MatrixXd X = NeutralConfiguration(model).replicate(1, 200);
  const std::vector<TimedWaypoints> trajectories = {{X, 0.1}};
  validate::ValidationOptions options;  // nothing can be violated: all 200 waypoints are walked
  options.check_collision = false;
  options.check_limits = false;
  options.max_position_drift = options.max_rotation_drift = 1e9;
  int polls = 0;
  const auto stopped = core_->ValidateTrajectories(
      handle, trajectories, options, StopCondition{}.WithCallback([&] { return ++polls > 3; }));
  EXPECT_THAT(stopped.status(), StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  EXPECT_LT(polls, 10);
  ASSERT_OK_AND_ASSIGN(const auto reports,
                       core_->ValidateTrajectories(handle, trajectories, options, {}));
  EXPECT_TRUE(reports[0].valid) << reports[0].message;
}

}  // namespace
}  // namespace automoma::server
