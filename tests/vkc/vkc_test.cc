// VKC assembly tests. Reference: the ORIGINAL object's forward kinematics by
// an independent tree walk (TreeFk), placed at X_WO. The robot is put
// at the IK-free configuration that brings its TCP to X_W_H · X_HE (handle
// pose from the original object × grasp), in closed form (FloatingRobotIk);
// then the VKC's FK must reproduce every original object link (all branches)
// and every geometry pose, with h_chain = 0; moving an object joint on the
// grasp path alone must break the chain.

#include "engine/vkc/vkc.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <iostream>
#include <random>

#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/common/vkc_tasks.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::FloatingRobot;
using ::automoma::testing::FloatingRobotIk;
using ::automoma::testing::MakeFloatingRobot;
using ::automoma::testing::MakeTestCabinet;
using ::automoma::testing::Pose;
using ::automoma::testing::PoseError;
using ::automoma::testing::RandomJointValues;
using ::automoma::testing::RandomPose;
using ::automoma::testing::StatusIs;
using ::automoma::testing::SyntheticVkcTask;
using ::automoma::testing::TreeFk;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Convention = InversionOptions::Convention;

constexpr double kTol = 1e-9;

VkcRobot MakeVkcRobot(const FloatingRobot& floating) {
  VkcRobot robot;
  robot.tree = floating.tree;
  robot.end_effector_link = "tcp";
  robot.locked_joints = {{"finger_a_joint", 0.03}};
  return robot;
}

// A grasp case: which link is held and which joints stay actuated.
struct GraspCase {
  GraspCase(std::string grasp, std::vector<std::string> task, std::vector<std::string> path_task,
            std::string fixed = "")
      : grasp_link(std::move(grasp)),
        task_joints(std::move(task)),
        path_task_joints(std::move(path_task)),
        fixed_link(std::move(fixed)) {}
  std::string grasp_link;
  std::vector<std::string> task_joints;
  std::vector<std::string>
      path_task_joints;    // task joints on the grasp path (perturbing one breaks closure)
  std::string fixed_link;  // "" = the object's root
};

// Runs the closure check of the header comment for `trials` random states.
void CheckClosure(const KinematicTree& object, const GraspCase& grasp, Convention convention,
                  int trials, unsigned seed, ChainConstraint constraint = ChainConstraint::kFixed) {
  SCOPED_TRACE(object.name + " grasped at " + grasp.grasp_link);
  const FloatingRobot floating = MakeFloatingRobot();
  const VkcRobot robot = MakeVkcRobot(floating);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    VkcTask task;
    const Eigen::Isometry3d X_W_root = RandomPose(rng, 3.0);
    task.object_joint_values = RandomJointValues(object, rng);
    // Reference: the original object.
    const auto X_W = TreeFk(object, X_W_root, task.object_joint_values);
    task.fixed_link = grasp.fixed_link;
    task.X_WO = X_W.at(grasp.fixed_link.empty() ? object.root_link : grasp.fixed_link);
    task.grasp_link = grasp.grasp_link;
    task.X_HE = RandomPose(rng, 0.2);
    task.task_joints = grasp.task_joints;
    task.constraint = constraint;
    VkcOptions options;
    options.inversion.convention = convention;
    ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildVkc(robot, object, task, options));
    ASSERT_EQ(vkc.num_dofs(), 6 + static_cast<int>(grasp.task_joints.size()));

    // The IK-free robot configuration.
    const Eigen::Isometry3d X_W_tcp = X_W.at(grasp.grasp_link) * task.X_HE;
    ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd q_O,
                         ObjectValuesToVkc(vkc, task.object_joint_values));
    ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd x,
                         JoinState(vkc, FloatingRobotIk(floating, X_W_tcp).head<3>(),
                                   FloatingRobotIk(floating, X_W_tcp).tail<3>(), q_O));

    ChainWorkspace ws(vkc);
    Eigen::VectorXd h(vkc.num_residuals());
    ChainResidual(vkc, ws, x, h);
    EXPECT_LT(PoseError(ws.data.X_WL[vkc.end_effector_link], X_W_tcp), kTol);
    if (h.size() > 0) {
      EXPECT_LT(h.cwiseAbs().maxCoeff(), kTol) << "h_chain = " << h.transpose();
    }
    EXPECT_LT(PoseError(FixedLinkPose(vkc, ws.data), task.X_WO), kTol);

    // (a) every original object link, every branch.
    ASSERT_EQ(vkc.object_links.size(), object.links.size());
    for (const LinkDescription& link : object.links) {
      const int i = vkc.ObjectLinkIndex(link.name);
      ASSERT_GE(i, 0) << link.name;
      EXPECT_LT(PoseError(ObjectLinkPose(vkc, ws.data, i), X_W.at(link.name)), kTol)
          << "link " << link.name;
      // (d) visual / collision / inertial origins land where the original puts them.
      const int l = vkc.object_links[i].link;
      const LinkDescription* vkc_link = nullptr;
      for (const LinkDescription& candidate : vkc.tree.links) {
        if (candidate.name == vkc.model.link_names[l]) vkc_link = &candidate;
      }
      ASSERT_NE(vkc_link, nullptr);
      ASSERT_EQ(vkc_link->visuals.size(), link.visuals.size());
      ASSERT_EQ(vkc_link->collisions.size(), link.collisions.size());
      for (size_t g = 0; g < link.visuals.size(); ++g) {
        EXPECT_LT(PoseError(ws.data.X_WL[l] * vkc_link->visuals[g].X_LG,
                            X_W.at(link.name) * link.visuals[g].X_LG),
                  kTol)
            << "visual " << g << " of " << link.name;
      }
      for (size_t g = 0; g < link.collisions.size(); ++g) {
        EXPECT_LT(PoseError(ws.data.X_WL[l] * vkc_link->collisions[g].X_LG,
                            X_W.at(link.name) * link.collisions[g].X_LG),
                  kTol)
            << "collision " << g << " of " << link.name;
      }
      if (link.inertial.has_value()) {
        ASSERT_TRUE(vkc_link->inertial.has_value());
        EXPECT_LT(PoseError(ws.data.X_WL[l] * vkc_link->inertial->X_LI,
                            X_W.at(link.name) * link.inertial->X_LI),
                  kTol);
      }
    }

    // Perturbing one path joint alone breaks the chain: the world-fixed link
    // then moves by a rigid motion of size ~δ about / along that joint.
    if (constraint != ChainConstraint::kFixed) continue;
    for (const std::string& joint : grasp.path_task_joints) {
      const int d = vkc.model.DofIndex(joint);
      ASSERT_GE(d, 0) << joint;
      for (double delta : {0.05, -0.05}) {
        Eigen::VectorXd x2 = x;
        x2[d] += delta;
        ChainResidual(vkc, ws, x2, h);
        EXPECT_GT(h.norm(), 0.5 * std::abs(delta)) << "perturbing " << joint << " by " << delta;
      }
    }
  }
}

