// Can summit_franka grasp the task wall cabinet's door handle from its
// approach region? Measured with VKC IK (engine/ik): the base held at poses
// whose footprint lies inside the approach region, facing the cabinet, the
// door closed, the arm free; success = the chain closes within the IK
// tolerance for at least one base pose and one of the front grasps. Arm-scene
// collisions are not part of this test (the planner handles them).
//
// This is what KitchenCheckOptions::{handle_min_z, handle_max_z,
// handle_max_setback} are set from: the scan below prints the measured
// reachable handle heights over a counter, and the tests assert that the
// configured range lies inside it and that every generated level's task is
// reachable.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include "absl/strings/str_format.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/scenegen/kitchen_check.h"
#include "engine/scenegen/kitchen_generator.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;

class Reach : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto robot = LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml"));
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = new RobotDescription(*std::move(robot));
    auto object = LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml"));
    ASSERT_TRUE(object.ok()) << object.status();
    object_ = new ObjectDescription(*std::move(object));
  }
  static void TearDownTestSuite() {
    delete robot_;
    delete object_;
  }

  /// Base poses [x, y, yaw] inside `region`, facing −x_O, the footprint
  /// (0.72 × 0.61 m) `inset` m inside the region on every side.
  static std::vector<Eigen::Vector3d> BasePoses(const Eigen::Isometry3d& X_WO,
                                                const Eigen::AlignedBox3d& region, double inset) {
    const Eigen::Vector2d p_O = X_WO.translation().head<2>();
    const Eigen::Vector2d x_O = X_WO.linear().col(0).head<2>(),
                          y_O = X_WO.linear().col(1).head<2>();
    double d_lo = 1e9, s_lo = 1e9, s_hi = -1e9;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d corner((c & 1) ? region.max().x() : region.min().x(),
                                   (c & 2) ? region.max().y() : region.min().y());
      d_lo = std::min(d_lo, (corner - p_O).dot(x_O));
      s_lo = std::min(s_lo, (corner - p_O).dot(y_O));
      s_hi = std::max(s_hi, (corner - p_O).dot(y_O));
    }
    const double half_length = 0.36, half_width = 0.305;
    const double d = d_lo + inset + half_length;
    const double yaw = std::atan2(-x_O.y(), -x_O.x());
    std::vector<Eigen::Vector3d> poses;
    const double a = s_lo + inset + half_width, b = s_hi - inset - half_width;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d p = p_O + d * x_O + (a + (b - a) * i / 4.0) * y_O;
      poses.emplace_back(p.x(), p.y(), yaw);
    }
    return poses;
  }

  /// Number of (grasp, base pose) pairs for which the closed-door VKC IK succeeds.
  static int Reachable(const Eigen::Isometry3d& X_WO, const std::vector<Eigen::Vector3d>& poses) {
    int solved = 0;
    for (int g : {0, 1, 2, 4, 5}) {  // the front grasps (3 is the flipped front)
      const Grasp& grasp = object_->grasps[g];
      VkcTask task;
      task.fixed_link = object_->fixed_link;
      task.X_WO = X_WO;
      task.object_joint_values = object_->default_joint_values;
      task.grasp_link = grasp.link;
      task.X_HE = grasp.X_HG;
      task.task_joints = object_->task_joints;
      auto vkc = BuildVkc(MakeVkcRobot(*robot_), object_->tree, task);
      EXPECT_TRUE(vkc.ok()) << vkc.status();
      if (!vkc.ok()) return 0;
      EXPECT_EQ(vkc->dofs[0].joint, "base_x");
      EXPECT_EQ(vkc->dofs[2].joint, "base_yaw");
      std::vector<IkGoal> goals;
      for (const Eigen::Vector3d& pose : poses) {
        auto goal = MakeVkcGoal(*vkc, std::map<std::string, double>{{"door_joint", 0.0}});
        EXPECT_TRUE(goal.ok()) << goal.status();
        for (int i = 0; i < 3; ++i) goal->fixed_dofs.emplace_back(i, pose[i]);
        goals.push_back(*std::move(goal));
      }
      IkOptions options;
      options.num_seeds = 24;
      options.num_threads = 1;
      options.random_seed = 7;
      auto results = SolveVkcIk(*vkc, goals, options);
      EXPECT_TRUE(results.ok()) << results.status();
      if (!results.ok()) return 0;
      for (const IkResult& r : *results) solved += r.outcome == IkOutcome::kSuccess;
    }
    return solved;
  }

  static RobotDescription* robot_;
  static ObjectDescription* object_;
};
RobotDescription* Reach::robot_ = nullptr;
ObjectDescription* Reach::object_ = nullptr;

