// Issue #14 over a real socket against the real server binary: sizes a
// request drives (samples, voxels, seeds, waypoints) are refused with a code
// and a message naming the limit, the server keeps answering, and an absurd
// Validate trajectory is an invalid-input report within its deadline.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "client/client.h"
#include "engine/common/status_macros.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/service/rpc_fixture.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::LoadDoorVkc;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class BoundsRpcTest : public ::automoma::testing::SharedServerTest<BoundsRpcTest> {
 public:
  static std::vector<std::string> ServerArgs() {
    return {"--config", ProjectFile("configs/server.yaml"), "--threads", "2"};
  }
  static constexpr double kDeadlineS = 120;

 protected:
  // The door VKC of plan_rpc_test (summit_franka, wall_cabinet front_center
  // at (1.1, 0, 0.9)), optionally narrowed to a scene.
  absl::StatusOr<v1::BuildVkcResponse> DoorVkc(const std::string& scene_id = "") {
    int grasp = -1;
    return LoadDoorVkc(*client_, grasp, scene_id);
  }

  v1::PlanRequest DoorRequest(const v1::BuildVkcResponse& vkc) const {
    v1::PlanRequest request;
    request.set_vkc_id(vkc.vkc_id());
    auto* item = request.add_items();
    item->mutable_start_object()->add_names("door_joint");
    item->mutable_start_object()->add_values(0.0);
    item->mutable_goal_object()->add_names("door_joint");
    item->mutable_goal_object()->add_values(0.5);
    request.mutable_options()->set_num_seeds(8);
    request.mutable_options()->set_time_budget_s(30);
    return request;
  }

  void ExpectTheServerAnswers() {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_OK(client_->GetServerInfo().status());
    EXPECT_LT(SecondsSince(t0), 5.0);
  }
};

// A valid door Plan with interpolation_dt = 1e-12 aborted the server with
// std::bad_alloc (duration / dt samples, unchecked).
TEST_F(BoundsRpcTest, PlanWithATinyInterpolationDtIsInvalidAndTheServerLives) {
  ASSERT_OK_AND_ASSIGN(const auto vkc, DoorVkc());
  for (const double dt : {1e-12, 1e-9, 1e-6}) {
    v1::PlanRequest request = DoorRequest(vkc);
    request.mutable_options()->set_interpolation_dt(dt);
    EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::Plan, request).status(),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(HasSubstr("interpolation_dt"), HasSubstr("kMinInterpolationDt"))))
        << dt;
    ExpectTheServerAnswers();
  }
  // A long trajectory at a fine enough spacing: the sample count is only
  // known after optimizing (duration / interpolation_dt), so the engine's
  // resampling refuses it and the item fails, naming the limit. dt = 1e5 s
  // per waypoint at the default 20 ms asked for 20 GB.
  v1::PlanRequest slow = DoorRequest(vkc);
  slow.mutable_options()->set_dt(1e5);
  ASSERT_OK_AND_ASSIGN(const auto slow_plan,
                       client_->Call(client_->stub(), &v1::Planner::Stub::Plan, slow));
  ASSERT_EQ(slow_plan.results_size(), 1);
  EXPECT_NE(slow_plan.results(0).status(), v1::SUCCESS);
  EXPECT_THAT(slow_plan.results(0).message(), HasSubstr("kMaxTrajectorySamples"));
  ExpectTheServerAnswers();
  v1::PlanRequest seeds = DoorRequest(vkc);
  seeds.mutable_options()->set_num_seeds(1000000000);
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::Plan, seeds).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("kMaxPlanIkSeeds")));
  v1::PlanRequest waypoints = DoorRequest(vkc);
  waypoints.mutable_options()->set_num_waypoints(100000);
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::Plan, waypoints).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("kMaxPlanWaypoints")));
  v1::PlanRequest warm = DoorRequest(vkc);
  auto* initial = warm.mutable_items(0)->mutable_initial_trajectory();
  for (const auto& name : vkc.dof_names()) initial->add_joint_names(name);
  initial->set_num_waypoints(2000000);  // checked before its positions are read
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::Plan, warm).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("initial_trajectory"), HasSubstr("kMaxPlanWaypoints"))));
  ExpectTheServerAnswers();
}