class TestCabinetClosure : public ::testing::TestWithParam<std::tuple<int, Convention>> {};

const std::vector<GraspCase>& TestCabinetGrasps() {
  static const std::vector<GraspCase> cases = {
      {"handle", {"door_hinge"}, {"door_hinge"}},
      {"handle",
       {"door_hinge", "drawer_slide", "latch_joint"},
       {"door_hinge"}},  // off-path task joints
      {"knob", {"knob_joint", "door_hinge"}, {"knob_joint", "door_hinge"}},
      {"latch", {"latch_joint"}, {"latch_joint"}},
      {"drawer_handle", {"drawer_slide"}, {"drawer_slide"}},
      {"door", {}, {}},              // every object joint locked
      {"body", {"door_hinge"}, {}},  // grasping the world-fixed link itself
      // A world-fixed link that is not the root: the object is re-rooted there first.
      {"handle", {"door_hinge"}, {"door_hinge"}, "drawer"},
      {"drawer_handle",
       {"drawer_slide", "door_hinge", "knob_joint"},
       {"drawer_slide", "door_hinge"},
       "door"},
      {"door", {"drawer_slide"}, {}, "door"},
  };
  return cases;
}

TEST_P(TestCabinetClosure, ReproducesEveryOriginalLinkPose) {
  const auto& [index, convention] = GetParam();
  CheckClosure(MakeTestCabinet(), TestCabinetGrasps()[index], convention, 20, 100 + index);
}

INSTANTIATE_TEST_SUITE_P(Grasps, TestCabinetClosure,
                         ::testing::Combine(::testing::Range(0, 10),
                                            ::testing::Values(Convention::kNegateAxis,
                                                              Convention::kNegateValue)));

TEST(VkcClosure, PlanarAndFreeConstraintsHoldAtTheIkFreeConfiguration) {
  CheckClosure(MakeTestCabinet(), {"handle", {"door_hinge"}, {}}, Convention::kNegateAxis, 5, 3,
               ChainConstraint::kPlanar);
  CheckClosure(MakeTestCabinet(), {"drawer_handle", {}, {}}, Convention::kNegateAxis, 5, 4,
               ChainConstraint::kFree);
}

// ---- Shared assets: the Sektion cabinet and the ReplicaCAD kitchen counter.

absl::StatusOr<KinematicTree> LoadAsset(const std::string& relative) {
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kWarn;
  return LoadUrdfFile(testing::SharedAsset(relative), options);
}

