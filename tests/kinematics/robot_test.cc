// Robot assembly: the virtual planar base composes as Trans(x, y, 0)·Rz(yaw)
// in front of the robot, locked joints hold their values, base + arm + mount
// compose as X_WB · X_B,P · X_PA · X_A,L, cuRobo cspace blocks are read and
// the precedence rules of robot.h apply, and config errors name the key.

#include "engine/kinematics/robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "tests/common/assets.h"
#include "tests/common/folding_arm.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::SharedAsset;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Isometry3d PlanarBase(double x, double y, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, 0);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

double MaxError(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

double Uniform(std::mt19937& rng, double lo, double hi) {
  if (!std::isfinite(lo)) lo = -4;
  if (!std::isfinite(hi)) hi = 4;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("automoma_robot_test_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

// ---- summit_franka (the project's own robot) ------------------------------------

TEST(SummitFrankaTest, VirtualBaseComposesInFrontOfTheRobot) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot,
                       LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml")));
  const Model& model = robot.model;
  EXPECT_EQ(robot.name, "summit_franka");
  EXPECT_TRUE(robot.has_virtual_base);
  EXPECT_EQ(robot.base_link, "base_link");
  EXPECT_THAT(model.dof_names, ElementsAre("base_x", "base_y", "base_yaw", "panda_joint1",
                                           "panda_joint2", "panda_joint3", "panda_joint4",
                                           "panda_joint5", "panda_joint6", "panda_joint7"));
  EXPECT_EQ(model.link_names[0], "base_origin");
  EXPECT_EQ(robot.tree.root_link, "base_origin");
  EXPECT_EQ(robot.end_effector, model.LinkIndex("panda_tcp"));
  EXPECT_EQ(model.lower[0], -5.0);
  EXPECT_EQ(model.upper[1], 5.0);
  EXPECT_EQ(model.dof_type[2], JointType::kContinuous);
  EXPECT_EQ(model.lower[2], -kInf);

  // The same robot without the virtual base, from its URDF alone.
  ASSERT_OK_AND_ASSIGN(const KinematicTree urdf_tree,
                       LoadUrdfFile(ProjectFile("configs/robots/summit_franka.urdf")));
  CompileOptions locks;
  locks.locked_joints = robot.locked_joints;
  ASSERT_OK_AND_ASSIGN(const Model arm_model, CompileModel(urdf_tree, locks));
  ASSERT_EQ(arm_model.num_dofs, 7);

  Data data(model), arm_data(arm_model);
  std::mt19937 rng(42);
  for (int sample = 0; sample < 20; ++sample) {
    Eigen::VectorXd q(model.num_dofs);
    for (int d = 0; d < model.num_dofs; ++d) q[d] = Uniform(rng, model.lower[d], model.upper[d]);
    ForwardKinematics(model, data, q);
    ForwardKinematics(arm_model, arm_data, q.tail(7));
    const Eigen::Isometry3d X_WB = PlanarBase(q[0], q[1], q[2]);
    EXPECT_LT(MaxError(data.X_WL[model.LinkIndex("base_link")], X_WB), 1e-12);
    for (int i = 0; i < arm_model.num_links; ++i) {
      const int j = model.LinkIndex(arm_model.link_names[i]);
      ASSERT_GE(j, 0) << arm_model.link_names[i];
      EXPECT_LT(MaxError(data.X_WL[j], X_WB * arm_data.X_WL[i]), 1e-12) << arm_model.link_names[i];
    }
  }
}

TEST(SummitFrankaTest, LockedJointsAndPerDofVectorsFromTheConfig) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot,
                       LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml")));
  const Model& model = robot.model;
  EXPECT_EQ(robot.locked_joints.size(), 5u);
  EXPECT_EQ(robot.locked_joints.at("panda_finger_joint1"), 0.04);
  for (const char* wheel : {"front_left_wheel_joint", "rear_right_wheel_joint"}) {
    EXPECT_EQ(model.DofIndex(wheel), -1);
    EXPECT_EQ(model.joint_type[model.LinkIndex(robot.tree.FindJoint(wheel)->child_link)],
              JointType::kFixed);
  }
  // Fingers (finger 2 mimics finger 1) held open at 0.04 m along ±y of the hand.
  Data data(model);
  ForwardKinematics(model, data, robot.retract_config);
  const Eigen::Isometry3d& X_WH = data.X_WL[model.LinkIndex("panda_hand")];
  const Eigen::Isometry3d X_HL = X_WH.inverse() * data.X_WL[model.LinkIndex("panda_leftfinger")];
  const Eigen::Isometry3d X_HR = X_WH.inverse() * data.X_WL[model.LinkIndex("panda_rightfinger")];
  EXPECT_LT((X_HL.translation() - Eigen::Vector3d(0, 0.04, 0.0584)).norm(), 1e-12);
  EXPECT_LT((X_HR.translation() - Eigen::Vector3d(0, -0.04, 0.0584)).norm(), 1e-12);

  const int bx = model.DofIndex("base_x"), yaw = model.DofIndex("base_yaw"),
            j2 = model.DofIndex("panda_joint2");
  EXPECT_EQ(robot.joint_weights[bx], 2.0);
  EXPECT_EQ(robot.joint_weights[yaw], 1.5);
  EXPECT_EQ(robot.joint_weights[j2], 1.0);
  EXPECT_EQ(robot.velocity_limits[bx], 0.5);  // virtual_base.velocity
  EXPECT_EQ(robot.velocity_limits[yaw], 1.0);
  EXPECT_EQ(robot.velocity_limits[j2], 2.175);  // from the URDF
  EXPECT_EQ(robot.acceleration_limits[yaw], 2.0);
  EXPECT_EQ(robot.acceleration_limits[j2], 7.5);
  EXPECT_EQ(robot.jerk_limits[j2], kInf);
  EXPECT_EQ(robot.retract_config[model.DofIndex("panda_joint4")], -2.356);
  EXPECT_EQ(robot.retract_config[bx], 0.0);
  for (const std::string& w : robot.warnings)
    EXPECT_THAT(w, ::testing::Not(HasSubstr("acceleration"))) << w;
}

// ---- InsertPlanarBase / AttachTree -----------------------------------------------

KinematicTree OneLink(const std::string& name) {
  KinematicTree t;
  t.name = name;
  t.root_link = name + "_root";
  t.links.push_back(LinkDescription{t.root_link, {}, {}, {}});
  return t;
}

TEST(InsertPlanarBaseTest, StructureLimitsAndNames) {
  KinematicTree tree = OneLink("r");
  PlanarBaseOptions options;
  options.x_lower = -2;
  options.x_upper = 3;
  options.yaw_limits = std::make_pair(-1.0, 1.0);
  options.velocity = Eigen::Vector3d(0.4, 0.5, 0.6);
  ASSERT_OK(InsertPlanarBase(tree, options));
  EXPECT_EQ(tree.root_link, "base_origin");
  const JointDescription* yaw = tree.FindJoint("base_yaw");
  ASSERT_NE(yaw, nullptr);
  EXPECT_EQ(yaw->type, JointType::kRevolute);
  EXPECT_EQ(yaw->child_link, "r_root");
  EXPECT_EQ(yaw->limits->upper, 1.0);
  EXPECT_EQ(yaw->limits->velocity, 0.6);
  EXPECT_EQ(tree.FindJoint("base_x")->limits->lower, -2);
  EXPECT_EQ(tree.FindJoint("base_y")->limits->lower, -kInf);
  EXPECT_EQ(tree.FindJoint("base_y")->axis, Eigen::Vector3d::UnitY());
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
  EXPECT_THAT(model.dof_names, ElementsAre("base_x", "base_y", "base_yaw"));
  Data data(model);
  ForwardKinematics(model, data, Eigen::Vector3d(0.3, -0.7, 0.9));
  EXPECT_LT(MaxError(data.X_WL[model.LinkIndex("r_root")], PlanarBase(0.3, -0.7, 0.9)), 1e-15);

  // Inserting twice clashes; bad limits are rejected.
  EXPECT_THAT(
      InsertPlanarBase(tree, options),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("link 'base_origin' already exists")));
  KinematicTree other = OneLink("o");
  options.x_lower = 4;
  EXPECT_THAT(InsertPlanarBase(other, options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("invalid x limits [4, 3]")));
}

