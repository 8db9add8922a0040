// LoadRobot / LoadObject / BuildVkc / ForwardKinematics / ListCache / Evict
// over a real socket against the real server binary; results are compared
// with the engine run in-process on the same files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "client/client.h"
#include "client/http_get.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/folding_arm.h"
#include "tests/common/status_matchers.h"
#include "tests/service/rpc_fixture.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::ServerProcess;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

v1::AssetSource PathSource(const std::string& path) {
  v1::AssetSource source;
  source.set_path(path);
  return source;
}

class ModelRpcTest : public ::automoma::testing::SharedServerTest<ModelRpcTest> {
 public:
  static std::vector<std::string> ServerArgs() {
    return {"--config", ProjectFile("configs/server.yaml"), "--max-batch", "64"};
  }
  static constexpr double kDeadlineS = 30;

 protected:
  absl::StatusOr<v1::LoadRobotResponse> LoadRobot(const std::string& path) {
    v1::LoadRobotRequest request;
    *request.mutable_config() = PathSource(path);
    return client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, request);
  }
  absl::StatusOr<v1::LoadObjectResponse> LoadObject(const std::string& path) {
    v1::LoadObjectRequest request;
    *request.mutable_config() = PathSource(path);
    return client_->Call(client_->stub(), &v1::Planner::Stub::LoadObject, request);
  }
  absl::StatusOr<v1::ForwardKinematicsResponse> Fk(const v1::ForwardKinematicsRequest& request) {
    return client_->Call(client_->stub(), &v1::Planner::Stub::ForwardKinematics, request);
  }
};

// LoadRobot takes a bare URDF, by path or inline: a fixed-base robot with
// defaults, the end effector chosen (and named in a warning).
TEST_F(ModelRpcTest, LoadRobotAcceptsABareUrdf) {
  ASSERT_OK_AND_ASSIGN(auto by_path, LoadRobot(ProjectFile("configs/robots/lifter7.urdf")));
  EXPECT_EQ(by_path.dof_names(0), "torso_lift_joint");  // no virtual base
  EXPECT_EQ(by_path.end_effector_link(),
            "l_gripper_finger_link");  // behind the most movable joints
  bool warned = false;
  for (const auto& w : by_path.warnings())
    warned = warned || w.find("no end_effector_link") != std::string::npos;
  EXPECT_TRUE(warned);
  v1::LoadRobotRequest inline_request;
  inline_request.mutable_config()->set_inline_text(::automoma::testing::kFoldingArmUrdf);
  ASSERT_OK_AND_ASSIGN(
      auto inline_robot,
      client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, inline_request));
  EXPECT_EQ(inline_robot.end_effector_link(), "tip");
  EXPECT_EQ(inline_robot.dof_names_size(), 3);
  // Malformed inline URDF: a precise error, the server stays up.
  inline_request.mutable_config()->set_inline_text(
      "<robot name='x'><link name='a'/><joint name='j'");
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadRobot, inline_request),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_OK(LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")).status());
}

