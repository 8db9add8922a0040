// The typed client API (LoadObject, LoadScene, BuildVkc, ForwardKinematics,
// ListCache, Evict) and the CLI commands built on it (`fk --server`, `vkc`),
// against the real automoma-server over a real socket. References are the
// engine called in-process (AssembleRobot, LoadObjectConfig, BuildVkc,
// ForwardKinematics) and the local `fk` command.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "client/client.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/service/rpc_fixture.h"

namespace automoma {
namespace {

using ::automoma::testing::FileText;

using ::automoma::testing::ProjectFile;
using ::automoma::testing::RunCli;
using ::automoma::testing::StatusIs;
using ::testing::_;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kRobot = "configs/robots/summit_franka.yaml";

// A server on ephemeral ports and a client of it, one per test.
class ClientTypedTest : public ::automoma::testing::ServerPerTest {
 protected:
  void SetUp() override { StartServer({"--config", ProjectFile("configs/server.yaml")}, 20.0); }
};

// Uniform in the limits; unbounded DoF (the planar base) in [-2, 2].
Eigen::VectorXd RandomState(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd x(model.num_dofs);
  for (int i = 0; i < model.num_dofs; ++i) {
    const double lo = std::max(model.lower[i], -2.0), hi = std::min(model.upper[i], 2.0);
    x[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return x;
}

// Every link pose of `answer` equals the in-process FK of `model` at `x`
// (rotation as a matrix, so the quaternion's sign does not matter).
void ExpectPosesEqualEngine(const Model& model, const Eigen::VectorXd& x, const LinkPoseMap& answer,
                            const std::vector<std::string>& links) {
  Data data(model);
  ForwardKinematics(model, data, x);
  const std::vector<std::string>& names = links.empty() ? model.link_names : links;
  ASSERT_EQ(answer.size(), names.size());
  for (const std::string& name : names) {
    const int link = model.LinkIndex(name);
    ASSERT_GE(link, 0) << name;
    const auto it = answer.find(name);
    ASSERT_NE(it, answer.end()) << name;
    EXPECT_LT((it->second.translation() - data.X_WL[link].translation()).cwiseAbs().maxCoeff(),
              1e-9)
        << name;
    EXPECT_LT((it->second.linear() - data.X_WL[link].linear()).cwiseAbs().maxCoeff(), 1e-9) << name;
  }
}

// An overloaded server answers UNAVAILABLE with grpc-retry-pushback-ms
// (issue 14); the client waits that long instead of its own backoff.
TEST(ClientRetryTest, PushbackTrailerSetsTheRetryDelay) {
  using Trailers = std::multimap<grpc::string_ref, grpc::string_ref>;
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{}), 0.05);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"grpc-retry-pushback-ms", "250"}}), 0.25);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"grpc-retry-pushback-ms", "0"}}), 0.0);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"grpc-retry-pushback-ms", "junk"}}), 0.05);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"grpc-retry-pushback-ms", "-5"}}), 0.05);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"grpc-retry-pushback-ms", "600000"}}), 10.0);
  EXPECT_DOUBLE_EQ(RetryDelaySeconds(0.05, Trailers{{"other", "250"}}), 0.05);
}