TEST(AttachTreeTest, NameClashesAreListed) {
  KinematicTree a = OneLink("a");
  KinematicTree b = OneLink("b");
  ASSERT_OK(AttachTree(a, b, "a_root", Eigen::Isometry3d::Identity(), "mount"));
  EXPECT_EQ(a.ParentJoint("b_root")->name, "mount");
  EXPECT_THAT(AttachTree(a, b, "a_root", Eigen::Isometry3d::Identity(), "mount"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("link 'b_root'"), HasSubstr("joint 'mount'"))));
  EXPECT_THAT(AttachTree(a, OneLink("c"), "ghost", Eigen::Isometry3d::Identity(), "m2"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("parent link 'ghost' is not a link of 'a'")));
}

// ---- Base URDF + arm URDF + mount ------------------------------------------------

TEST(RobotAssemblyTest, BasePlusArmPlusMountComposes) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string base_urdf =
      SharedAsset("summit_xls_robotnik/summit_xl_description/robots/summit_xls_std.urdf");
  const std::string arm_urdf = SharedAsset("franka_panda_curobo/franka_panda.urdf");
  TempDir dir("mount");
  const std::string config = dir.Write("robot.yaml", R"(
name: xls_panda
base_urdf: )" + base_urdf + R"(
arm_urdf: )" + arm_urdf + R"(
mount: {parent_link: summit_xl_base_link, xyz: [0.2, -0.05, 0.4], rpy: [0.1, -0.2, 0.3], joint: arm_mount}
missing_meshes: ignore
end_effector_link: panda_hand
virtual_base: {x: [-3, 3], y: [-2, 2], yaw: [-3.2, 3.2]}
locked_joints: {summit_xl_front_right_wheel_joint: 0.3, summit_xl_front_left_wheel_joint: 0,
                summit_xl_back_left_wheel_joint: 0, summit_xl_back_right_wheel_joint: 0,
                summit_xl_front_laser_base_joint: 0, summit_xl_rear_laser_base_joint: 0,
                panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
default_acceleration_limit: 3.0
)");
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(config));
  const Model& model = robot.model;
  EXPECT_EQ(model.num_dofs, 10);
  EXPECT_EQ(robot.base_link, "summit_xl_base_footprint");
  EXPECT_EQ(model.dof_type[model.DofIndex("base_yaw")], JointType::kRevolute);
  EXPECT_EQ(robot.acceleration_limits[4], 3.0);

  // Independent pieces: the base alone, the arm alone, the mount by hand.
  UrdfLoadOptions quiet;
  quiet.missing_mesh = MissingMeshPolicy::kIgnore;
  ASSERT_OK_AND_ASSIGN(const KinematicTree base_tree, LoadUrdfFile(base_urdf, quiet));
  ASSERT_OK_AND_ASSIGN(const KinematicTree arm_tree, LoadUrdfFile(arm_urdf, quiet));
  CompileOptions base_locks, arm_locks;
  for (const auto& [joint, value] : robot.locked_joints) {
    (base_tree.FindJoint(joint) ? base_locks : arm_locks).locked_joints[joint] = value;
  }
  ASSERT_OK_AND_ASSIGN(const Model base_model, CompileModel(base_tree, base_locks));
  ASSERT_OK_AND_ASSIGN(const Model arm_model, CompileModel(arm_tree, arm_locks));
  ASSERT_EQ(base_model.num_dofs, 0);
  ASSERT_EQ(arm_model.num_dofs, 7);
  Eigen::Isometry3d X_PA = Eigen::Isometry3d::Identity();
  X_PA.translation() = Eigen::Vector3d(0.2, -0.05, 0.4);
  X_PA.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();

  Data data(model), base_data(base_model), arm_data(arm_model);
  ForwardKinematics(base_model, base_data, Eigen::VectorXd(0));
  const Eigen::Isometry3d X_BP = base_data.X_WL[base_model.LinkIndex("summit_xl_base_link")];
  std::mt19937 rng(9);
  for (int sample = 0; sample < 10; ++sample) {
    Eigen::VectorXd q(model.num_dofs);
    for (int d = 0; d < model.num_dofs; ++d) q[d] = Uniform(rng, model.lower[d], model.upper[d]);
    ForwardKinematics(model, data, q);
    ForwardKinematics(arm_model, arm_data, q.tail(7));
    const Eigen::Isometry3d X_WB = PlanarBase(q[0], q[1], q[2]);
    for (int i = 0; i < base_model.num_links; ++i) {
      EXPECT_LT(
          MaxError(data.X_WL[model.LinkIndex(base_model.link_names[i])], X_WB * base_data.X_WL[i]),
          1e-12)
          << base_model.link_names[i];
    }
    for (int i = 0; i < arm_model.num_links; ++i) {
      EXPECT_LT(MaxError(data.X_WL[model.LinkIndex(arm_model.link_names[i])],
                         X_WB * X_BP * X_PA * arm_data.X_WL[i]),
                1e-12)
          << arm_model.link_names[i];
    }
  }
}

