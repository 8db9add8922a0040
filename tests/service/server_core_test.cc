// ServerCore in-process, without gRPC (like TF Serving's mock core): the
// domain operations the handlers call, their caches, batching keys and stops.
// References: the engine called directly (FK, validation), and the cache
// contract (same context while the entries live, a new one after a reload).
#include "server/server_core.h"

#include <gtest/gtest.h>

#include <future>

#include "engine/kinematics/model.h"
#include <fstream>

#include "server/batch_key.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma::server {
namespace {

using ::automoma::testing::ProjectFile;

ServerConfig TestConfig() {
  ServerConfig config;
  config.asset_roots = {ProjectFile("configs")};
  config.worker_threads = 2;
  return config;
}

class ServerCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    core_ = std::make_unique<ServerCore>(TestConfig());
    ASSERT_OK_AND_ASSIGN(
        robot_, core_->LoadRobot({.path = ProjectFile("configs/robots/summit_franka.yaml")}));
    ASSERT_OK_AND_ASSIGN(
        object_, core_->LoadObject({.path = ProjectFile("configs/objects/wall_cabinet.yaml")}));
  }
  absl::StatusOr<Loaded<LoadedVkc>> Vkc() {
    BuildVkcSpec spec;
    spec.robot_id = robot_.id;
    spec.object_id = object_.id;
    spec.grasp_index = 0;
    spec.X_WO.translation() = Eigen::Vector3d(1.2, 0.0, 0.8);
    return core_->BuildVkc(spec);
  }
  std::unique_ptr<ServerCore> core_;
  Loaded<LoadedRobot> robot_;
  Loaded<ObjectDescription> object_;
};