TEST(ClientWireTest, PoseRoundTripsAndBadPosesAreRefused) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.3, -1.2, 2.5);
  X.linear() = Eigen::AngleAxisd(2.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const v1::Pose wire = PoseToWire(X);
  EXPECT_GE(wire.orientation().w(), 0.0);  // canonical hemisphere
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d back, PoseFromWire(wire));
  EXPECT_LT((back.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-15);

  v1::Pose position_only;
  position_only.mutable_position()->set_x(1.0);
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d p, PoseFromWire(position_only));
  EXPECT_TRUE(p.linear().isIdentity(0.0));
  v1::Pose nan = wire;
  nan.mutable_position()->set_y(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(PoseFromWire(nan),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-finite")));
  v1::Pose scaled = wire;
  scaled.mutable_orientation()->set_w(3.0);
  EXPECT_THAT(PoseFromWire(scaled),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unit quaternion")));

  v1::LoadObjectResponse object;
  object.add_grasps()->set_name("a");
  object.add_grasps()->set_name("b");
  ASSERT_OK_AND_ASSIGN(const uint32_t b, GraspIndex(object, "b"));
  EXPECT_EQ(b, 1u);
  EXPECT_THAT(GraspIndex(object, "c"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("it has: a, b")));

  // A state of the wrong size never leaves the client; the answer's count is checked.
  EXPECT_THAT(MakeForwardKinematicsRequest("robot-x", {"a", "b"}, {Eigen::VectorXd::Zero(3)}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("states[0] has 3 values; dof_names has 2")));
  EXPECT_THAT(LinkPosesFromWire(v1::ForwardKinematicsResponse(), 1),
              StatusIs(absl::StatusCode::kInvalidArgument, _));
}

TEST_F(ClientTypedTest, LoadObjectAndSceneIdsAreStable) {
  const std::string object_yaml = ProjectFile("configs/objects/wall_cabinet.yaml");
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse first, client_->LoadObject(object_yaml));
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse second, client_->LoadObject(object_yaml));
  EXPECT_THAT(first.object_id(), ::testing::StartsWith("object-"));
  EXPECT_EQ(first.object_id(), second.object_id());
  EXPECT_FALSE(first.cache_hit());
  EXPECT_TRUE(second.cache_hit());
  ASSERT_OK_AND_ASSIGN(const ObjectDescription object, LoadObjectConfig(object_yaml));
  ASSERT_EQ(first.grasps_size(), static_cast<int>(object.grasps.size()));
  for (size_t g = 0; g < object.grasps.size(); ++g) {
    EXPECT_EQ(first.grasps(g).name(), object.grasps[g].name);
    ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X, PoseFromWire(first.grasps(g).x_hg()));
    EXPECT_LT((X.matrix() - object.grasps[g].X_HG.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(first.fixed_link(), object.fixed_link);

  // Inline content: a bare URDF (no meshes), same text twice → same id.
  const std::string urdf = FileText(ProjectFile("configs/objects/dishwasher.urdf"));
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse inline1,
                       client_->LoadObject(InlineAsset{urdf}));
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse inline2,
                       client_->LoadObject(InlineAsset{urdf}));
  EXPECT_EQ(inline1.object_id(), inline2.object_id());
  EXPECT_NE(inline1.object_id(), first.object_id());
  EXPECT_THAT(std::vector<std::string>(inline1.joint_names().begin(), inline1.joint_names().end()),
              ::testing::UnorderedElementsAre("door_joint", "rack_joint"));

  const std::string scene_yaml = ProjectFile("configs/scenes/kitchen_basic.yaml");
  ASSERT_OK_AND_ASSIGN(const v1::LoadSceneResponse scene1, client_->LoadScene(scene_yaml, 0.1));
  ASSERT_OK_AND_ASSIGN(const v1::LoadSceneResponse scene2, client_->LoadScene(scene_yaml, 0.1));
  EXPECT_THAT(scene1.scene_id(), ::testing::StartsWith("scene-"));
  EXPECT_EQ(scene1.scene_id(), scene2.scene_id());
  EXPECT_TRUE(scene2.cache_hit());
  EXPECT_EQ(scene1.num_elements(), 8u);  // floor, 2 walls, 4 objects, table
  EXPECT_DOUBLE_EQ(scene1.bounds_min().x(), -2.5);
  EXPECT_DOUBLE_EQ(scene1.bounds_max().z(), 2.5);
  const std::string boxes =
      "name: two_boxes\nbounds: {min: [-1, -1, 0], max: [1, 1, 1]}\nelements:\n"
      "  - {name: a, type: box, size: [0.2, 0.2, 0.2], xyz: [0.5, 0, 0.1]}\n"
      "  - {name: b, type: box, size: [0.2, 0.2, 0.2], xyz: [-0.5, 0, 0.1]}\n";
  ASSERT_OK_AND_ASSIGN(const v1::LoadSceneResponse inline_scene,
                       client_->LoadScene(InlineAsset{boxes}, 0.05));
  ASSERT_OK_AND_ASSIGN(const v1::LoadSceneResponse inline_again,
                       client_->LoadScene(InlineAsset{boxes}, 0.05));
  EXPECT_EQ(inline_scene.scene_id(), inline_again.scene_id());
  EXPECT_EQ(inline_scene.num_elements(), 2u);

  // Outside the asset roots: the server's PERMISSION_DENIED, carried through.
  EXPECT_THAT(client_->LoadObject("/etc/hostname"),
              StatusIs(absl::StatusCode::kPermissionDenied, _));
  EXPECT_THAT(client_->LoadScene("/no/such/scene.yaml"),
              StatusIs(absl::StatusCode::kPermissionDenied, _));
}