// ---- cuRobo cspace -----------------------------------------------------------------

TEST(CuroboCspaceTest, ReadsTheFrankaV2Block) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const CuroboCspace cspace,
                       ReadCuroboCspace(SharedAsset("franka_panda_curobo/franka_curobo_v2.yml")));
  ASSERT_EQ(cspace.joint_names.size(), 9u);
  EXPECT_EQ(cspace.joint_names[0], "panda_joint1");
  EXPECT_EQ(cspace.joint_names[8], "panda_finger_joint2");
  EXPECT_THAT(cspace.retract_config, ElementsAre(0.0, -1.3, 0.0, -2.5, 0.0, 1.5, 0.8, 0.04, 0.04));
  EXPECT_EQ(cspace.max_acceleration, std::vector<double>(9, 15.0));  // scalar broadcast
  EXPECT_EQ(cspace.max_jerk, std::vector<double>(9, 500.0));
  EXPECT_EQ(cspace.cspace_distance_weight, std::vector<double>(9, 1.0));
  EXPECT_EQ(cspace.null_space_weight, std::vector<double>(9, 1.0));
  EXPECT_EQ(cspace.lock_joints.at("panda_finger_joint1"), 0.04);
}

TEST(CuroboCspaceTest, RobotConfigAppliesItWithPrecedence) {
  SKIP_WITHOUT_SHARED_ASSETS();
  TempDir dir("curobo");
  const std::string config = dir.Write("panda.yaml", R"(
urdf: )" + SharedAsset("franka_panda_curobo/franka_panda.urdf") +
                                                         R"(
missing_meshes: warn
end_effector_link: panda_hand
virtual_base: {x: [-1, 1], y: [-1, 1], velocity: [0.3, 0.3, 0.6], acceleration: [1, 1, 2]}
curobo: {file: )" + SharedAsset("franka_panda_curobo/franka_curobo_v2.yml") +
                                                         R"(}
joint_weights: {panda_joint3: 4.0}
acceleration_limits: {panda_joint1: 5.0}
retract_config: {panda_joint7: 0.1}
)");
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(config));
  const Model& model = robot.model;
  // Fingers locked by the cuRobo lock_joints; the base in front.
  EXPECT_THAT(model.dof_names, ElementsAre("base_x", "base_y", "base_yaw", "panda_joint1",
                                           "panda_joint2", "panda_joint3", "panda_joint4",
                                           "panda_joint5", "panda_joint6", "panda_joint7"));
  EXPECT_EQ(robot.locked_joints.at("panda_finger_joint2"), 0.04);
  const auto at = [&](const Eigen::VectorXd& v, const char* dof) { return v[model.DofIndex(dof)]; };
  EXPECT_EQ(at(robot.joint_weights, "panda_joint3"), 4.0);         // config
  EXPECT_EQ(at(robot.joint_weights, "panda_joint2"), 1.0);         // cspace_distance_weight
  EXPECT_EQ(at(robot.acceleration_limits, "panda_joint1"), 5.0);   // config
  EXPECT_EQ(at(robot.acceleration_limits, "panda_joint2"), 15.0);  // cspace max_acceleration
  EXPECT_EQ(at(robot.acceleration_limits, "base_yaw"), 2.0);       // virtual_base
  EXPECT_EQ(at(robot.jerk_limits, "panda_joint5"), 500.0);
  EXPECT_EQ(at(robot.jerk_limits, "base_x"), kInf);
  EXPECT_EQ(at(robot.retract_config, "panda_joint4"), -2.5);  // cspace default_joint_position
  EXPECT_EQ(at(robot.retract_config, "panda_joint7"), 0.1);   // config
  EXPECT_EQ(at(robot.velocity_limits, "base_y"), 0.3);
  EXPECT_EQ(at(robot.velocity_limits, "panda_joint7"), 2.61);  // URDF
  EXPECT_EQ(at(robot.null_space_weights, "panda_joint1"), 1.0);
}