TEST_F(ServerCoreTest, ForwardKinematicsMatchesTheEngine) {
  ASSERT_OK_AND_ASSIGN(const ModelHandle handle, core_->FindModel(robot_.id));
  EXPECT_EQ(handle.kind(), "robot");
  const Model& model = handle.model();
  std::vector<Eigen::VectorXd> qs = {NeutralConfiguration(model), NeutralConfiguration(model)};
  qs[1].setConstant(0.3);
  qs[1] = qs[1].cwiseMax(model.lower).cwiseMin(model.upper);
  const std::string ee = model.link_names.back();
  ASSERT_OK_AND_ASSIGN(const FkBatch fk, core_->ForwardKinematics(handle, qs, {ee}, {}));
  ASSERT_EQ(fk.poses.size(), 2u);
  Data data(model);
  for (size_t c = 0; c < qs.size(); ++c) {
    ForwardKinematics(model, data, qs[c]);
    EXPECT_TRUE(fk.poses[c][0].isApprox(data.X_WL[model.LinkIndex(ee)], 1e-15));
  }
  ASSERT_OK_AND_ASSIGN(const FkBatch all, core_->ForwardKinematics(handle, qs, {}, {}));
  EXPECT_EQ(static_cast<int>(all.links.size()), model.num_links);

  EXPECT_EQ(core_->ForwardKinematics(handle, qs, {"no_link"}, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<Eigen::VectorXd> bad = {Eigen::VectorXd::Zero(model.num_dofs + 1)};
  EXPECT_EQ(core_->ForwardKinematics(handle, bad, {}, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad = {qs[0]};
  bad[0][0] = std::nan("");
  EXPECT_EQ(core_->ForwardKinematics(handle, bad, {}, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<Eigen::VectorXd> many(200, qs[0]);
  const auto late = core_->ForwardKinematics(handle, many, {}, StopCondition{}.WithBudget(-1.0));
  EXPECT_EQ(late.status().code(), absl::StatusCode::kDeadlineExceeded) << late.status();
}

TEST_F(ServerCoreTest, DerivedContextsLiveAsLongAsTheirEntries) {
  std::string id;
  std::weak_ptr<const validate::ValidationContext> first;
  {
    ASSERT_OK_AND_ASSIGN(const Loaded<LoadedVkc> vkc, Vkc());
    id = vkc.id;
    ASSERT_OK_AND_ASSIGN(const ValidationHandle a, core_->GetValidationContext(id, "", ""));
    ASSERT_OK_AND_ASSIGN(const ValidationHandle b, core_->GetValidationContext(id, "", ""));
    EXPECT_EQ(a.context, b.context);  // built once
    first = a.context;
    ASSERT_OK_AND_ASSIGN(const ModelHandle model, core_->FindModel(id));
    EXPECT_EQ(model.kind(), "vkc");
    EXPECT_NE(model.vkc(), nullptr);
    EXPECT_EQ(&model.robot(), &robot_.value->robot);
  }
  // Evicted (nobody holds it now) and built again: a new entry under the same
  // content id, so a new context, and the old one is released.
  ASSERT_OK_AND_ASSIGN(const auto evicted, core_->Evict({id}, false));
  EXPECT_EQ(evicted.first, std::vector<std::string>{id});
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedVkc> again, Vkc());
  EXPECT_EQ(again.id, id);
  EXPECT_FALSE(again.cache_hit);
  ASSERT_OK_AND_ASSIGN(const ValidationHandle c, core_->GetValidationContext(id, "", ""));
  EXPECT_TRUE(first.expired());
  EXPECT_NE(c.context, nullptr);
  EXPECT_EQ(core_->FindModel("vkc-nothing").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(core_->FindModel("mesh-1").status().code(), absl::StatusCode::kNotFound);
}

TEST_F(ServerCoreTest, ValidateStopsAtTheDeadlineAndSaysHowFarItGot) {
  ASSERT_OK_AND_ASSIGN(const Loaded<LoadedVkc> vkc, Vkc());
  ASSERT_OK_AND_ASSIGN(const ValidationHandle handle, core_->GetValidationContext(vkc.id, "", ""));
  const int n = vkc.value->vkc.num_dofs();
  std::vector<TimedWaypoints> trajectories(3, TimedWaypoints{Eigen::MatrixXd::Zero(n, 4), 0.1});
  const auto late =
      core_->ValidateTrajectories(handle, trajectories, {}, StopCondition{}.WithBudget(-1.0));
  EXPECT_EQ(late.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(late.status().message().find("after 0 of 3"), std::string_view::npos) << late.status();
  std::atomic<bool> cancelled{true};
  EXPECT_EQ(
      core_->ValidateTrajectories(handle, trajectories, {}, StopCondition{}.WithFlag(&cancelled))
          .status()
          .code(),
      absl::StatusCode::kCancelled);
  ASSERT_OK_AND_ASSIGN(const auto reports,
                       core_->ValidateTrajectories(handle, trajectories, {}, {}));
  ASSERT_EQ(reports.size(), 3u);
  const validate::ValidationReport direct = validate::ValidateTrajectory(
      *handle.context, trajectories[0].waypoints, trajectories[0].dt, {});
  EXPECT_EQ(reports[0].valid, direct.valid);
  EXPECT_EQ(reports[0].message, direct.message);
}

TEST_F(ServerCoreTest, AStoppedIkCallFinishesWithItsStatus) {
  ASSERT_OK_AND_ASSIGN(const ModelHandle handle, core_->FindModel(robot_.id));
  auto submit = [&](StopCondition stop) {
    IkCall call;
    call.model_id = robot_.id;
    call.model = handle;
    IkGoal goal;
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() =
        Eigen::Vector3d(0, 0, 30.0);  // unreachable: the solver would run every seed
    goal.poses.push_back(
        PoseTarget{handle.robot().end_effector, Eigen::Isometry3d::Identity(), far, kFullPose});
    call.goals = {goal};
    call.options.num_seeds = 1000000;
    call.stop = std::move(stop);
    auto promise = std::make_shared<std::promise<absl::Status>>();
    auto future = promise->get_future();
    const absl::Status submitted = core_->SubmitIk(
        std::move(call),
        [promise](absl::StatusOr<std::vector<IkResult>> r) { promise->set_value(r.status()); });
    EXPECT_OK(submitted);
    return future.get();
  };
  std::atomic<bool> cancelled{true};
  EXPECT_EQ(submit(StopCondition{}.WithFlag(&cancelled)).code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(submit(StopCondition{}.WithBudget(0.2)).code(), absl::StatusCode::kDeadlineExceeded);
}

TEST(BatchKey, EveryOptionSeparatesBatches) {
  const IkOptions base;
  EXPECT_EQ(BatchKey(base), BatchKey(IkOptions{}));
  std::vector<IkOptions> changed(8, base);
  changed[0].tolerance.rotation = 0.02;
  changed[1].num_seeds = 65;
  changed[2].limit_mode = JointLimitMode::kProject;
  changed[3].joint_weights = Eigen::VectorXd::Ones(3);
  changed[4].retract_config = Eigen::VectorXd::Zero(3);
  changed[5].stall_decrease = std::nextafter(base.stall_decrease, 1.0);  // one ulp apart
  changed[6].cluster_seed = 2;
  changed[7].costs.push_back(nullptr);
  std::set<std::string> keys = {BatchKey(base)};
  for (const IkOptions& o : changed) keys.insert(BatchKey(o));
  EXPECT_EQ(keys.size(), changed.size() + 1);

  const tasks::PlanOptions plan;
  std::vector<tasks::PlanOptions> plans(4, plan);
  plans[0].ik_filter_first = false;  // options the old hand-written key left out
  plans[1].max_pairs = 9;
  plans[2].validation.motion_resolution = 0.02;
  plans[3].validation.limit_tolerance = 1e-5;
  std::set<std::string> plan_keys = {BatchKey(plan)};
  for (const auto& o : plans) plan_keys.insert(BatchKey(o));
  EXPECT_EQ(plan_keys.size(), plans.size() + 1);
}

}  // namespace
}  // namespace automoma::server