TEST_F(ModelRpcTest, LoadRobotTwiceIsACacheHitWithTheSameId) {
  ASSERT_OK_AND_ASSIGN(auto first, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(auto second, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  EXPECT_EQ(first.robot_id(), second.robot_id());
  EXPECT_TRUE(second.cache_hit());
  EXPECT_THAT(first.robot_id(), ::testing::StartsWith("robot-"));
  ASSERT_OK_AND_ASSIGN(RobotConfig config,
                       ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotDescription local, AssembleRobot(config));
  EXPECT_THAT(std::vector<std::string>(first.dof_names().begin(), first.dof_names().end()),
              ::testing::ElementsAreArray(local.model.dof_names));
  EXPECT_EQ(first.end_effector_link(), "panda_tcp");
  ASSERT_EQ(first.joint_weights_size(), local.model.num_dofs);
  for (int i = 0; i < local.model.num_dofs; ++i)
    EXPECT_EQ(first.joint_weights(i), local.joint_weights[i]);
}

TEST_F(ModelRpcTest, ForwardKinematicsMatchesTheInProcessEngine) {
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotConfig config,
                       ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotDescription local, AssembleRobot(config));
  const Model& model = local.model;
  std::mt19937 rng(7);
  v1::ForwardKinematicsRequest request;
  request.set_model_id(robot.robot_id());
  std::vector<Eigen::VectorXd> qs;
  for (int c = 0; c < 20; ++c) {
    Eigen::VectorXd q(model.num_dofs);
    for (int i = 0; i < model.num_dofs; ++i) {
      const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -3.0;
      const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : 3.0;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    qs.push_back(q);
    auto* joints = request.add_configurations();
    for (int i = model.num_dofs - 1; i >= 0; --i) {  // any order: names carry the meaning
      joints->add_names(model.dof_names[i]);
      joints->add_values(q[i]);
    }
  }
  ASSERT_OK_AND_ASSIGN(auto response, Fk(request));
  ASSERT_EQ(response.results_size(), 20);
  Data data(model);
  for (int c = 0; c < 20; ++c) {
    ForwardKinematics(model, data, qs[c]);
    ASSERT_EQ(response.results(c).poses_size(), model.num_links);
    for (const auto& pose : response.results(c).poses()) {
      const int link = model.LinkIndex(pose.frame());
      ASSERT_GE(link, 0) << pose.frame();
      const auto& p = pose.pose().position();
      EXPECT_NEAR((Eigen::Vector3d(p.x(), p.y(), p.z()) - data.X_WL[link].translation()).norm(), 0,
                  1e-12);
      const auto& o = pose.pose().orientation();
      const Eigen::Quaterniond q_wire(o.w(), o.x(), o.y(), o.z());
      EXPECT_NEAR(q_wire.angularDistance(Eigen::Quaterniond(data.X_WL[link].linear())), 0, 1e-9);
      EXPECT_GE(o.w(), 0.0);
    }
  }
}

// Client::CallInFlight keeps N calls outstanding: 48 one-configuration FK
// requests, 8 in flight, answer in request order exactly as serial calls do.
TEST_F(ModelRpcTest, CallInFlightAnswersInRequestOrderLikeSerialCalls) {
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  std::vector<v1::ForwardKinematicsRequest> requests;
  for (int c = 0; c < 48; ++c) {
    v1::ForwardKinematicsRequest request;
    request.set_model_id(robot.robot_id());
    auto* joints = request.add_configurations();
    joints->add_names("base_x");
    joints->add_values(0.01 * c);
    joints->add_names("panda_joint2");
    joints->add_values(-0.5 + 0.02 * c);
    requests.push_back(request);
  }
  requests[17].set_model_id("robot-unknown");  // one failure stays in its slot
  const auto answers =
      client_->CallInFlight(client_->stub(), &v1::Planner::Stub::ForwardKinematics, requests, 8);
  ASSERT_EQ(answers.size(), requests.size());
  for (size_t i = 0; i < requests.size(); ++i) {
    const auto serial = Fk(requests[i]);
    ASSERT_EQ(answers[i].ok(), serial.ok()) << i;
    if (!serial.ok()) {
      EXPECT_EQ(answers[i].status().code(), serial.status().code());
      continue;
    }
    EXPECT_EQ(answers[i]->SerializeAsString(), serial->SerializeAsString()) << "request " << i;
  }
  EXPECT_FALSE(answers[17].ok());
  EXPECT_TRUE(client_
                  ->CallInFlight(client_->stub(), &v1::Planner::Stub::ForwardKinematics,
                                 std::vector<v1::ForwardKinematicsRequest>{}, 8)
                  .empty());
}

TEST_F(ModelRpcTest, BuildVkcIsCachedAndItsFkMatchesTheRobot) {
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(auto object, LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  EXPECT_EQ(object.fixed_link(), "cabinet_body");
  EXPECT_GE(object.grasps_size(), 3);
  v1::BuildVkcRequest request;
  request.set_robot_id(robot.robot_id());
  request.set_object_id(object.object_id());
  request.set_grasp_index(0);
  request.mutable_x_wo()->mutable_position()->set_x(1.5);
  request.mutable_x_wo()->mutable_position()->set_z(1.3);
  ASSERT_OK_AND_ASSIGN(auto vkc,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, request));
  EXPECT_EQ(vkc.num_base_dofs(), 3u);
  EXPECT_EQ(vkc.num_arm_dofs(), 7u);
  EXPECT_EQ(vkc.num_object_dofs(), 1u);
  EXPECT_EQ(vkc.dof_names_size(), 11);
  ASSERT_OK_AND_ASSIGN(auto again,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, request));
  EXPECT_EQ(again.vkc_id(), vkc.vkc_id());
  EXPECT_TRUE(again.cache_hit());

  // FK of the VKC through the RPC equals the in-process VKC.
  ASSERT_OK_AND_ASSIGN(RobotConfig config,
                       ReadRobotConfigFile(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(RobotDescription local_robot, AssembleRobot(config));
  ASSERT_OK_AND_ASSIGN(ObjectDescription local_object,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  v1::ForwardKinematicsRequest fk;
  fk.set_model_id(vkc.vkc_id());
  fk.add_links("panda_tcp");
  auto* joints = fk.add_configurations();
  for (int i = 0; i < vkc.dof_names_size(); ++i) {
    joints->add_names(vkc.dof_names(i));
    joints->add_values(0.1 * i - 0.3);
  }
  ASSERT_OK_AND_ASSIGN(auto poses, Fk(fk));
  ASSERT_EQ(poses.results(0).poses_size(), 1);
  Data data(local_robot.model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(local_robot.model.num_dofs);
  for (int i = 0; i < vkc.dof_names_size(); ++i) {
    const int dof = local_robot.model.DofIndex(vkc.dof_names(i));
    if (dof >= 0) q[dof] = 0.1 * i - 0.3;
  }
  ForwardKinematics(local_robot.model, data, q);
  const auto& p = poses.results(0).poses(0).pose().position();
  EXPECT_NEAR(
      (Eigen::Vector3d(p.x(), p.y(), p.z()) - data.X_WL[local_robot.end_effector].translation())
          .norm(),
      0, 1e-12);
}

// BuildVkc.scene_id narrows the base's x/y limits to the scene's bounds (the
// robot's own are ±5 m; kitchen_basic spans x ∈ [−2.5, 2.5] with its margin).
TEST_F(ModelRpcTest, BuildVkcWithASceneNarrowsTheBaseToItsBounds) {
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  ASSERT_OK_AND_ASSIGN(auto object, LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  v1::LoadSceneRequest load;
  *load.mutable_scene() = PathSource(ProjectFile("configs/scenes/kitchen_basic.yaml"));
  load.set_esdf_resolution(0.04);  // not LoadSceneBuildsOnce's entry (one server serves the suite)
  ASSERT_OK_AND_ASSIGN(auto scene,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, load));
  v1::BuildVkcRequest request;
  request.set_robot_id(robot.robot_id());
  request.set_object_id(object.object_id());
  request.mutable_x_wo()->mutable_position()->set_x(1.5);
  ASSERT_OK_AND_ASSIGN(auto free,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, request));
  ASSERT_EQ(free.lower_limits_size(), free.dof_names_size());
  EXPECT_DOUBLE_EQ(free.lower_limits(0), -5.0);
  EXPECT_DOUBLE_EQ(free.upper_limits(1), 5.0);
  request.set_scene_id(scene.scene_id());
  ASSERT_OK_AND_ASSIGN(auto narrowed,
                       client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, request));
  EXPECT_NE(narrowed.vkc_id(), free.vkc_id());
  EXPECT_DOUBLE_EQ(narrowed.lower_limits(0), scene.bounds_min().x());
  EXPECT_DOUBLE_EQ(narrowed.upper_limits(0), scene.bounds_max().x());
  EXPECT_DOUBLE_EQ(narrowed.lower_limits(1), scene.bounds_min().y());
  EXPECT_DOUBLE_EQ(narrowed.upper_limits(1), scene.bounds_max().y());
  for (int i = 2; i < narrowed.dof_names_size(); ++i) {  // yaw, arm, object: untouched
    EXPECT_EQ(narrowed.lower_limits(i), free.lower_limits(i)) << narrowed.dof_names(i);
  }
  request.set_scene_id("scene-unknown");
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, request),
              StatusIs(absl::StatusCode::kNotFound, ::testing::_));
}

TEST_F(ModelRpcTest, ListCacheAndEvictThenNotFoundSaysEvicted) {
  ASSERT_OK_AND_ASSIGN(auto object, LoadObject(ProjectFile("configs/objects/fridge.yaml")));
  v1::ListCacheRequest list;
  list.set_kind("object");
  ASSERT_OK_AND_ASSIGN(auto listed,
                       client_->Call(client_->stub(), &v1::Planner::Stub::ListCache, list));
  bool found = false;
  for (const auto& e : listed.entries())
    found = found || (e.id() == object.object_id() && e.name() == "fridge");
  EXPECT_TRUE(found);
  v1::EvictRequest evict;
  evict.add_ids(object.object_id());
  ASSERT_OK_AND_ASSIGN(auto evicted,
                       client_->Call(client_->stub(), &v1::Planner::Stub::Evict, evict));
  ASSERT_EQ(evicted.evicted_size(), 1);
  v1::BuildVkcRequest build;
  build.set_robot_id("robot-0000");
  build.set_object_id(object.object_id());
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("unknown robot id")));
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  build.set_robot_id(robot.robot_id());
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::BuildVkc, build),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("was evicted")));
  // Loading again brings it back under the same id.
  ASSERT_OK_AND_ASSIGN(auto reloaded, LoadObject(ProjectFile("configs/objects/fridge.yaml")));
  EXPECT_EQ(reloaded.object_id(), object.object_id());
  EXPECT_FALSE(reloaded.cache_hit());
}