constexpr const char* kSektion =
    "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet.urdf";
constexpr const char* kSektion2 =
    "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet_2.urdf";

// The shared Sektion URDFs keep each door's prismatic "shift" joint (a mimic
// of the hinge) commented out; this re-inserts it as that commented block
// describes: sektion →fixed→ anchor →shift (prismatic y, mimic)→ joint anchor
// →hinge→ door.
KinematicTree WithDoorShiftJoints(KinematicTree tree) {
  for (const std::string side : {"right", "left"}) {
    const std::string hinge_name = "door_" + side + "_joint";
    const Eigen::Isometry3d X_hinge = tree.FindJoint(hinge_name)->X_PJ;
    const std::string anchor = "door_" + side + "_anchor_link";
    const std::string joint_anchor = "door_" + side + "_joint_anchor_link";
    tree.links.push_back(testing::MakeLink(anchor));
    tree.links.push_back(testing::MakeLink(joint_anchor));
    tree.joints.push_back(testing::MakeJoint("door_" + side + "_joint_fixed", JointType::kFixed,
                                             "sektion", anchor, X_hinge));
    JointDescription shift =
        testing::MakeJoint("door_" + side + "_shift_joint", JointType::kPrismatic, anchor,
                           joint_anchor, Eigen::Isometry3d::Identity(), {0, 1, 0}, -0.015, 0.0);
    shift.mimic = Mimic{hinge_name, -0.009554, 0.0};
    tree.joints.push_back(shift);
    JointDescription* hinge = tree.FindJoint(hinge_name);
    hinge->parent_link = joint_anchor;
    hinge->X_PJ = Eigen::Isometry3d::Identity();
  }
  return tree;
}

const std::vector<GraspCase>& SektionGrasps() {
  static const std::vector<GraspCase> cases = {
      {"door_right_nob_link", {"door_right_joint"}, {"door_right_joint"}},
      {"door_left_nob_link", {"door_left_joint", "drawer_top_joint"}, {"door_left_joint"}},
      {"drawer_handle_top", {"drawer_top_joint"}, {"drawer_top_joint"}},
      {"drawer_handle_bottom",
       {"drawer_bottom_joint", "door_right_joint"},
       {"drawer_bottom_joint"}},
  };
  return cases;
}

TEST(VkcSharedAssets, SektionCabinetEveryGraspEveryBranch) {
  SKIP_WITHOUT_SHARED_ASSETS();
  for (const char* file : {kSektion, kSektion2}) {
    ASSERT_OK_AND_ASSIGN(const KinematicTree cabinet, LoadAsset(file));
    ASSERT_EQ(cabinet.links.size(), 9u);
    for (const GraspCase& grasp : SektionGrasps()) {
      for (Convention convention : {Convention::kNegateAxis, Convention::kNegateValue}) {
        CheckClosure(cabinet, grasp, convention, 10, 21);
      }
    }
  }
}

TEST(VkcSharedAssets, SektionCabinetWithShiftJoints) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const KinematicTree loaded, LoadAsset(kSektion));
  const KinematicTree cabinet = WithDoorShiftJoints(loaded);
  ASSERT_EQ(cabinet.links.size(), 13u);
  for (const GraspCase& grasp : SektionGrasps()) {
    for (Convention convention : {Convention::kNegateAxis, Convention::kNegateValue}) {
      CheckClosure(cabinet, grasp, convention, 10, 22);
    }
  }
  // The shift joint is on the path and mimics the hinge: the VKC keeps it a
  // mimic of the hinge DoF (one object DoF, not two).
  const VkcTask task = SyntheticVkcTask("door_right_nob_link", {"door_right_joint"});
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildVkc(MakeVkcRobot(MakeFloatingRobot()), cabinet, task));
  EXPECT_EQ(vkc.num_object_dofs, 1);
  const int shift_link =
      vkc.model.LinkIndex("door_right_anchor_link");  // child of the inverted shift joint
  ASSERT_GE(shift_link, 0);
  EXPECT_EQ(vkc.model.joint_names[shift_link], "door_right_shift_joint");
  EXPECT_EQ(vkc.model.dof_of_link[shift_link], vkc.model.DofIndex("door_right_joint"));
  EXPECT_DOUBLE_EQ(vkc.model.dof_multiplier[shift_link], -0.009554);
}

