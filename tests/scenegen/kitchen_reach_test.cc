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
  static std::vector<Eigen::Vector3d> BasePoses(const Eigen::Isometry3d& X_WO, const Eigen::AlignedBox3d& region,
                                                double inset) {
    const Eigen::Vector2d p_O = X_WO.translation().head<2>();
    const Eigen::Vector2d x_O = X_WO.linear().col(0).head<2>(), y_O = X_WO.linear().col(1).head<2>();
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
      task.X_W_object = X_WO;
      task.object_joint_values = object_->default_joint_values;
      task.grasp_link = grasp.link;
      task.X_HE = grasp.X_LinkTcp;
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
  s.region = Eigen::AlignedBox3d(Eigen::Vector3d(front + 0.03, -0.5, 0), Eigen::Vector3d(front + 0.98, 0.5, 0.4));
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
    std::cout << "[ info ] front " << front << " m: handle z: reachable (grasp, pose) pairs of 25, base at edge / "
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
    std::cout << "[ info ] level " << level << ": " << solved << "/25 (grasp, base pose) pairs reach the handle\n";
    EXPECT_GT(solved, 0) << "level " << level;
  }
}

}  // namespace
}  // namespace automoma