TEST(CuroboCspaceTest, V1StyleListsAndErrors) {
  TempDir dir("cspace");
  const std::string good = dir.Write("v1.yml", R"(robot_cfg:
  kinematics:
    cspace:
      joint_names: [j1, j2]
      retract_config: [0.1, 0.2]
      max_acceleration: [3.0, 4.0]
      max_jerk: 100
)");
  ASSERT_OK_AND_ASSIGN(const CuroboCspace c, ReadCuroboCspace(good));
  EXPECT_THAT(c.retract_config, ElementsAre(0.1, 0.2));
  EXPECT_THAT(c.max_acceleration, ElementsAre(3.0, 4.0));
  EXPECT_THAT(c.max_jerk, ElementsAre(100.0, 100.0));
  EXPECT_TRUE(c.null_space_weight.empty());

  const std::string short_list = dir.Write("short.yml", R"(robot_cfg:
  kinematics:
    cspace:
      joint_names: [j1, j2]
      null_space_weight: [1.0]
)");
  EXPECT_THAT(
      ReadCuroboCspace(short_list),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("short.yml:5: cspace.null_space_weight: expected 2 numbers, found 1")));
  const std::string none = dir.Write("none.yml", "robot_cfg: {kinematics: {}}\n");
  EXPECT_THAT(ReadCuroboCspace(none), StatusIs(absl::StatusCode::kInvalidArgument,
                                               HasSubstr("no robot_cfg.kinematics.cspace")));
  EXPECT_THAT(ReadCuroboCspace(dir.Write("bad.yml", "robot_cfg: [unclosed\n")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("malformed YAML")));
  EXPECT_THAT(ReadCuroboCspace("/nonexistent/x.yml"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("x.yml")));
}