// The in-process VKC the server should have built for the same inputs.
absl::StatusOr<Vkc> LocalVkc(const std::string& object_yaml, int grasp,
                             const Eigen::Isometry3d& X_WO,
                             const std::map<std::string, double>& state) {
  AUTOMOMA_ASSIGN_OR_RETURN(const RobotConfig config, ReadRobotConfigFile(ProjectFile(kRobot)));
  AUTOMOMA_ASSIGN_OR_RETURN(const RobotDescription robot, AssembleRobot(config));
  AUTOMOMA_ASSIGN_OR_RETURN(const ObjectDescription object, LoadObjectConfig(object_yaml));
  return ::automoma::testing::BuildObjectVkc(
      robot, object, object.grasps[grasp],
      {.X_W_root = X_WO,
       .joint_values = state,
       .constraint = object.is_rigid() ? ChainConstraint::kFree : ChainConstraint::kFixed});
}

TEST_F(ClientTypedTest, BuildVkcMatchesInProcessVkc) {
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse robot, client_->LoadRobot(ProjectFile(kRobot)));
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(1.2, 0.1, 0.0);
  X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const std::string name : {"wall_cabinet", "dishwasher", "fridge", "base_cabinet_drawer"}) {
    SCOPED_TRACE(name);
    const std::string object_yaml = ProjectFile("configs/objects/" + name + ".yaml");
    ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse object, client_->LoadObject(object_yaml));
    const int grasp = object.grasps_size() - 1;  // the last grasp, by name
    ASSERT_OK_AND_ASSIGN(const uint32_t index, GraspIndex(object, object.grasps(grasp).name()));
    ASSERT_EQ(index, static_cast<uint32_t>(grasp));
    std::map<std::string, double> state;
    state[object.joint_names(0)] = 0.05;
    ASSERT_OK_AND_ASSIGN(const VkcInfo vkc, client_->BuildVkc({.robot_id = robot.robot_id(),
                                                               .object_id = object.object_id(),
                                                               .grasp_index = index,
                                                               .X_WO = X_WO,
                                                               .object_state = state}));
    ASSERT_OK_AND_ASSIGN(const Vkc local, LocalVkc(object_yaml, grasp, X_WO, state));
    EXPECT_THAT(vkc.vkc_id, ::testing::StartsWith("vkc-"));
    EXPECT_THAT(vkc.dof_names, ElementsAreArray(local.model.dof_names));
    EXPECT_EQ(vkc.num_base_dofs, local.num_base_dofs);
    EXPECT_EQ(vkc.num_arm_dofs, local.num_arm_dofs);
    EXPECT_EQ(vkc.num_object_dofs, local.num_object_dofs);
    std::vector<int> signs;
    for (const VkcDof& dof : local.dofs) {
      if (dof.part == VkcDof::Part::kObject) signs.push_back(dof.sign > 0 ? 1 : -1);
    }
    EXPECT_THAT(vkc.object_dof_sign, ElementsAreArray(signs));
    EXPECT_FALSE(vkc.cache_hit);

    // The same grasp as an explicit pose gives the same chain.
    ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X_HG, PoseFromWire(object.grasps(grasp).x_hg()));
    ASSERT_OK_AND_ASSIGN(
        const VkcInfo explicit_grasp,
        client_->BuildVkc({.robot_id = robot.robot_id(),
                           .object_id = object.object_id(),
                           .grasp_pose = GraspPose{"explicit", object.grasps(grasp).link(), X_HG},
                           .X_WO = X_WO,
                           .object_state = state}));
    EXPECT_EQ(explicit_grasp.dof_names, vkc.dof_names);
  }
  // Same inputs again: the cached VKC.
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse cabinet,
                       client_->LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  const VkcSpec spec{
      .robot_id = robot.robot_id(), .object_id = cabinet.object_id(), .grasp_index = 1};
  ASSERT_OK_AND_ASSIGN(const VkcInfo a, client_->BuildVkc(spec));
  ASSERT_OK_AND_ASSIGN(const VkcInfo b, client_->BuildVkc(spec));
  EXPECT_EQ(a.vkc_id, b.vkc_id);
  EXPECT_TRUE(b.cache_hit);

  // Errors carried through the typed API with the server's code and message.
  VkcSpec bad = spec;
  bad.grasp_index = 99;
  EXPECT_THAT(client_->BuildVkc(bad),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("out of range")));
  bad = spec;
  bad.object_state = {{"no_such_joint", 0.1}};
  EXPECT_THAT(client_->BuildVkc(bad),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no_such_joint")));
  bad = spec;
  bad.object_id = "object-00000000000000000000000000000000";
  EXPECT_THAT(client_->BuildVkc(bad), StatusIs(absl::StatusCode::kNotFound, _));
}