TEST_F(ModelRpcTest, LoadSceneBuildsOnceAndChecksEveryReferencedFile) {
  v1::LoadSceneRequest request;
  *request.mutable_scene() = PathSource(ProjectFile("configs/scenes/kitchen_basic.yaml"));
  request.set_esdf_resolution(0.05);
  ASSERT_OK_AND_ASSIGN(auto first,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, request));
  EXPECT_THAT(first.scene_id(), ::testing::StartsWith("scene-"));
  EXPECT_FALSE(first.cache_hit());
  EXPECT_EQ(first.num_elements(), 8u);
  EXPECT_DOUBLE_EQ(first.bounds_min().x(), -2.5);
  EXPECT_DOUBLE_EQ(first.bounds_max().z(), 2.5);
  ASSERT_OK_AND_ASSIGN(auto second,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, request));
  EXPECT_EQ(second.scene_id(), first.scene_id());
  EXPECT_TRUE(second.cache_hit());
  request.set_esdf_resolution(0.1);  // another field is another entry
  ASSERT_OK_AND_ASSIGN(auto coarse,
                       client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, request));
  EXPECT_NE(coarse.scene_id(), first.scene_id());

  // Files named inside an inline scene are held to the asset roots too.
  v1::LoadSceneRequest escape;
  escape.mutable_scene()->set_inline_text(
      "elements:\n  - {name: m, type: mesh, file: /etc/hostname}\n");
  EXPECT_THAT(
      client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, escape),
      StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("outside the allowed asset roots")));
  escape.mutable_scene()->set_inline_text(
      "elements:\n  - {name: m, type: mesh, file: relative.obj}\n");
  EXPECT_THAT(
      client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, escape),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("must be an absolute server path")));
  v1::LoadSceneRequest bad_resolution = request;
  bad_resolution.set_esdf_resolution(-1);
  EXPECT_THAT(client_->Call(client_->stub(), &v1::Planner::Stub::LoadScene, bad_resolution),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("esdf_resolution")));
}