// ---- Config errors ------------------------------------------------------------------

TEST(RobotConfigTest, ErrorsNameTheKeyAndLine) {
  const std::string urdf = ProjectFile("configs/robots/summit_franka.urdf");
  const std::string head = "urdf: " + urdf + "\nend_effector_link: panda_tcp\n";  // lines 1-2
  const std::string wheels =
      "locked_joints: {front_left_wheel_joint: 0, front_right_wheel_joint: 0, "
      "rear_left_wheel_joint: 0, "
      "rear_right_wheel_joint: 0}\n";
  struct Case {
    std::string label;
    std::string yaml;
    std::string message;
    bool parse_error;  // from ParseRobotConfig (else from AssembleRobot)
  };
  const std::vector<Case> cases = {
      {"unknown key", head + "jiont_weights: {a: 1}\n", "robot.yaml:3: unknown key 'jiont_weights'",
       true},
      {"no end effector", "urdf: x.urdf\n", "'end_effector_link'", true},
      {"urdf and base_urdf", head + "base_urdf: b.urdf\n",
       "give either 'urdf' or both 'base_urdf' and 'arm_urdf'", true},
      {"mount missing", "base_urdf: b.urdf\narm_urdf: a.urdf\nend_effector_link: e\n", "'mount'",
       true},
      {"bad range", head + "virtual_base: {x: [1, -1]}\n",
       "robot.yaml:3: virtual_base.x: lower 1 > upper -1", true},
      {"not a number", head + "joint_weights: {panda_joint1: heavy}\n",
       "robot.yaml:3: joint_weights.panda_joint1: expected a finite number, got 'heavy'", true},
      {"non-positive weight", head + "joint_weights: {panda_joint1: -1}\n",
       "robot.yaml:3: joint_weights.panda_joint1: must be > 0", true},
      {"bad mesh policy", head + "missing_meshes: maybe\n",
       "robot.yaml:3: missing_meshes: expected error, warn or ignore", true},
      {"unknown end effector", "urdf: " + urdf + "\nend_effector_link: claw\n",
       "end_effector_link 'claw' is not a link of the robot", false},
      {"weight for a locked joint", head + wheels + "joint_weights: {front_left_wheel_joint: 2}\n",
       "joint_weights names locked joint 'front_left_wheel_joint'", false},
      {"weight for a mimic joint", head + wheels + "joint_weights: {panda_finger_joint2: 2}\n",
       "joint_weights names 'panda_finger_joint2', which is not a DoF (mimic joint)", false},
      {"unknown joint", head + "acceleration_limits: {elbow: 2}\n",
       "acceleration_limits names 'elbow', which is not a joint of the robot", false},
      {"retract outside limits", head + wheels + "retract_config: {panda_joint4: 0.5}\n",
       "retract value 0.5 of 'panda_joint4' is outside its limits", false},
      {"base link not root", head + "base_link: panda_link0\n",
       "base_link 'panda_link0' is not the root link of the robot ('base_link')", false},
      {"missing urdf", "urdf: /nonexistent/robot.urdf\nend_effector_link: e\n", "robot.urdf",
       false},
  };
  for (const Case& c : cases) {
    absl::StatusOr<RobotConfig> config = ParseRobotConfig(c.yaml, "/", "robot.yaml");
    if (c.parse_error) {
      EXPECT_THAT(config, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
          << c.label;
      continue;
    }
    ASSERT_OK(config) << c.label;
    const absl::StatusOr<RobotDescription> robot = AssembleRobot(*config);
    ASSERT_FALSE(robot.ok()) << c.label;
    EXPECT_THAT(std::string(robot.status().message()), HasSubstr(c.message)) << c.label;
  }
}

TEST(RobotConfigTest, MissingLimitsAreWarnedNotInvented) {
  const std::string yaml =
      "urdf: " + ProjectFile("configs/robots/summit_franka.urdf") +
      "\nend_effector_link: panda_tcp\nvirtual_base: {x: [-1, 1]}\n"
      "locked_joints: {front_left_wheel_joint: 0, front_right_wheel_joint: 0, "
      "rear_left_wheel_joint: 0, rear_right_wheel_joint: 0, panda_finger_joint1: 0.01}\n";
  ASSERT_OK_AND_ASSIGN(const RobotConfig config, ParseRobotConfig(yaml, "/", "r.yaml"));
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, AssembleRobot(config));
  EXPECT_EQ(robot.velocity_limits[0], kInf);
  EXPECT_EQ(robot.acceleration_limits[5], kInf);
  EXPECT_EQ(robot.model.lower[1], -kInf);  // y not given: unbounded
  EXPECT_THAT(robot.warnings, ::testing::Contains(HasSubstr("DoF 'base_x' has no velocity limit")));
  EXPECT_THAT(robot.warnings,
              ::testing::Contains(HasSubstr("DoF 'panda_joint3' has no acceleration limit")));
}