TEST_F(ClientTypedTest, ForwardKinematicsEqualsTheEngine) {
  ASSERT_OK_AND_ASSIGN(const RobotConfig config, ReadRobotConfigFile(ProjectFile(kRobot)));
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, AssembleRobot(config));
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse loaded, client_->LoadRobot(ProjectFile(kRobot)));
  const std::vector<std::string> dofs(loaded.dof_names().begin(), loaded.dof_names().end());
  ASSERT_EQ(dofs, robot.model.dof_names);

  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> states;
  for (int k = 0; k < 16; ++k) states.push_back(RandomState(robot.model, rng));
  ASSERT_OK_AND_ASSIGN(const std::vector<LinkPoseMap> all,
                       client_->ForwardKinematics(loaded.robot_id(), dofs, states));
  ASSERT_EQ(all.size(), states.size());
  for (size_t k = 0; k < states.size(); ++k)
    ExpectPosesEqualEngine(robot.model, states[k], all[k], {});

  // A subset of links, and the states sent in another DoF order (mapped by name).
  const std::vector<std::string> links = {"panda_tcp", "panda_link4", robot.model.link_names[0]};
  std::vector<std::string> reversed(dofs.rbegin(), dofs.rend());
  std::vector<Eigen::VectorXd> reversed_states;
  for (const auto& x : states) reversed_states.push_back(x.reverse());
  ASSERT_OK_AND_ASSIGN(
      const std::vector<LinkPoseMap> some,
      client_->ForwardKinematics(loaded.robot_id(), reversed, reversed_states, links));
  for (size_t k = 0; k < states.size(); ++k)
    ExpectPosesEqualEngine(robot.model, states[k], some[k], links);

  // On a VKC (door at 0.3 rad): its model, its DoF names.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.9);
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse object,
                       client_->LoadObject(ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_OK_AND_ASSIGN(const VkcInfo vkc,
                       client_->BuildVkc({.robot_id = loaded.robot_id(),
                                          .object_id = object.object_id(),
                                          .grasp_index = 2,
                                          .X_WO = X_WO,
                                          .object_state = {{"door_joint", 0.3}}}));
  ASSERT_OK_AND_ASSIGN(const Vkc local, LocalVkc(ProjectFile("configs/objects/wall_cabinet.yaml"),
                                                 2, X_WO, {{"door_joint", 0.3}}));
  std::vector<Eigen::VectorXd> vkc_states;
  for (int k = 0; k < 8; ++k) vkc_states.push_back(RandomState(local.model, rng));
  ASSERT_OK_AND_ASSIGN(const std::vector<LinkPoseMap> vkc_poses,
                       client_->ForwardKinematics(vkc.vkc_id, vkc.dof_names, vkc_states));
  for (size_t k = 0; k < vkc_states.size(); ++k)
    ExpectPosesEqualEngine(local.model, vkc_states[k], vkc_poses[k], {});
}