// A cabinet on the wall x = 0 facing +x, over furniture whose front is at
// x = front; approach region as the generator makes it (0.03 m gap, 0.95 deep,
// 1.0 wide, centred on the cabinet).
struct Synthetic {
  Eigen::Isometry3d X_WO;
  Eigen::AlignedBox3d region;
};
Synthetic CabinetOver(double front, double handle_z) {
  const double handle_local_z = 0.12;  // wall_cabinet.urdf: handle 0.12 m above the cabinet bottom
  Synthetic s;
  s.X_WO = Eigen::Isometry3d::Identity();
  s.X_WO.translation() = Eigen::Vector3d(0, 0, handle_z - handle_local_z);
  s.region = Eigen::AlignedBox3d(Eigen::Vector3d(front + 0.03, -0.5, 0),
                                 Eigen::Vector3d(front + 0.98, 0.5, 0.4));
  return s;
}

TEST_F(Reach, ScanOfHandleHeightsOverACounter) {
  const KitchenCheckOptions check;
  for (double front : {0.60, 0.67}) {
    std::string line;
    for (double z = 0.95; z <= 1.651; z += 0.05) {
      const Synthetic s = CabinetOver(front, z);
      const int at_edge = Reachable(s.X_WO, BasePoses(s.X_WO, s.region, 0.0));
      const int inset = Reachable(s.X_WO, BasePoses(s.X_WO, s.region, check.footprint_margin));
      line += absl::StrFormat(" %.2f:%d/%d", z, at_edge, inset);
      // The configured range must be reachable with the base at the region's edge.
      if (z >= check.handle_min_z - 1e-9 && z <= check.handle_max_z + 1e-9) {
        EXPECT_GT(at_edge, 0) << "front " << front << " handle z " << z;
      }
    }
    std::cout << "[ info ] front " << front
              << " m: handle z: reachable (grasp, pose) pairs of 25, base at edge / "
              << check.footprint_margin << " m inset:" << line << "\n";
  }
}

TEST_F(Reach, EveryLevelsTaskCabinetIsReachable) {
  for (int level = kMinKitchenLevel; level <= kMaxKitchenLevel; ++level) {
    KitchenOptions o;
    o.level = level;
    o.seed = 0;
    o.object_config_dir = ProjectFile("configs/objects");
    o.scene_dir = ProjectFile("configs/scenes");
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(o));
    const KitchenTarget& t = k.targets[0];
    const int solved = Reachable(t.X_WO, BasePoses(t.X_WO, t.approach_region, 0.0));
    std::cout << "[ info ] level " << level << ": " << solved
              << "/25 (grasp, base pose) pairs reach the handle\n";
    EXPECT_GT(solved, 0) << "level " << level;
  }
}

// GraspReachOf on every level's task cabinet, each grasp of the object at
// the paper job's start and goal (door 0 and 1.2 rad): prints the TCP height
// and the outcome; all must be reachable (the generator enforces it), and
// the cost per target is printed.
TEST_F(Reach, GraspReachOfEveryLevelsTaskCabinet) {
  for (int level = kMinKitchenLevel; level <= kMaxKitchenLevel; ++level) {
    KitchenOptions o;
    o.level = level;
    o.seed = 0;
    o.object_config_dir = ProjectFile("configs/objects");
    o.scene_dir = ProjectFile("configs/scenes");
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(o));
    KitchenCheckOptions check;  // every grasp of the object
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_OK_AND_ASSIGN(const std::vector<GraspReach> reach,
                         GraspReachOf(k.scene, k.targets[0], *robot_, check));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::string line;
    for (const GraspReach& r : reach) {
      line += absl::StrFormat(" %s@%.1f:z=%.3f:%s(%d)", r.grasp, r.joint_value, r.p_W_tcp.z(),
                              r.reached ? "ok" : "NO", r.seeds_tried);
      EXPECT_TRUE(r.reached) << "level " << level << " " << r.grasp << " at " << r.joint_value;
    }
    std::cout << "[ info ] level " << level << " (" << ms << " ms):" << line << "\n";
  }
}