using ::automoma::testing::kFoldingArmUrdf;

TEST(RobotConfigTest, SelfCollisionIgnoreFromSrdfAndBothYamlForms) {
  TempDir dir("ignore");
  dir.Write("arm.urdf", kFoldingArmUrdf);
  dir.Write("arm.srdf", R"(<robot name="folding_arm">
    <group name="arm"><chain base_link="base" tip_link="tip"/></group>
    <disable_collisions link1="tip" link2="base" reason="Never"/>
    <disable_collisions link1="a" link2="ghost_link" reason="Other variant"/>
  </robot>)");
  const std::string common = "urdf: arm.urdf\nend_effector_link: tip\nsrdf: arm.srdf\n";
  for (const std::string ignore : {"self_collision_ignore: {a: [tip], b: [base]}\n",
                                   "self_collision_ignore: [[tip, a], [b, base]]\n"}) {
    ASSERT_OK_AND_ASSIGN(RobotConfig config,
                         ParseRobotConfig(common + ignore, dir.path(), "arm.yaml"));
    EXPECT_TRUE(config.excuse_home_pose_contacts);
    ASSERT_OK_AND_ASSIGN(const RobotDescription robot, AssembleRobot(config));
    using P = std::pair<std::string, std::string>;
    // Sorted, each pair (min, max), duplicates folded, the SRDF's unknown link dropped with a warning.
    EXPECT_THAT(robot.self_collision_ignore,
                ElementsAre(P{"a", "tip"}, P{"b", "base"}, P{"base", "tip"}))
        << ignore;
    EXPECT_THAT(robot.warnings,
                Contains(AllOf(HasSubstr("ghost_link"), HasSubstr("not a link of the robot"))));
  }
  // home_pose_contacts: check | excuse; anything else names the key.
  ASSERT_OK_AND_ASSIGN(RobotConfig checked, ParseRobotConfig(common + "home_pose_contacts: check\n",
                                                             dir.path(), "arm.yaml"));
  EXPECT_FALSE(checked.excuse_home_pose_contacts);
  EXPECT_THAT(
      ParseRobotConfig(common + "home_pose_contacts: maybe\n", dir.path(), "arm.yaml").status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("home_pose_contacts")));
  EXPECT_THAT(
      ParseRobotConfig(common + "self_collision_ignore: [[a]]\n", dir.path(), "arm.yaml").status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("self_collision_ignore")));
  // A missing SRDF is an error naming it.
  ASSERT_OK_AND_ASSIGN(RobotConfig missing,
                       ParseRobotConfig("urdf: arm.urdf\nend_effector_link: tip\nsrdf: nope.srdf\n",
                                        dir.path(), "arm.yaml"));
  EXPECT_THAT(AssembleRobot(missing).status(),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("nope.srdf")));
}