TEST_F(ClientTypedTest, ForwardKinematicsErrorsKeepTheirCodes) {
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse loaded, client_->LoadRobot(ProjectFile(kRobot)));
  const std::vector<std::string> dofs(loaded.dof_names().begin(), loaded.dof_names().end());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs.size());
  // Unknown id: the server's NOT_FOUND.
  EXPECT_THAT(client_->ForwardKinematics("robot-00000000000000000000000000000000", dofs, {zero}),
              StatusIs(absl::StatusCode::kNotFound, _));
  // Wrong state size: refused in the client, before any RPC.
  EXPECT_THAT(client_->ForwardKinematics(loaded.robot_id(), dofs,
                                         {zero, Eigen::VectorXd::Zero(dofs.size() - 1)}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("states[1] has")));
  // A consistent but short DoF list: the server's INVALID_ARGUMENT names the missing DoF.
  const std::vector<std::string> short_dofs(dofs.begin(), dofs.end() - 1);
  EXPECT_THAT(client_->ForwardKinematics(loaded.robot_id(), short_dofs,
                                         {Eigen::VectorXd::Zero(dofs.size() - 1)}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(dofs.back())));
  // A name that is not a DoF, an unknown link, a NaN.
  std::vector<std::string> renamed = dofs;
  renamed[0] = "not_a_dof";
  EXPECT_THAT(client_->ForwardKinematics(loaded.robot_id(), renamed, {zero}),
              StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(client_->ForwardKinematics(loaded.robot_id(), dofs, {zero}, {"nowhere"}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'nowhere' is not a link")));
  Eigen::VectorXd nan = zero;
  nan[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(client_->ForwardKinematics(loaded.robot_id(), dofs, {nan}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not finite")));
  // No states: an empty answer, not an error.
  ASSERT_OK_AND_ASSIGN(const auto none, client_->ForwardKinematics(loaded.robot_id(), dofs, {}));
  EXPECT_TRUE(none.empty());
}

TEST_F(ClientTypedTest, ListCacheAndEvict) {
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse robot, client_->LoadRobot(ProjectFile(kRobot)));
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse object,
                       client_->LoadObject(ProjectFile("configs/objects/fridge.yaml")));
  ASSERT_OK_AND_ASSIGN(const VkcInfo vkc, client_->BuildVkc({.robot_id = robot.robot_id(),
                                                             .object_id = object.object_id()}));
  ASSERT_OK(client_->LoadRobot(ProjectFile(kRobot)).status());  // a hit

  ASSERT_OK_AND_ASSIGN(const std::vector<CacheEntryInfo> all, client_->ListCache());
  auto find = [](const std::vector<CacheEntryInfo>& entries,
                 const std::string& id) -> const CacheEntryInfo* {
    for (const auto& e : entries) {
      if (e.id == id) return &e;
    }
    return nullptr;
  };
  ASSERT_EQ(all.size(), 3u);
  const CacheEntryInfo* r = find(all, robot.robot_id());
  const CacheEntryInfo* o = find(all, object.object_id());
  const CacheEntryInfo* v = find(all, vkc.vkc_id);
  ASSERT_TRUE(r && o && v);
  EXPECT_EQ(r->kind, "robot");
  EXPECT_EQ(r->name, "summit_franka");
  EXPECT_GE(r->hits, 1u);
  EXPECT_GT(r->bytes, 0u);
  EXPECT_EQ(o->kind, "object");
  EXPECT_EQ(v->kind, "vkc");
  ASSERT_OK_AND_ASSIGN(const std::vector<CacheEntryInfo> robots, client_->ListCache("robot"));
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].id, robot.robot_id());
  EXPECT_THAT(client_->ListCache("widgets"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("widgets")));

  // The VKC holds its robot: evicting the robot first reports it in use and keeps it.
  ASSERT_OK_AND_ASSIGN(const EvictResult held, client_->Evict({robot.robot_id()}));
  EXPECT_TRUE(held.evicted.empty());
  EXPECT_THAT(held.in_use, ElementsAreArray({robot.robot_id()}));
  const std::vector<std::string> dofs(robot.dof_names().begin(), robot.dof_names().end());
  ASSERT_OK(client_->ForwardKinematics(robot.robot_id(), dofs, {Eigen::VectorXd::Zero(dofs.size())})
                .status());

  // Evict the VKC, then the robot: each id then answers NOT_FOUND, saying it was evicted.
  ASSERT_OK_AND_ASSIGN(const EvictResult vkc_gone, client_->Evict({vkc.vkc_id}));
  EXPECT_THAT(vkc_gone.evicted, ElementsAreArray({vkc.vkc_id}));
  EXPECT_THAT(client_->ForwardKinematics(vkc.vkc_id, vkc.dof_names,
                                         {Eigen::VectorXd::Zero(vkc.dof_names.size())}),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("evicted")));
  ASSERT_OK_AND_ASSIGN(const EvictResult robot_gone, client_->Evict({robot.robot_id()}));
  EXPECT_THAT(robot_gone.evicted, ElementsAreArray({robot.robot_id()}));
  EXPECT_TRUE(robot_gone.in_use.empty());
  EXPECT_THAT(
      client_->ForwardKinematics(robot.robot_id(), dofs, {Eigen::VectorXd::Zero(dofs.size())}),
      StatusIs(absl::StatusCode::kNotFound, HasSubstr("evicted")));
  EXPECT_THAT(
      client_->BuildVkc(
          {.robot_id = robot.robot_id(), .object_id = object.object_id(), .grasp_index = 1}),
      StatusIs(absl::StatusCode::kNotFound, HasSubstr("evicted")));
  ASSERT_OK_AND_ASSIGN(const std::vector<CacheEntryInfo> after, client_->ListCache());
  EXPECT_EQ(find(after, robot.robot_id()), nullptr);
  EXPECT_EQ(find(after, vkc.vkc_id), nullptr);
  EXPECT_NE(find(after, object.object_id()), nullptr);

  // Unknown ids and an empty list are refused; EvictAll empties the cache.
  EXPECT_THAT(client_->Evict({"robot-00000000000000000000000000000000"}),
              StatusIs(absl::StatusCode::kNotFound, _));
  EXPECT_THAT(client_->Evict({}), StatusIs(absl::StatusCode::kInvalidArgument, _));
  ASSERT_OK_AND_ASSIGN(const EvictResult everything, client_->EvictAll());
  EXPECT_THAT(everything.evicted, ElementsAreArray({object.object_id()}));
  ASSERT_OK_AND_ASSIGN(const std::vector<CacheEntryInfo> empty, client_->ListCache());
  EXPECT_TRUE(empty.empty());
  // Loading again works and gives the same content id.
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse reloaded,
                       client_->LoadRobot(ProjectFile(kRobot)));
  EXPECT_EQ(reloaded.robot_id(), robot.robot_id());
  EXPECT_FALSE(reloaded.cache_hit());
}