TEST(VkcSharedAssets, KitchenCounterDrawers) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const KinematicTree counter,
                       LoadAsset("habitat_replicacad_test/kitchen_counter/kitchen_counter.urdf"));
  for (const auto& [link, joint] :
       std::vector<std::pair<std::string, std::string>>{{"drawer1_top", "left_slide_top"},
                                                        {"drawer2_middle", "middle_slide_middle"},
                                                        {"drawer4", "right_slide_bottom"}}) {
    CheckClosure(counter, {link, {joint}, {joint}}, Convention::kNegateValue, 10, 31);
    CheckClosure(counter, {link, {joint, "left_slide_bottom"}, {joint}}, Convention::kNegateAxis, 5,
                 32);
  }
}

// The project's own objects (configs/objects/*.urdf), when present: every
// link with a parent joint chain of at least one movable joint is grasped.
TEST(VkcProjectObjects, EveryObjectEveryLeaf) {
  const std::filesystem::path dir = testing::ProjectFile("configs/objects");
  int checked = 0;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".urdf") continue;
      UrdfLoadOptions options;
      options.missing_mesh = MissingMeshPolicy::kWarn;
      ASSERT_OK_AND_ASSIGN(const KinematicTree object,
                           LoadUrdfFile(entry.path().string(), options));
      ASSERT_OK_AND_ASSIGN(const InvertedTree identity, InvertTree(object, object.root_link));
      for (const LinkDescription& link : object.links) {
        // Task joints: the movable joints on the path to this link.
        ASSERT_OK_AND_ASSIGN(const InvertedTree inv, InvertTree(object, link.name));
        GraspCase grasp{link.name, {}, {}};
        for (const std::string& j : inv.path_joints) {
          const JointDescription* joint = object.FindJoint(j);
          if (joint->type != JointType::kFixed && !joint->mimic.has_value())
            grasp.task_joints.push_back(j);
        }
        grasp.path_task_joints = grasp.task_joints;
        CheckClosure(object, grasp, Convention::kNegateAxis, 5, 41);
        ++checked;
      }
    }
  }
  if (checked == 0) GTEST_SKIP() << "no URDF in " << dir;
}

// ---- The project's robot and objects: summit_franka + each object, every grasp.

// IK-free configuration for a general robot: Levenberg–Marquardt on the
// robot's OWN model (not the VKC) for the TCP pose X_W_tcp, from seeds in
// front of the target. Returns false when no seed converges to 1e-12.
bool SolveRobotTcp(const RobotDescription& robot, const Eigen::Isometry3d& X_W_tcp,
                   std::mt19937& rng, Eigen::VectorXd* q_out) {
  const Model& model = robot.model;
  Data data(model);
  Matrix6Xd J(6, model.num_dofs);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d approach = X_W_tcp.linear().col(2);
  approach.z() = 0.0;
  approach = approach.norm() > 1e-3 ? approach.normalized() : Eigen::Vector3d::UnitX();
  for (int seed = 0; seed < 30; ++seed) {
    Eigen::VectorXd q = robot.retract_config;
    for (int i = 3; i < q.size(); ++i) q[i] += 0.3 * u(rng);
    const Eigen::Vector3d base = X_W_tcp.translation() - (0.6 + 0.2 * u(rng)) * approach;
    q[0] = base.x();
    q[1] = base.y();
    q[2] = std::atan2(approach.y(), approach.x()) + 0.5 * u(rng);
    double lambda = 1e-3;
    for (int it = 0; it < 200; ++it) {
      ForwardKinematics(model, data, q);
      const Eigen::Isometry3d& X = data.X_WL[robot.end_effector];
      Eigen::Matrix<double, 6, 1> r;
      r.head<3>() = X.translation() - X_W_tcp.translation();
      r.tail<3>() = so3::Log(X_W_tcp.linear().transpose() * X.linear());
      if (r.norm() < 1e-13) break;
      PointJacobian(model, data, robot.end_effector, Eigen::Vector3d::Zero(), J);
      Eigen::MatrixXd A(6, model.num_dofs);
      A.topRows<3>() = J.topRows<3>();
      A.bottomRows<3>() =
          so3::RightJacobianInverse(r.tail<3>()) * X.linear().transpose() * J.bottomRows<3>();
      const Eigen::MatrixXd H =
          A.transpose() * A + lambda * Eigen::MatrixXd::Identity(model.num_dofs, model.num_dofs);
      const Eigen::VectorXd dq = -H.ldlt().solve(A.transpose() * r);
      const Eigen::VectorXd q_new = (q + dq).cwiseMax(model.lower).cwiseMin(model.upper);
      ForwardKinematics(model, data, q_new);
      const Eigen::Isometry3d& Xn = data.X_WL[robot.end_effector];
      Eigen::Matrix<double, 6, 1> rn;
      rn.head<3>() = Xn.translation() - X_W_tcp.translation();
      rn.tail<3>() = so3::Log(X_W_tcp.linear().transpose() * Xn.linear());
      if (rn.norm() < r.norm()) {
        q = q_new;
        lambda = std::max(1e-9, lambda * 0.3);
      } else {
        lambda *= 10.0;
      }
    }
    ForwardKinematics(model, data, q);
    if (PoseError(data.X_WL[robot.end_effector], X_W_tcp) < 1e-12) {
      *q_out = q;
      return true;
    }
  }
  return false;
}