TEST(RobotConfigTest, BareUrdfLoadsWithDefaults) {
  TempDir dir("bare");
  const std::string path = dir.Write("arm.urdf", kFoldingArmUrdf);
  EXPECT_TRUE(IsBareUrdf(path));
  EXPECT_TRUE(IsBareUrdf(std::string("  \n") + kFoldingArmUrdf));
  EXPECT_FALSE(IsBareUrdf("configs/robots/summit_franka.yaml"));
  EXPECT_FALSE(IsBareUrdf("urdf: arm.urdf\nend_effector_link: tip\n"));
  for (const std::string& source : {path, std::string(kFoldingArmUrdf)}) {
    ASSERT_OK_AND_ASSIGN(const RobotDescription robot, AssembleRobot(BareUrdfRobotConfig(source)));
    EXPECT_FALSE(robot.has_virtual_base);
    EXPECT_THAT(robot.model.dof_names, ElementsAre("j1", "j2", "j3"));
    // The end effector: the link behind the most movable joints, named in a warning.
    EXPECT_EQ(robot.end_effector_link, "tip");
    EXPECT_THAT(robot.warnings,
                Contains(AllOf(HasSubstr("no end_effector_link"), HasSubstr("'tip'"))));
    EXPECT_EQ(robot.retract_config, Eigen::VectorXd::Zero(3));
  }
}