TEST_F(ModelRpcTest, CacheMetricsFollowLoadsAndHits) {
  ASSERT_OK(LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")).status());
  ASSERT_OK(LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")).status());
  ASSERT_OK_AND_ASSIGN(std::string body, HttpGet(server_->metrics_address(), "/metrics"));
  auto value = [&body](const std::string& prefix) {
    // A sample line: "<name{labels}> <value>" at the start of a line.
    const auto at = body.find("\n" + prefix + " ");
    if (at == std::string::npos) return -1.0;
    const auto end = body.find('\n', at + 1);
    const auto space = body.rfind(' ', end);
    return std::stod(body.substr(space + 1, end - space - 1));
  };
  EXPECT_GE(value("automoma_cache_entries{kind=\"robot\"}"), 1);
  EXPECT_GT(value("automoma_cache_bytes{kind=\"robot\"}"), 1000);
  EXPECT_GE(value("automoma_cache_hits_total{kind=\"robot\"}"), 1);
  EXPECT_GE(value("automoma_cache_misses_total{kind=\"robot\"}"), 1);
  EXPECT_GE(value("automoma_cache_evictions_total{kind=\"object\"}"), 0);
  EXPECT_GE(value("automoma_valid_trajectories_total"), 0);
}

struct BadRequest {
  std::string name;
  std::function<absl::Status(Client&, const std::string& robot_id)> call;
  absl::StatusCode code;
  std::string message;
};

TEST_F(ModelRpcTest, BadInputGetsPreciseErrorsAndServerStaysHealthy) {
  ASSERT_OK_AND_ASSIGN(auto robot, LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")));
  const int dofs = robot.dof_names_size();
  auto fk_with = [dofs, &robot](std::function<void(v1::JointVector&)> edit) {
    return [dofs, edit, &robot](Client& c, const std::string& id) {
      v1::ForwardKinematicsRequest r;
      r.set_model_id(id);
      auto* j = r.add_configurations();
      for (int i = 0; i < dofs; ++i) {
        j->add_names(robot.dof_names(i));
        j->add_values(0.0);
      }
      edit(*j);
      return c.Call(c.stub(), &v1::Planner::Stub::ForwardKinematics, r).status();
    };
  };
  const std::string outside =
      (std::filesystem::path(AUTOMOMA_SOURCE_DIR) / "configs/../README.md").string();
  std::vector<BadRequest> cases = {
      {"path escape",
       [&](Client& c, const std::string&) {
         v1::LoadRobotRequest r;
         r.mutable_config()->set_path(outside);
         return c.Call(c.stub(), &v1::Planner::Stub::LoadRobot, r).status();
       },
       absl::StatusCode::kPermissionDenied, "outside the allowed asset roots"},
      {"absolute escape",
       [&](Client& c, const std::string&) {
         v1::LoadObjectRequest r;
         r.mutable_config()->set_path("/etc/passwd");
         return c.Call(c.stub(), &v1::Planner::Stub::LoadObject, r).status();
       },
       absl::StatusCode::kPermissionDenied, "outside the allowed asset roots"},
      {"missing file",
       [&](Client& c, const std::string&) {
         v1::LoadRobotRequest r;
         r.mutable_config()->set_path(ProjectFile("configs/robots/none.yaml"));
         return c.Call(c.stub(), &v1::Planner::Stub::LoadRobot, r).status();
       },
       absl::StatusCode::kNotFound, "none.yaml"},
      {"empty source",
       [&](Client& c, const std::string&) {
         return c.Call(c.stub(), &v1::Planner::Stub::LoadRobot, v1::LoadRobotRequest()).status();
       },
       absl::StatusCode::kInvalidArgument, "config is empty"},
      {"malformed inline urdf",
       [&](Client& c, const std::string&) {
         v1::LoadObjectRequest r;
         r.mutable_config()->set_inline_text(
             "<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent "
             "link='a'/><child link='b'/></joint></robot>");
         return c.Call(c.stub(), &v1::Planner::Stub::LoadObject, r).status();
       },
       absl::StatusCode::kInvalidArgument, "<string>"},
      {"unknown model id", fk_with([](v1::JointVector&) {}), absl::StatusCode::kNotFound,
       "unknown"},
      {"missing joint",
       [&](Client& c, const std::string& id) {
         return fk_with([](v1::JointVector& j) {
           j.mutable_names()->RemoveLast();
           j.mutable_values()->RemoveLast();
         })(c, id);
       },
       absl::StatusCode::kInvalidArgument, "is missing"},
      {"nan value",
       [&](Client& c, const std::string& id) {
         return fk_with([](v1::JointVector& j) { j.set_values(2, std::nan("")); })(c, id);
       },
       absl::StatusCode::kInvalidArgument, "is not finite"},
      {"extra joint",
       [&](Client& c, const std::string& id) {
         return fk_with([](v1::JointVector& j) {
           j.add_names("elbow_extra");
           j.add_values(0.0);
         })(c, id);
       },
       absl::StatusCode::kInvalidArgument, "'elbow_extra' is not a DoF"},
      {"names values mismatch",
       [&](Client& c, const std::string& id) {
         return fk_with([](v1::JointVector& j) { j.add_values(0.0); })(c, id);
       },
       absl::StatusCode::kInvalidArgument, "names but"},
      {"oversize batch",
       [&](Client& c, const std::string& id) {
         v1::ForwardKinematicsRequest r;
         r.set_model_id(id);
         for (int i = 0; i < 65; ++i) r.add_configurations();
         return c.Call(c.stub(), &v1::Planner::Stub::ForwardKinematics, r).status();
       },
       absl::StatusCode::kResourceExhausted, "max_batch_size of 64"},
      {"unknown link",
       [&](Client& c, const std::string& id) {
         v1::ForwardKinematicsRequest r;
         r.set_model_id(id);
         r.add_links("no_such_link");
         return c.Call(c.stub(), &v1::Planner::Stub::ForwardKinematics, r).status();
       },
       absl::StatusCode::kInvalidArgument, "'no_such_link' is not a link"},
      {"bad quaternion",
       [&](Client& c, const std::string& id) {
         v1::BuildVkcRequest r;
         r.set_robot_id(id);
         r.set_object_id("object-x");
         r.mutable_x_wo()->mutable_orientation()->set_w(3.0);
         return c.Call(c.stub(), &v1::Planner::Stub::BuildVkc, r).status();
       },
       absl::StatusCode::kInvalidArgument, "expected a unit quaternion"},
      {"grasp out of range",
       [&](Client& c, const std::string& id) {
         v1::LoadObjectRequest lo;
         lo.mutable_config()->set_path(ProjectFile("configs/objects/dishwasher.yaml"));
         auto obj = c.Call(c.stub(), &v1::Planner::Stub::LoadObject, lo);
         if (!obj.ok()) return obj.status();
         v1::BuildVkcRequest r;
         r.set_robot_id(id);
         r.set_object_id(obj->object_id());
         r.set_grasp_index(99);
         return c.Call(c.stub(), &v1::Planner::Stub::BuildVkc, r).status();
       },
       absl::StatusCode::kInvalidArgument, "grasp index 99 is out of range"},
      {"bad cache kind",
       [&](Client& c, const std::string&) {
         v1::ListCacheRequest r;
         r.set_kind("potatoes");
         return c.Call(c.stub(), &v1::Planner::Stub::ListCache, r).status();
       },
       absl::StatusCode::kInvalidArgument, "unknown cache kind"},
      {"evict nothing",
       [&](Client& c, const std::string&) {
         return c.Call(c.stub(), &v1::Planner::Stub::Evict, v1::EvictRequest()).status();
       },
       absl::StatusCode::kInvalidArgument, "needs ids"},
      {"evict unknown",
       [&](Client& c, const std::string&) {
         v1::EvictRequest r;
         r.add_ids("robot-nothing");
         return c.Call(c.stub(), &v1::Planner::Stub::Evict, r).status();
       },
       absl::StatusCode::kNotFound, "unknown cache id"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string id = c.name == "unknown model id" ? "robot-doesnotexist" : robot.robot_id();
    EXPECT_THAT(c.call(*client_, id), StatusIs(c.code, HasSubstr(c.message)));
  }
  ASSERT_OK_AND_ASSIGN(HealthState health, client_->CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
  ASSERT_OK(LoadRobot(ProjectFile("configs/robots/summit_franka.yaml")).status());
}

}  // namespace
}  // namespace automoma