// tcp_axes: a hand whose TCP frame approaches along x (a frame tcp_x =
// panda_tcp · R_y(−π/2) on a copy of summit_franka, tcp_axes {approach: x,
// closing: y}) holds the same grasp of the same object YAML at the same
// physical pose: the two VKCs' chain residuals agree at every state.
TEST(VkcProjectAssets, TcpAxesLetOneObjectYamlServeAHandApproachingAlongX) {
  const std::string robot_file = testing::ProjectFile("configs/robots/summit_franka.yaml");
  const std::string urdf_file = testing::ProjectFile("configs/robots/summit_franka.urdf");
  if (!std::filesystem::exists(robot_file)) GTEST_SKIP() << "no " << robot_file;
  std::ifstream in(urdf_file);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t end = urdf.rfind("</robot>");
  ASSERT_NE(end, std::string::npos);
  urdf.insert(end, R"(<link name="tcp_x"/>
  <joint name="tcp_x_joint" type="fixed"><parent link="panda_tcp"/><child link="tcp_x"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 0"/></joint>
)");
  const ::automoma::testing::TempDir dir("automoma_vkc_tcp_axes");
  std::ofstream(dir / "robot.urdf") << urdf;
  std::ifstream yin(robot_file);
  std::string yaml((std::istreambuf_iterator<char>(yin)), std::istreambuf_iterator<char>());
  yaml = std::regex_replace(yaml, std::regex("urdf: summit_franka.urdf"), "urdf: robot.urdf");
  yaml = std::regex_replace(yaml, std::regex("end_effector_link: panda_tcp"),
                            "end_effector_link: tcp_x");
  yaml += "\ntcp_axes: {approach: x, closing: y}\n";
  std::ofstream(dir / "robot.yaml") << yaml;
  ASSERT_OK_AND_ASSIGN(const RobotDescription z_hand, LoadRobotConfig(robot_file));
  ASSERT_OK_AND_ASSIGN(const RobotDescription x_hand,
                       LoadRobotConfig((dir / "robot.yaml").string()));
  EXPECT_EQ(x_hand.end_effector_link, "tcp_x");
  // X_GT maps the hand's x (approach) to z and keeps y (closing).
  EXPECT_LT(
      (x_hand.X_GraspTcp.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(),
      1e-15);
  EXPECT_LT(
      (x_hand.X_GraspTcp.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(),
      1e-15);
  EXPECT_TRUE(z_hand.X_GraspTcp.isApprox(Eigen::Isometry3d::Identity()));
  ASSERT_OK_AND_ASSIGN(const ObjectDescription object,
                       LoadObjectConfig(testing::ProjectFile("configs/objects/wall_cabinet.yaml")));
  std::mt19937 rng(11);
  for (const Grasp& grasp : object.grasps) {
    // Each robot's TCP in the grasp (MakeVkcTask: RobotTcpInGrasp).
    const VkcTaskSpec spec{.X_W_root = Pose({1.5, 0.2, 1.3}, {0, 0, 3.0})};
    ASSERT_OK_AND_ASSIGN(const Vkc vz, BuildObjectVkc(z_hand, object, grasp, spec));
    ASSERT_OK_AND_ASSIGN(const Vkc vx, BuildObjectVkc(x_hand, object, grasp, spec));
    ASSERT_EQ(vz.model.dof_names, vx.model.dof_names);
    ChainWorkspace wz(vz), wx(vx);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd x(vz.num_dofs());
      for (int i = 0; i < x.size(); ++i) {
        const double lo = std::isfinite(vz.model.lower[i]) ? vz.model.lower[i] : -2.0;
        const double hi = std::isfinite(vz.model.upper[i]) ? vz.model.upper[i] : 2.0;
        x[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      Eigen::VectorXd rz(6), rx(6);
      ChainResidual(vz, wz, x, rz);
      ChainResidual(vx, wx, x, rx);
      EXPECT_LT((rz - rx).cwiseAbs().maxCoeff(), 1e-12) << grasp.name;
      EXPECT_GT(rz.norm(), 1e-3);  // a random state: the comparison is not between zeros
    }
  }
  // Bad axes name the key.
  EXPECT_THAT(
      ParseRobotConfig("urdf: a.urdf\nend_effector_link: t\ntcp_axes: {approach: x, closing: x}\n",
                       "/", "r.yaml")
          .status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("perpendicular")));
  EXPECT_THAT(ParseRobotConfig("urdf: a.urdf\nend_effector_link: t\ntcp_axes: {approach: w}\n", "/",
                               "r.yaml")
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tcp_axes.approach")));
}

TEST(VkcProjectAssets, SummitFrankaWithEveryObjectAndGrasp) {
  const std::string robot_file = testing::ProjectFile("configs/robots/summit_franka.yaml");
  if (!std::filesystem::exists(robot_file)) GTEST_SKIP() << "no " << robot_file;
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(robot_file));
  const VkcRobot vkc_robot = MakeVkcRobot(robot);
  std::mt19937 rng(2024);
  int solved = 0, attempted = 0;
  for (const char* name : {"wall_cabinet", "base_cabinet_drawer", "dishwasher", "fridge"}) {
    const std::string file = testing::ProjectFile(std::string("configs/objects/") + name + ".yaml");
    if (!std::filesystem::exists(file)) continue;
    ASSERT_OK_AND_ASSIGN(const ObjectDescription object, LoadObjectConfig(file));
    SCOPED_TRACE(name);
    for (const Grasp& grasp : object.grasps) {
      for (int trial = 0; trial < 3; ++trial) {
        VkcTask task;
        task.fixed_link = object.fixed_link;
        task.object_joint_values = object.default_joint_values;
        for (const std::string& j : object.task_joints) {
          const JointDescription* joint = object.tree.FindJoint(j);
          task.object_joint_values[j] = std::uniform_real_distribution<double>(
              joint->limits->lower,
              joint->limits->lower + 0.6 * (joint->limits->upper - joint->limits->lower))(rng);
        }
        const Eigen::Isometry3d X_W_root =
            Pose({0.0, 0.0, std::string(name) == "wall_cabinet" ? 0.8 : 0.0}, {0, 0, 0});
        const auto X_W = TreeFk(object.tree, X_W_root, task.object_joint_values);
        task.X_WO = X_W.at(object.fixed_link);
        task.grasp_link = grasp.link;
        task.X_HE = grasp.X_HG;
        task.task_joints = object.task_joints;
        ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildVkc(vkc_robot, object.tree, task));
        ASSERT_EQ(vkc.num_dofs(),
                  robot.model.num_dofs + static_cast<int>(object.task_joints.size()));
        ++attempted;
        Eigen::VectorXd q_robot;
        if (!SolveRobotTcp(robot, X_W.at(grasp.link) * grasp.X_HG, rng, &q_robot)) continue;
        ++solved;
        ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd q_O,
                             ObjectValuesToVkc(vkc, task.object_joint_values));
        Eigen::VectorXd x(vkc.num_dofs());
        for (int i = 0; i < robot.model.num_dofs; ++i)
          x[i] = q_robot[robot.model.DofIndex(vkc.model.dof_names[i])];
        x.tail(q_O.size()) = q_O;
        ChainWorkspace ws(vkc);
        Eigen::VectorXd h(6);
        ChainResidual(vkc, ws, x, h);
        EXPECT_LT(h.cwiseAbs().maxCoeff(), 1e-9) << grasp.name;
        for (const LinkDescription& link : object.tree.links) {
          EXPECT_LT(PoseError(ObjectLinkPose(vkc, ws.data, vkc.ObjectLinkIndex(link.name)),
                              X_W.at(link.name)),
                    1e-9)
              << grasp.name << " " << link.name;
        }
        for (int d = vkc.num_base_dofs + vkc.num_arm_dofs; d < vkc.num_dofs(); ++d) {
          Eigen::VectorXd x2 = x;
          x2[d] += 0.05;
          ChainResidual(vkc, ws, x2, h);
          EXPECT_GT(h.norm(), 0.025) << grasp.name;
        }
      }
    }
  }
  if (attempted == 0) GTEST_SKIP() << "no project objects";
  // Reachability is the assets' business; the closure check needs enough solved cases.
  EXPECT_GE(solved, attempted / 2) << solved << " of " << attempted << " TCP targets reached";
  std::cout << "[ info ] summit_franka closure checked on " << solved << " of " << attempted
            << " targets\n";
}