GeneratedKitchen Level(int level) {
  KitchenOptions o;
  o.level = level;
  o.seed = 0;
  o.object_config_dir = ProjectFile("configs/objects");
  o.scene_dir = ProjectFile("configs/scenes");
  auto k = GenerateKitchen(o);
  EXPECT_TRUE(k.ok()) << k.status();
  return k.ok() ? *std::move(k) : GeneratedKitchen{};
}

// `scene` with the task cabinet (`element`) moved up by dz.
SceneDescription Raised(SceneDescription scene, double dz,
                        const std::string& element = kTaskWallCabinet) {
  for (SceneElement& e : scene.elements) {
    if (e.name == element) e.X_WE.translation().z() += dz;
  }
  return scene;
}

// The calibration of reach_height_margin (kitchen_check.h): front_upper,
// closed door, the cabinet over a 0.60 m counter with the generator's
// approach region (CabinetOver; the old kitchen_level3 and kitchen_level6
// task cabinets stood so, 0.63 m from the region's near edge). Free-arm IK
// reaches TCP heights up to 1.48 m; with the margin the rule accepts 1.46 m
// (level 3: planned 4/4 in the paper job) and rejects 1.48 m (the old
// level 6: planned 0/4).
TEST_F(Reach, ScanOfFrontUpperHeights) {
  KitchenCheckOptions with_margin;
  with_margin.reach_grasps = {"front_upper"};
  with_margin.reach_joint_values = {0.0};
  KitchenCheckOptions no_margin = with_margin;
  no_margin.reach_height_margin = 0.0;
  const double upper_offset = 0.05;  // front_upper: TCP 0.05 m above the handle centre
  auto reached_at = [&](double tcp_z, const KitchenCheckOptions& o) {
    const Synthetic s = CabinetOver(0.60, tcp_z - upper_offset);
    auto scene =
        ParseScene(absl::StrFormat("name: s\nelements:\n  - {name: %s, type: object, config: "
                                   "../objects/wall_cabinet.yaml, xyz: [0, 0, %.4f]}\n",
                                   kTaskWallCabinet, s.X_WO.translation().z()),
                   ProjectFile("configs/scenes"), "synthetic.yaml");
    EXPECT_TRUE(scene.ok()) << scene.status();
    if (!scene.ok()) return false;
    KitchenTarget t;
    t.element = kTaskWallCabinet;
    t.joint = "door_joint";
    t.X_WO = s.X_WO;
    t.approach_region = s.region;
    auto r = GraspReachOf(*scene, t, *robot_, o);
    EXPECT_TRUE(r.ok()) << r.status();
    if (!r.ok()) return false;
    EXPECT_NEAR((*r)[0].p_W_tcp.z(), tcp_z, 1e-9);
    return (*r)[0].reached;
  };
  std::string line;
  for (int cm = 140; cm <= 152; ++cm) {
    line += absl::StrFormat(" %.2f:%d/%d", cm / 100.0, reached_at(cm / 100.0, no_margin),
                            reached_at(cm / 100.0, with_margin));
  }
  std::cout << "[ info ] front 0.60 m, front_upper TCP z: reached without / with the margin:"
            << line << "\n";
  EXPECT_TRUE(reached_at(1.46, with_margin));
  EXPECT_TRUE(reached_at(1.48, no_margin));
  EXPECT_FALSE(reached_at(1.48, with_margin));
  EXPECT_FALSE(reached_at(1.55, no_margin));
}