// ---- File resolver --------------------------------------------------------------------

TEST(RobotConfigTest, RootedResolverRefusesEveryFileOutsideTheRoot) {
  TempDir dir("rooted");
  fs::create_directories(dir.path() + "/root");
  fs::create_directories(dir.path() + "/outside");
  const std::string base = R"(<robot name="cart"><link name="cart"/></robot>)";
  const std::string arm = R"(<robot name="arm"><link name="a0"/><link name="a1"/>
    <joint name="j" type="revolute"><parent link="a0"/><child link="a1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  dir.Write("root/base.urdf", base);
  dir.Write("outside/base.urdf", base);
  dir.Write("root/arm.urdf", arm);
  const std::string mount = "mount: {parent_link: cart}\nend_effector_link: a1\n";
  const std::string inside =
      dir.Write("root/robot.yaml", "base_urdf: base.urdf\narm_urdf: arm.urdf\n" + mount);
  const std::string escape = dir.Write(
      "root/escape.yaml", "base_urdf: ../outside/base.urdf\narm_urdf: arm.urdf\n" + mount);
  const RootedFileResolver files({dir.path() + "/root"});
  ASSERT_OK(LoadRobotConfig(inside, &files).status());
  EXPECT_OK(LoadRobotConfig(escape).status());  // no resolver: every path, as before
  EXPECT_THAT(LoadRobotConfig(escape, &files).status(),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("URDF '"), HasSubstr("outside/base.urdf"),
                             HasSubstr("outside the allowed asset roots"))));
  // The robot YAML itself.
  const std::string outside_yaml =
      dir.Write("outside/robot.yaml", "urdf: ../root/arm.urdf\nend_effector_link: a1\n");
  EXPECT_THAT(LoadRobotConfig(outside_yaml, &files).status(),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       HasSubstr("robot config '" + outside_yaml + "'")));
  // A mesh outside, named by a URDF inside: refused even when missing meshes are ignored.
  dir.Write("outside/m.stl", "solid m\nendsolid m\n");
  dir.Write("root/meshy.urdf", R"(<robot name="m"><link name="b"><collision><geometry>
    <mesh filename="../outside/m.stl"/></geometry></collision></link></robot>)");
  const std::string meshy = dir.Write(
      "root/meshy.yaml", "urdf: meshy.urdf\nend_effector_link: b\nmissing_meshes: ignore\n");
  EXPECT_OK(LoadRobotConfig(meshy).status());
  EXPECT_THAT(LoadRobotConfig(meshy, &files).status(),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("mesh file"), HasSubstr("m.stl"))));
  // The SRDF and a package root.
  dir.Write("outside/x.srdf", R"(<robot name="arm"/>)");
  const std::string srdf = dir.Write(
      "root/srdf.yaml", "urdf: arm.urdf\nend_effector_link: a1\nsrdf: ../outside/x.srdf\n");
  EXPECT_OK(LoadRobotConfig(srdf).status());
  EXPECT_THAT(
      LoadRobotConfig(srdf, &files).status(),
      StatusIs(absl::StatusCode::kPermissionDenied, AllOf(HasSubstr("SRDF"), HasSubstr("x.srdf"))));
  const std::string package =
      dir.Write("root/package.yaml",
                "urdf: arm.urdf\nend_effector_link: a1\npackage_roots: {other: ../outside}\n");
  EXPECT_OK(LoadRobotConfig(package).status());
  EXPECT_THAT(LoadRobotConfig(package, &files).status(),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("package root 'other'")));
}

}  // namespace
}  // namespace automoma