// ---- DoF mapping and state helpers.

TEST(Vkc, StateLayoutAndDofMapping) {
  const VkcTask task = SyntheticVkcTask(
      "handle", {"door_hinge", "drawer_slide"},
      {{"door_hinge", 0.7}, {"drawer_slide", 0.2}, {"latch_joint", -0.3}, {"knob_joint", 2.0}});
  VkcOptions options;
  options.inversion.convention = Convention::kNegateValue;
  options.object_prefix = "cab/";
  ASSERT_OK_AND_ASSIGN(
      const Vkc vkc, BuildVkc(MakeVkcRobot(MakeFloatingRobot()), MakeTestCabinet(), task, options));
  EXPECT_THAT(vkc.model.dof_names, ElementsAre("base_x", "base_y", "base_yaw", "arm_z", "arm_roll",
                                               "arm_pitch", "cab/door_hinge", "cab/drawer_slide"));
  EXPECT_EQ(vkc.num_base_dofs, 3);
  EXPECT_EQ(vkc.num_arm_dofs, 3);
  EXPECT_EQ(vkc.num_object_dofs, 2);
  ASSERT_EQ(vkc.dofs.size(), 8u);
  EXPECT_EQ(vkc.dofs[0].part, VkcDof::Part::kBase);
  EXPECT_EQ(vkc.dofs[3].part, VkcDof::Part::kArm);
  EXPECT_EQ(vkc.dofs[6].part, VkcDof::Part::kObject);
  EXPECT_EQ(vkc.dofs[6].joint, "door_hinge");  // original name, no prefix
  EXPECT_EQ(vkc.dofs[6].sign, -1.0);           // on the path, kNegateValue
  EXPECT_EQ(vkc.dofs[7].sign, 1.0);            // off the path
  // Limits follow the convention: hinge [-0.5, 1.6] → [-1.6, 0.5].
  EXPECT_DOUBLE_EQ(vkc.model.lower[6], -1.6);
  EXPECT_DOUBLE_EQ(vkc.model.upper[6], 0.5);
  EXPECT_EQ(vkc.model.link_names[vkc.fixed_link], "cab/body");
  EXPECT_EQ(vkc.model.link_names[vkc.grasp_link], "cab/handle");
  EXPECT_EQ(vkc.model.link_names[vkc.end_effector_link], "tcp");
  EXPECT_EQ(vkc.num_residuals(), 6);

  ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd q_O, ObjectValuesToVkc(vkc, task.object_joint_values));
  EXPECT_TRUE(q_O.isApprox(Eigen::Vector2d(-0.7, 0.2)));
  ASSERT_OK_AND_ASSIGN(const auto values, VkcToObjectValues(vkc, Eigen::Vector2d(-0.4, 0.1)));
  EXPECT_DOUBLE_EQ(values.at("door_hinge"), 0.4);
  EXPECT_DOUBLE_EQ(values.at("drawer_slide"), 0.1);
  EXPECT_DOUBLE_EQ(values.at("latch_joint"), -0.3);                    // locked
  EXPECT_DOUBLE_EQ(values.at("knob_joint"), 2.0);                      // locked
  EXPECT_DOUBLE_EQ(values.at("door_shift"), -0.009554 * 0.4 + 0.001);  // mimic of the hinge

  const Eigen::Vector3d q_B(1, 2, 3), q_M(4, 5, 6);
  ASSERT_OK_AND_ASSIGN(const Eigen::VectorXd x, JoinState(vkc, q_B, q_M, q_O));
  ASSERT_OK_AND_ASSIGN(const VkcState s, SplitState(vkc, x));
  EXPECT_EQ(s.q_B, q_B);
  EXPECT_EQ(s.q_M, q_M);
  EXPECT_EQ(s.q_O, q_O);
  EXPECT_THAT(JoinState(vkc, q_B, q_M, Eigen::VectorXd(1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("sizes")));
  EXPECT_THAT(SplitState(vkc, Eigen::VectorXd(3)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("8 DoFs")));
  EXPECT_THAT(ObjectValuesToVkc(vkc, {{"door_hinge", 0.1}}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("no value for task joint 'drawer_slide'")));
}