// Parses the `fk` JSON into link → (position, orientation as a matrix).
std::map<std::string, Eigen::Isometry3d> FkJsonPoses(const nlohmann::json& json) {
  std::map<std::string, Eigen::Isometry3d> poses;
  for (const auto& [name, link] : json.at("links").items()) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const auto& p = link.at("position");
    const auto& q = link.at("orientation_wxyz");
    X.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    X.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                    q[3].get<double>())
                     .normalized()
                     .toRotationMatrix();
    poses[name] = X;
  }
  return poses;
}

// Client::PlanMotion maps states and answers by DoF name: the same item
// asked in a permuted DoF order gives the same trajectory, rows permuted,
// as the raw PlanMotion RPC in the server's order. Client-side refusals
// (a state of the wrong size, zero or two goals) never reach the server.
TEST_F(ClientTypedTest, PlanMotionMapsStatesAndAnswersByDofName) {
  ASSERT_OK_AND_ASSIGN(const auto robot, client_->LoadRobot(ProjectFile(kRobot)));
  const std::vector<std::string> dofs(robot.dof_names().begin(), robot.dof_names().end());
  const int n = static_cast<int>(dofs.size());
  ASSERT_OK_AND_ASSIGN(const RobotDescription local, LoadRobotConfig(ProjectFile(kRobot)));
  const Eigen::VectorXd start = local.retract_config;
  Eigen::VectorXd goal = start;
  goal[local.model.DofIndex("panda_joint1")] += 0.4;
  goal[local.model.DofIndex("base_x")] += 0.3;
  v1::PlanOptions options;
  options.set_random_seed(5);
  options.set_num_seeds(8);

  // The raw RPC in the server's order.
  v1::PlanMotionRequest raw;
  raw.set_robot_id(robot.robot_id());
  *raw.mutable_options() = options;
  auto* item = raw.add_items();
  for (int i = 0; i < n; ++i) {
    item->mutable_start()->add_names(dofs[i]);
    item->mutable_start()->add_values(start[i]);
    item->mutable_goal()->mutable_joints()->add_names(dofs[i]);
    item->mutable_goal()->mutable_joints()->add_values(goal[i]);
  }
  ASSERT_OK_AND_ASSIGN(const auto response,
                       client_->Call(client_->stub(), &v1::Planner::Stub::PlanMotion, raw));
  ASSERT_EQ(response.results_size(), 1);
  ASSERT_EQ(response.results(0).status(), v1::SUCCESS) << response.results(0).message();
  const v1::Trajectory& t = response.results(0).trajectory();
  ASSERT_EQ(std::vector<std::string>(t.joint_names().begin(), t.joint_names().end()), dofs);

  // Typed, reversed order.
  const std::vector<std::string> reversed(dofs.rbegin(), dofs.rend());
  const Eigen::VectorXd start_r = start.reverse(), goal_r = goal.reverse();
  ASSERT_OK_AND_ASSIGN(
      const auto answers,
      client_->PlanMotion(robot.robot_id(), reversed,
                          {MotionItemSpec{.start = start_r, .goal_joints = goal_r}}, options));
  ASSERT_EQ(answers.size(), 1u);
  const PlanAnswer& a = answers[0];
  ASSERT_EQ(a.status, v1::SUCCESS) << a.message;
  EXPECT_EQ(a.source, response.results(0).source());
  EXPECT_EQ(a.spline_repairs, static_cast<int>(response.results(0).spline_repairs()));
  ASSERT_EQ(a.X.rows(), n);
  ASSERT_EQ(a.X.cols(), static_cast<int>(t.num_waypoints()));
  EXPECT_DOUBLE_EQ(a.dt, t.dt());
  for (uint32_t k = 0; k < t.num_waypoints(); ++k) {
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(a.X(n - 1 - i, k), t.positions(k * n + i)) << k << " " << i;
  }

  EXPECT_THAT(
      client_
          ->PlanMotion(robot.robot_id(), dofs,
                       {MotionItemSpec{.start = start.head(3), .goal_joints = goal}})
          .status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("items[0].start has 3 values")));
  EXPECT_THAT(
      client_->PlanMotion(robot.robot_id(), dofs, {MotionItemSpec{.start = start}}).status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("items[0] has 0 goals")));
  MotionItemSpec two{
      .start = start, .goal_joints = goal, .goal_X_WL = Eigen::Isometry3d::Identity()};
  EXPECT_THAT(client_->PlanMotion(robot.robot_id(), dofs, {two}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("items[0] has 2 goals")));
}