// A level-4 layout with the task cabinet 5 cm higher: the handle (1.45 m)
// still passes the handle-height band, but the front_upper TCP (1.50 m) is
// out of reach: only the IK rule finds it, and names the grasp.
TEST_F(Reach, CheckKitchenRejectsAnUpperGraspOutOfReach) {
  const GeneratedKitchen k = Level(4);
  ASSERT_FALSE(k.targets.empty());
  const SceneDescription raised = Raised(k.scene, 0.05);
  ASSERT_OK_AND_ASSIGN(const Eigen::Vector3d handle, HandlePosition(raised, kTaskWallCabinet));
  KitchenCheckOptions band_only;
  ASSERT_GE(handle.z(), band_only.handle_min_z);
  ASSERT_LE(handle.z(), band_only.handle_max_z);
  EXPECT_TRUE(CheckKitchen(raised, k.targets, band_only).empty());

  KitchenCheckOptions with_robot;
  with_robot.reach_robot = robot_;
  EXPECT_TRUE(CheckKitchen(k.scene, k.targets, with_robot).empty());
  const std::vector<KitchenProblem> problems = CheckKitchen(raised, k.targets, with_robot);
  bool upper = false;
  for (const KitchenProblem& p : problems) {
    std::cout << "[ info ] " << p.message << "\n";
    EXPECT_EQ(p.kind, KitchenProblem::Kind::kReach) << p.message;
    EXPECT_EQ(p.element, kTaskWallCabinet);
    EXPECT_NE(p.other, "front_lower") << p.message;
    upper |= p.other == "front_upper";
  }
  EXPECT_TRUE(upper);
}

// GraspReachOf against independent references: the TCP position from the
// handle position and the grasp offset (closed door: the handle frame is
// parallel to O), and a reached grasp's robot joints put the robot's own FK
// TCP on the (raised) target with the base footprint inside the region.
TEST_F(Reach, GraspReachOfMatchesTheRobotsForwardKinematics) {
  const GeneratedKitchen k = Level(6);
  ASSERT_FALSE(k.targets.empty());
  const KitchenTarget& t = k.targets[0];
  KitchenCheckOptions o;
  ASSERT_OK_AND_ASSIGN(const auto reach, GraspReachOf(k.scene, t, *robot_, o));
  ASSERT_EQ(reach.size(), object_->grasps.size() * o.reach_joint_values.size());
  ASSERT_OK_AND_ASSIGN(const Eigen::Vector3d handle, HandlePosition(k.scene, kTaskWallCabinet));
  Data data(robot_->model);
  for (const GraspReach& r : reach) {
    const Grasp& g = *std::find_if(object_->grasps.begin(), object_->grasps.end(),
                                   [&](const Grasp& x) { return x.name == r.grasp; });
    if (r.joint_value == 0.0) {
      EXPECT_LT((r.p_W_tcp - (handle + t.X_WO.linear() * g.X_HG.translation())).norm(), 1e-9)
          << r.grasp;
    } else {  // the door swung: the TCP stays at the handle's height
      EXPECT_NEAR(r.p_W_tcp.z(), handle.z() + g.X_HG.translation().z(), 1e-9) << r.grasp;
      EXPECT_GT((r.p_W_tcp - (handle + t.X_WO.linear() * g.X_HG.translation())).norm(), 0.1)
          << r.grasp;
    }
    ASSERT_TRUE(r.reached) << r.grasp << " at " << r.joint_value;
    ASSERT_EQ(r.q_robot.size(), robot_->model.num_dofs);
    ForwardKinematics(robot_->model, data, r.q_robot);
    const Eigen::Vector3d tcp = data.X_WL[robot_->end_effector].translation();
    // The IK's tolerances bound the chain closure at the cabinet root F
    // (5 mm, 0.05 rad): at the TCP, e_p + lever · e_R.
    const Eigen::Vector3d target = r.p_W_tcp + Eigen::Vector3d(0, 0, o.reach_height_margin);
    const double lever =
        (target - (t.X_WO.translation() + Eigen::Vector3d(0, 0, o.reach_height_margin))).norm();
    EXPECT_LT((tcp - target).norm(), 5e-3 + lever * 0.05 + 1e-6)
        << r.grasp << " at " << r.joint_value;
    const int bx = robot_->model.DofIndex("base_x"), by = robot_->model.DofIndex("base_y");
    const double yaw = r.q_robot[robot_->model.DofIndex("base_yaw")];
    for (int c = 0; c < 4; ++c) {  // footprint corners
      const Eigen::Vector2d local((c & 1 ? 1 : -1) * o.robot_footprint.x() / 2,
                                  (c & 2 ? 1 : -1) * o.robot_footprint.y() / 2);
      const Eigen::Vector2d corner =
          Eigen::Vector2d(r.q_robot[bx], r.q_robot[by]) + Eigen::Rotation2Dd(yaw) * local;
      EXPECT_GE(corner.x(), t.approach_region.min().x() - 1e-6) << r.grasp;
      EXPECT_LE(corner.x(), t.approach_region.max().x() + 1e-6) << r.grasp;
      EXPECT_GE(corner.y(), t.approach_region.min().y() - 1e-6) << r.grasp;
      EXPECT_LE(corner.y(), t.approach_region.max().y() + 1e-6) << r.grasp;
    }
  }
}