TEST(Vkc, RobotLinksAreUnchangedByTheObject) {
  const FloatingRobot floating = MakeFloatingRobot();
  const VkcTask task = SyntheticVkcTask("handle", {"door_hinge"});
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildVkc(MakeVkcRobot(floating), MakeTestCabinet(), task));
  std::mt19937 rng(5);
  Data data(vkc.model);
  for (int trial = 0; trial < 10; ++trial) {
    const auto robot_values = RandomJointValues(floating.tree, rng);
    Eigen::VectorXd x(7);
    for (int i = 0; i < 6; ++i) x[i] = robot_values.at(vkc.dofs[i].joint);
    x[6] = 0.3;
    ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
    auto with_locks = robot_values;
    with_locks["finger_a_joint"] = 0.03;
    const auto reference = TreeFk(floating.tree, Eigen::Isometry3d::Identity(), with_locks);
    for (const auto& [name, X] : reference) {
      EXPECT_LT(PoseError(data.X_WL[vkc.model.LinkIndex(name)], X), kTol) << name;
    }
  }
}

// ---- (c) Errors name the offending element.

class VkcErrors : public ::testing::Test {
 protected:
  VkcErrors()
      : robot_(MakeVkcRobot(MakeFloatingRobot())),
        cabinet_(MakeTestCabinet()),
        task_(SyntheticVkcTask("handle", {"door_hinge"})) {}
  absl::StatusOr<Vkc> Build() const { return BuildVkc(robot_, cabinet_, task_, options_); }
  VkcRobot robot_;
  KinematicTree cabinet_;
  VkcTask task_;
  VkcOptions options_;
};