TEST_F(ClientTypedTest, CliFkOnTheServerEqualsLocalFk) {
  const std::string robot_yaml = ProjectFile(kRobot);
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse robot, client_->LoadRobot(robot_yaml));
  const std::string joints =
      " --joint base_x=0.5 --joint base_y=-0.2 --joint base_yaw=0.7 --joint panda_joint2=0.4"
      " --joint panda_joint4=-1.9 --joint panda_joint7=2.2";
  for (const std::string& links :
       {std::string(), std::string(" --link panda_tcp --link panda_link3")}) {
    SCOPED_TRACE(links);
    const auto local = RunCli("fk " + robot_yaml + joints + links);
    ASSERT_EQ(local.exit_code, 0) << local.output;
    const auto remote =
        RunCli("--server " + server_->grpc_address() + " fk " + robot_yaml + joints + links);
    ASSERT_EQ(remote.exit_code, 0) << remote.output;
    const nlohmann::json l = nlohmann::json::parse(local.output),
                         r = nlohmann::json::parse(remote.output);
    EXPECT_EQ(r.at("model"), l.at("model"));
    EXPECT_THAT(r.at("model_id").get<std::string>(), ::testing::StartsWith("robot-"));
    ASSERT_EQ(r.at("joints").size(), l.at("joints").size());
    for (const auto& [name, value] : l.at("joints").items()) {
      EXPECT_NEAR(r.at("joints").at(name).get<double>(), value.get<double>(), 1e-12) << name;
    }
    const auto lp = FkJsonPoses(l), rp = FkJsonPoses(r);
    ASSERT_EQ(rp.size(), lp.size());
    EXPECT_EQ(lp.size(), links.empty() ? static_cast<size_t>(robot.link_names_size()) : 2u);
    for (const auto& [name, X] : lp) {
      ASSERT_TRUE(rp.contains(name)) << name;
      EXPECT_LT((rp.at(name).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9) << name;
    }
  }
  // The server's and the CLI's errors, with the code.
  const auto bad_link =
      RunCli("--server " + server_->grpc_address() + " fk " + robot_yaml + " --link nowhere");
  EXPECT_EQ(bad_link.exit_code, 1);
  EXPECT_THAT(bad_link.output, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(bad_link.output, HasSubstr("'nowhere' is not a link"));
  const auto bad_joint =
      RunCli("--server " + server_->grpc_address() + " fk " + robot_yaml + " --joint nope=1");
  EXPECT_EQ(bad_joint.exit_code, 1);
  EXPECT_THAT(bad_joint.output, HasSubstr("'nope' is not a degree of freedom of summit_franka"));
  const auto outside = RunCli("--server " + server_->grpc_address() + " fk /etc/hostname");
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_THAT(outside.output, HasSubstr("PERMISSION_DENIED"));
  const auto help = RunCli("fk --help");
  EXPECT_THAT(help.output, HasSubstr("ForwardKinematics RPC"));
}

TEST_F(ClientTypedTest, CliVkcPrintsTheTypedApisDofNames) {
  const std::string robot_yaml = ProjectFile(kRobot),
                    object_yaml = ProjectFile("configs/objects/dishwasher.yaml");
  ASSERT_OK_AND_ASSIGN(const v1::LoadRobotResponse robot, client_->LoadRobot(robot_yaml));
  ASSERT_OK_AND_ASSIGN(const v1::LoadObjectResponse object, client_->LoadObject(object_yaml));
  ASSERT_GE(object.grasps_size(), 2);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(1.5, -0.2, 0.0);
  X_WO.linear() = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_OK_AND_ASSIGN(const VkcInfo typed, client_->BuildVkc({.robot_id = robot.robot_id(),
                                                               .object_id = object.object_id(),
                                                               .grasp_index = 1,
                                                               .X_WO = X_WO}));
  const std::string prefix = "--server " + server_->grpc_address() + " vkc " + robot_yaml + " " +
                             object_yaml + " --object-xyz 1.5 -0.2 0 --object-yaw 0.25";
  for (const std::string& grasp :
       {std::string(" --grasp 1"), " --grasp-name " + object.grasps(1).name()}) {
    SCOPED_TRACE(grasp);
    const auto result = RunCli(prefix + grasp);
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const nlohmann::json json = nlohmann::json::parse(result.output);
    EXPECT_EQ(json.at("dof_names").get<std::vector<std::string>>(), typed.dof_names);
    EXPECT_EQ(json.at("vkc_id"), typed.vkc_id);  // same inputs → the same cached chain
    EXPECT_EQ(json.at("robot_id"), robot.robot_id());
    EXPECT_EQ(json.at("object_id"), object.object_id());
    EXPECT_EQ(json.at("grasp").at("index"), 1);
    EXPECT_EQ(json.at("num_object_dofs"), typed.num_object_dofs);
    EXPECT_EQ(json.at("object_dof_sign").get<std::vector<int>>(), typed.object_dof_sign);
    EXPECT_TRUE(json.at("cache_hit").get<bool>());
  }
  // Both object joints left actuated: one more DoF than the default task.
  const auto both = RunCli(prefix + " --task-joint door_joint --task-joint rack_joint");
  ASSERT_EQ(both.exit_code, 0) << both.output;
  EXPECT_EQ(nlohmann::json::parse(both.output).at("num_object_dofs").get<int>(),
            typed.num_object_dofs + 1);

  const auto bad = RunCli(prefix + " --grasp-name nope");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("NOT_FOUND"));
  EXPECT_THAT(bad.output, HasSubstr(object.grasps(0).name()));
  const auto range = RunCli(prefix + " --grasp 50");
  EXPECT_EQ(range.exit_code, 1);
  EXPECT_THAT(range.output, HasSubstr("INVALID_ARGUMENT"));
  const auto help = RunCli("vkc --help");
  EXPECT_THAT(help.output, HasSubstr("--grasp-name"));
  EXPECT_THAT(help.output, HasSubstr("--constraint"));
}

}  // namespace
}  // namespace automoma