// The voxel count (bounds volume / resolution³) is checked before the grid
// is allocated: a 20 m × 20 m × 3 m hall at 2 cm is 150M voxels (1.4 GB
// while building, below the default 2 GB cache budget's estimate check).
TEST_F(BoundsRpcTest, LoadSceneAboveTheVoxelLimitIsRefusedAndTheServerLives) {
  const std::string hall =
      "name: hall\n"
      "bounds: {min: [-10, -10, -0.05], max: [10, 10, 2.95]}\n"
      "elements:\n"
      "  - {name: floor, type: box, size: [20, 20, 0.05], xyz: [0, 0, -0.025], tags: [floor]}\n";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(client_->LoadScene(InlineAsset{hall}, 0.02).status(),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       AllOf(HasSubstr("kMaxEsdfVoxels"), HasSubstr("1000 x 1000 x 150"))));
  EXPECT_LT(SecondsSince(t0), 5.0);
  EXPECT_THAT(client_->LoadScene(InlineAsset{hall}, 1e-6).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("esdf_resolution")));
  ExpectTheServerAnswers();
  EXPECT_OK(client_->LoadScene(InlineAsset{hall}, 0.5).status());  // 40 × 40 × 6: fine
}

// A LoadScene whose deadline passes during its ESDF build ends there; the
// server's threads are free for the next call at once (before, the build
// ran on for seconds after the deadline).
TEST_F(BoundsRpcTest, LoadScenePastItsDeadlineFreesTheServer) {
  Client hurried(ClientOptions{.address = server_->grpc_address(), .deadline_s = 0.001});
  EXPECT_THAT(hurried.LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml"), 0.01).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  ExpectTheServerAnswers();
  ASSERT_OK_AND_ASSIGN(const auto scene,
                       client_->LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml"), 0.05));
  EXPECT_FALSE(scene.scene_id().empty());
}

// 91 waypoints alternating base_x between ±1e6 m, with collision checks and
// a 1 s deadline, took 15 s of CPU (and held SIGTERM): now an invalid-input
// report well within the deadline.
TEST_F(BoundsRpcTest, AnAbsurdValidateTrajectoryIsInvalidWithinItsDeadline) {
  ASSERT_OK_AND_ASSIGN(const auto scene,
                       client_->LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml"), 0.05));
  ASSERT_OK_AND_ASSIGN(const auto vkc, DoorVkc(scene.scene_id()));
  v1::ValidateRequest request;
  request.set_vkc_id(vkc.vkc_id());
  request.set_scene_id(scene.scene_id());
  request.mutable_options()->set_check_collision(true);
  // Drift thresholds that the jumps pass (the base carries the door along):
  // otherwise the chain drift at waypoint 0 is the verdict before any sweep.
  request.mutable_options()->set_max_position_drift(1e7);
  request.mutable_options()->set_max_rotation_drift(10);
  auto* t = request.add_trajectories();
  const int n = vkc.dof_names_size();
  for (const auto& name : vkc.dof_names()) t->add_joint_names(name);
  t->set_num_waypoints(91);
  t->set_dt(0.1);
  for (int k = 0; k < 91; ++k) {
    for (int i = 0; i < n; ++i) {
      const double lo = vkc.lower_limits(i), hi = vkc.upper_limits(i);
      const double mid = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : 0.0;
      t->add_positions(i == 0 ? (k % 2 == 0 ? 1e6 : -1e6) : mid);
    }
  }
  // The validation context (FCL world, masks) is built by the first call:
  // build it outside the timed one.
  v1::ValidateRequest warm = request;
  warm.mutable_trajectories(0)->set_num_waypoints(1);
  warm.mutable_trajectories(0)->mutable_positions()->Truncate(n);
  ASSERT_OK(client_->Call(client_->stub(), &v1::Planner::Stub::Validate, warm).status());
  Client timed(ClientOptions{.address = server_->grpc_address(), .deadline_s = 1.0});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_OK_AND_ASSIGN(const auto response,
                       timed.Call(timed.stub(), &v1::Planner::Stub::Validate, request));
  EXPECT_LT(SecondsSince(t0), 2.0);
  ASSERT_EQ(response.reports_size(), 1);
  EXPECT_EQ(response.reports(0).verdict(), v1::INVALID_ITEM) << response.reports(0).message();
  EXPECT_EQ(response.reports(0).first_violation_waypoint(), 0);
  EXPECT_THAT(response.reports(0).message(), HasSubstr("base_x"));
  ExpectTheServerAnswers();
}

}  // namespace
}  // namespace automoma