TEST_F(VkcErrors, Valid) { EXPECT_OK(Build()); }

TEST_F(VkcErrors, GraspLinkNotInObject) {
  task_.grasp_link = "tcp";  // a robot link
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("grasp link 'tcp' is not a link of object 'test_cabinet'")));
}

TEST_F(VkcErrors, FixedLinkNotInObject) {
  task_.fixed_link = "wall";
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("fixed link 'wall' is not a link of object 'test_cabinet'")));
}

TEST_F(VkcErrors, UnknownEndEffectorLink) {
  robot_.end_effector_link = "hand";
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("end-effector link 'hand' is not a link of robot 'floating_robot'")));
}

TEST_F(VkcErrors, TaskJointUnknownFixedMimicOrTwice) {
  task_.task_joints = {"door_hinge", "hinge_2"};
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("task joint 'hinge_2' is not a joint of object 'test_cabinet'")));
  task_.task_joints = {"handle_fixed"};
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("task joint 'handle_fixed' of object 'test_cabinet' is a fixed joint")));
  task_.task_joints = {"door_shift"};
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr(
                   "task joint 'door_shift' of object 'test_cabinet' is a mimic of 'door_hinge'")));
  task_.task_joints = {"door_hinge", "door_hinge"};
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("'door_hinge' of object 'test_cabinet' is listed twice")));
}

TEST_F(VkcErrors, ObjectJointValues) {
  task_.object_joint_values = {{"hinge_2", 0.1}};
  EXPECT_THAT(
      Build(),
      StatusIs(
          absl::StatusCode::kInvalidArgument,
          HasSubstr(
              "object joint value for 'hinge_2', which is not a joint of object 'test_cabinet'")));
  task_.object_joint_values = {{"door_hinge", 0.5}, {"door_shift", 0.3}};
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr(
                   "mimic joint 'door_shift' of object 'test_cabinet' disagrees with its source")));
  task_.object_joint_values = {{"door_hinge", 0.5}, {"door_shift", -0.009554 * 0.5 + 0.001}};
  EXPECT_OK(Build());
  task_.object_joint_values = {{"latch_joint", NAN}};
  EXPECT_THAT(Build(), StatusIs(absl::StatusCode::kInvalidArgument,
                                HasSubstr("'latch_joint' of object 'test_cabinet' is not finite")));
}

TEST_F(VkcErrors, RobotJoints) {
  robot_.base_joints = {"base_x", "base_y", "base_theta"};
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("base joint 'base_theta' is not a joint of robot 'floating_robot'")));
  robot_.base_joints = {"base_x", "base_y", "base_yaw"};
  robot_.locked_joints = {{"finger_c_joint", 0.0}};
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("locked joint 'finger_c_joint' is not a joint of the robot")));
  robot_.locked_joints = {{"finger_a_joint", 0.0}};
  robot_.arm_joints = {"arm_z", "arm_roll"};  // arm_pitch forgotten
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("joint 'arm_pitch' of robot 'floating_robot' is movable but neither")));
  robot_.arm_joints = {"arm_z", "arm_roll", "arm_pitch", "finger_b_joint"};
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("arm joint 'finger_b_joint' of robot 'floating_robot' is a mimic")));
  robot_.arm_joints = {"arm_z", "arm_roll", "arm_pitch", "base_x"};
  EXPECT_THAT(Build(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("joint 'base_x' of robot 'floating_robot' is listed twice")));
}

TEST_F(VkcErrors, NameCollisionAskForAPrefix) {
  cabinet_.links[0].name = "base_link";  // the body shares the robot's base link name
  for (JointDescription& j : cabinet_.joints) {
    if (j.parent_link == "body") j.parent_link = "base_link";
  }
  cabinet_.root_link = "base_link";
  EXPECT_THAT(
      Build(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("link name 'base_link' is used by both robot 'floating_robot' and object "
                         "'test_cabinet'; set VkcOptions::object_prefix")));
  options_.object_prefix = "object/";
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, Build());
  EXPECT_EQ(vkc.model.link_names[vkc.fixed_link], "object/base_link");
}

}  // namespace
}  // namespace automoma