// The committed scenes pass the full check, IK reach rule included.
TEST_F(Reach, CommittedLevelsPassTheGraspReachRule) {
  KitchenCheckOptions with_robot;
  with_robot.reach_robot = robot_;
  for (int level = kMinKitchenLevel; level <= kMaxKitchenLevel; ++level) {
    const GeneratedKitchen k = Level(level);
    ASSERT_OK_AND_ASSIGN(
        const SceneDescription committed,
        LoadScene(ProjectFile("configs/scenes/kitchen_level" + std::to_string(level) + ".yaml")));
    for (const KitchenProblem& p : CheckKitchen(committed, k.targets, with_robot)) {
      ADD_FAILURE() << "level " << level << ": " << p.message;
    }
  }
}

// kitchen_basic (hand-written, no approach regions): its wall cabinet over
// the counter run, with the generator's approach region in front of the run
// (0.03 m gap, 0.95 m deep, 1.0 m wide). At the committed height (bottom
// 1.28 m) the default job's three grasps pass the rule; at 1.30 m and at the
// old 1.35 m front_upper fails it, front_lower passes (the default job
// planned front_upper 0/4 at 1.35 m, 1/4 at 1.30 m, 4/4 at 1.28 m;
// front_lower 4/4 at each).
TEST_F(Reach, KitchenBasicWallCabinetGrasps) {
  ASSERT_OK_AND_ASSIGN(const SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml")));
  ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d counter, ElementBounds(scene, "counter_run"));
  const SceneElement* cabinet = scene.FindElement("wall_cabinet");
  ASSERT_NE(cabinet, nullptr);
  ASSERT_NEAR(cabinet->X_WE.translation().z(), 1.28, 1e-9);
  KitchenTarget t;
  t.element = "wall_cabinet";
  t.joint = "door_joint";
  t.X_WO = cabinet->X_WE;
  const double y = cabinet->X_WE.translation().y();
  t.approach_region = Eigen::AlignedBox3d(Eigen::Vector3d(counter.min().x() - 0.98, y - 0.5, 0),
                                          Eigen::Vector3d(counter.min().x() - 0.03, y + 0.5, 0.4));
  KitchenCheckOptions o;
  o.reach_grasps = {"front_center", "front_upper", "front_lower"};  // configs/jobs/default.yaml
  ASSERT_OK_AND_ASSIGN(const auto now, GraspReachOf(scene, t, *robot_, o));
  for (const GraspReach& r : now) EXPECT_TRUE(r.reached) << r.grasp << " at " << r.joint_value;
  for (double bottom : {1.30, 1.35}) {
    ASSERT_OK_AND_ASSIGN(const auto higher,
                         GraspReachOf(Raised(scene, bottom - 1.28, "wall_cabinet"), t, *robot_, o));
    for (const GraspReach& r : higher) {
      std::cout << "[ info ] kitchen_basic, cabinet bottom " << bottom << " m: " << r.grasp
                << " at " << r.joint_value << (r.reached ? " reached" : " out of reach") << "\n";
      if (r.grasp == "front_upper" && r.joint_value == 0.0) {
        EXPECT_FALSE(r.reached) << bottom;
      }
      if (r.grasp == "front_lower") {
        EXPECT_TRUE(r.reached) << bottom;
      }
    }
  }
}

}  // namespace
}  // namespace automoma
