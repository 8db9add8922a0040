// Object-pose goals in PlanTasks: summit_franka pushes the
// project's chair across the floor (ChainConstraint::kPlanar) and carries the
// project's box from one table to another (kFree). On top of the planner's
// own strict validation, every success is checked independently here: the
// object's pose at every time-scaled sample is recomputed from the ROBOT
// model alone (kinematics FK of summit_franka to its TCP, then the grasp and
// the handle joint origin of the object URDF: X_WF = X_WE · X_HEᵀ⁻¹ · X_FH⁻¹,
// no VKC involved), and compared with the plane and the goal. Bad inputs
// (pose goal on a fixed VKC, a target off the plane, an unreachable target)
// fail with the right status.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "engine/common/status_macros.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/object_pose_goal.h"
#include "engine/tasks/planner.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"
#include "tests/common/status_matchers.h"
#include "tests/common/assets.h"
#include "tests/common/vkc_tasks.h"
#include "tests/tasks/tasks_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const RobotDescription& Robot() { return *test_util::SummitFranka(); }

Eigen::Isometry3d PlanarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

SceneDescription MakeScene(const std::string& yaml) {
  auto scene = ParseScene(yaml, ProjectFile("configs/scenes"), "inline.yaml");
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scene.ok() ? *std::move(scene) : SceneDescription{};
}

// The chair's room: floor, a wall 1 m beyond the push target and a cabinet
// box beside the path.
const SceneDescription& ChairRoom() {
  static const SceneDescription* s = new SceneDescription(MakeScene(R"(name: chair_room
bounds: {min: [-1.0, -1.3, -0.05], max: [3.0, 1.3, 2.0]}
elements:
  - {name: floor, type: box, size: [4.0, 2.6, 0.05], xyz: [1.0, 0, -0.025], tags: [floor]}
  - {name: wall, type: box, size: [0.1, 2.6, 2.0], xyz: [2.8, 0, 1.0], tags: [wall]}
  - {name: cabinet, type: box, size: [0.5, 0.4, 0.9], xyz: [1.3, 0.95, 0.45]}
)"));
  return *s;
}

// Two tables 1 m apart (centres), tops at 0.45 m, with a divider 0.65 m high
// between them; the box starts on A and goes to B over the divider, released
// 3 cm above the table tops (configs/objects/box.yaml).
constexpr double kTableTop = 0.45, kRelease = 0.03;
const SceneDescription& TableRoom() {
  static const SceneDescription* s = new SceneDescription(MakeScene(test_util::kTableRoomYaml));
  return *s;
}

struct Task {
  ObjectDescription object;
  Grasp grasp;
  Eigen::Isometry3d X_WO;
  std::shared_ptr<const PlanningContext> context;
};

absl::StatusOr<Task> MakeTask(const std::string& name, const Eigen::Isometry3d& X_WO,
                              const SceneDescription* scene) {
  Task t;
  AUTOMOMA_ASSIGN_OR_RETURN(t.object,
                            LoadObjectConfig(ProjectFile("configs/objects/" + name + ".yaml")));
  t.grasp = t.object.grasps.at(0);
  t.X_WO = X_WO;
  // The object's declared constraint (planar chair, free box).
  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc,
                            BuildObjectVkc(Robot(), t.object, t.grasp, {.X_W_root = X_WO}));
  AUTOMOMA_ASSIGN_OR_RETURN(
      t.context,
      BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), Robot(), scene, ""));
  return t;
}

const Task& Chair() {
  static const Task* t = [] {
    auto task = MakeTask("chair", PlanarPose(1.0, 0.0, 0.0, 0.0), &ChairRoom());
    EXPECT_TRUE(task.ok()) << task.status();
    return task.ok() ? new Task(*std::move(task)) : nullptr;
  }();
  return *t;
}

const Task& Box() {
  static const Task* t = [] {
    auto task = MakeTask("box", PlanarPose(1.05, -0.5, kTableTop + kRelease, 0.0), &TableRoom());
    EXPECT_TRUE(task.ok()) << task.status();
    return task.ok() ? new Task(*std::move(task)) : nullptr;
  }();
  return *t;
}

// X_WF of the object's root from the robot model alone (header comment):
// FK of summit_franka at the robot part of x (by DoF name), TCP pose X_WE,
// the handle H at X_WE · X_HE⁻¹, the root F at X_WH · X_FH⁻¹ with X_FH the
// handle joint's origin in the object URDF (handle child of the root).
Eigen::Isometry3d IndependentObjectPose(const Task& t, const Eigen::VectorXd& x) {
  const Vkc& vkc = *t.context->vkc;
  const Model& robot = Robot().model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.num_dofs);
  for (int i = 0; i < robot.num_dofs; ++i) {
    const int k = vkc.model.DofIndex(robot.dof_names[i]);
    EXPECT_GE(k, 0) << robot.dof_names[i];
    if (k >= 0) q[i] = x[k];
  }
  Data data(robot);
  ForwardKinematics(robot, data, q, Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d X_WE = data.X_WL[Robot().end_effector];
  const JointDescription* handle_joint = nullptr;
  for (const JointDescription& j : t.object.tree.joints) {
    if (j.child_link == t.grasp.link) handle_joint = &j;
  }
  EXPECT_NE(handle_joint, nullptr);
  EXPECT_EQ(handle_joint->parent_link, t.object.tree.root_link);
  return X_WE * t.grasp.X_HG.inverse() * handle_joint->X_PJ.inverse();
}

double Yaw(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

// Prints and checks one successful plan's object motion: per sample, the
// independent pose; for a planar task z / tilt stay on the start's plane.
void CheckObjectMotion(const Task& t, const PlanResult& r, const Eigen::Isometry3d& goal,
                       bool planar) {
  ASSERT_TRUE(r.timed.has_value());
  const Eigen::MatrixXd& S = r.timed->samples;
  ASSERT_GE(S.cols(), 2);
  double max_dz = 0.0, max_tilt = 0.0;
  for (int c = 0; c < S.cols(); ++c) {
    const Eigen::Isometry3d X = IndependentObjectPose(t, S.col(c));
    max_dz = std::max(max_dz, std::abs(X.translation().z() - t.X_WO.translation().z()));
    max_tilt = std::max(max_tilt, std::acos(std::clamp(X.linear().col(2).z(), -1.0, 1.0)));
  }
  const Eigen::Isometry3d X0 = IndependentObjectPose(t, S.col(0));
  const Eigen::Isometry3d XT = IndependentObjectPose(t, S.col(S.cols() - 1));
  std::cout << "  samples " << S.cols() << ", duration " << r.timed->duration << " s, max |dz| "
            << max_dz << " m, max tilt " << max_tilt << " rad, start ("
            << X0.translation().transpose() << ", yaw " << Yaw(X0) << "), end ("
            << XT.translation().transpose() << ", yaw " << Yaw(XT) << ")\n";
  if (planar) {
    EXPECT_LE(max_dz, 1e-3);
    EXPECT_LE(max_tilt, 0.01);
  }
  // Start at the build placement, end at the goal (IK strict: 1 mm / 0.01 rad).
  EXPECT_LE((X0.translation() - t.X_WO.translation()).norm(), 1e-3);
  EXPECT_LE(so3::Log(t.X_WO.linear().transpose() * X0.linear()).norm(), 0.01);
  EXPECT_LE((XT.translation() - goal.translation()).norm(), 1e-3);
  EXPECT_LE(so3::Log(goal.linear().transpose() * XT.linear()).norm(), 0.01);
  EXPECT_LE(r.goal_pose_position_error, 1e-3);
  EXPECT_LE(r.goal_pose_rotation_error, 0.01);
}

PlanResult PlanOnce(const Task& t, const PlanItem& item,
                    PlanOptions o = test_util::FastPlanOptions()) {
  auto rs = PlanTasks(*t.context, {&item, 1}, o);
  EXPECT_TRUE(rs.ok()) << rs.status();
  return rs.ok() ? (*rs)[0] : PlanResult{};
}

void Report(const char* what, const PlanResult& r) {
  std::cout << what << ": " << PlanStatusName(r.status) << " (" << r.message << ") total "
            << r.timings.total_s << " s (IK " << r.timings.ik_s << ", trajopt "
            << r.timings.trajopt_s << ", validate " << r.timings.validate_s << "), starts "
            << r.num_starts << ", goals " << r.num_goals << ", pairs " << r.pairs_tried << "\n";
}

// ---------------------------------------------------------------------------

TEST(ChainConstraintConfig, ProjectObjectsDeclareTheirConstraint) {
  ASSERT_OK_AND_ASSIGN(const ObjectDescription chair,
                       LoadObjectConfig(ProjectFile("configs/objects/chair.yaml")));
  EXPECT_EQ(chair.constraint, ChainConstraint::kPlanar);
  EXPECT_TRUE(chair.task_joints.empty());
  ASSERT_OK_AND_ASSIGN(const ObjectDescription box,
                       LoadObjectConfig(ProjectFile("configs/objects/box.yaml")));
  EXPECT_EQ(box.constraint, ChainConstraint::kFree);
  ASSERT_OK_AND_ASSIGN(const ObjectDescription door,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  EXPECT_EQ(door.constraint, ChainConstraint::kFixed);  // default with a fixed_link
  const std::string dir = ProjectFile("configs/objects");
  EXPECT_THAT(ParseObjectConfig("urdf: box.urdf\nconstraint: sliding\n", dir, "bad.yaml").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("constraint 'sliding' is not one of")));
  ASSERT_OK_AND_ASSIGN(const ObjectDescription rigid,
                       ParseObjectConfig("urdf: box.urdf\n", dir, "rigid.yaml"));
  EXPECT_EQ(rigid.constraint, ChainConstraint::kFree);  // default without a fixed_link
}

TEST(ObjectPoseGoal, MoveBaseWithObjectCarriesTheObjectExactly) {
  // A planar displacement of the base moves the held chair by the same
  // world motion: FK of the moved state puts it at the target.
  const Task& t = Chair();
  const Vkc& vkc = *t.context->vkc;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(vkc.num_dofs());
  x[0] = 0.2;
  x[1] = -0.1;
  x[2] = 0.4;
  x[4] = -0.5;
  x[6] = -2.0;
  const Eigen::Isometry3d from = ObjectPoseAt(vkc, x);
  const Eigen::Isometry3d to = PlanarPose(0.7, 0.3, 0.0, 0.5) * from;  // a world motion
  const Eigen::VectorXd y = MoveBaseWithObject(vkc, x, from, to);
  const Eigen::Isometry3d got = IndependentObjectPose(t, y);
  EXPECT_LT((got.translation() - to.translation()).norm(), 1e-9);
  EXPECT_LT(so3::Log(to.linear().transpose() * got.linear()).norm(), 1e-9);
  EXPECT_EQ(y.tail(vkc.num_dofs() - 3), x.tail(vkc.num_dofs() - 3));
}

TEST(ObjectPoseGoal, MovingObjectSpheresAreWorldSpheres) {
  // Planar / free: every object link's spheres are checked against the world
  // (the chair's legs, seat, backrest and handle).
  for (const Task* t : {&Chair(), &Box()}) {
    const Vkc& vkc = *t->context->vkc;
    std::set<int> world_links;
    for (const int k : t->context->world_spheres) world_links.insert(t->context->spheres->link[k]);
    for (const VkcObjectLink& l : vkc.object_links)
      EXPECT_TRUE(world_links.contains(l.link)) << l.name;
    EXPECT_TRUE(t->context->validation->world_excluded_links.empty());
    // Robot–object pairs away from the grasp stay checked: the base and the
    // object's root (chair legs, box body), in the planner's sphere pairs and
    // in the validator's mask.
    const int base = vkc.model.LinkIndex(Robot().base_link);
    const int root = vkc.object_links[vkc.ObjectLinkIndex(t->object.tree.root_link)].link;
    ASSERT_GE(base, 0);
    EXPECT_FALSE(t->context->validation->self_mask.ignored(base, root));
    const collision::SelfCollisionModel& self = *t->context->self;
    const collision::SphereModel& sp = *t->context->spheres;
    bool paired = false;
    for (int p = 0; p < self.num_pairs() && !paired; ++p) {
      const int a = sp.link[self.pair_a[p]], b = sp.link[self.pair_b[p]];
      paired = (a == base && b == root) || (a == root && b == base);
    }
    EXPECT_TRUE(paired);
    std::cout << t->object.name << ": " << t->context->world_spheres.size() << " world spheres, "
              << self.num_pairs() << " self pairs\n";
  }
}

TEST(ObjectPoseGoal, ChairPushedAcrossTheFloor) {
  const Task& t = Chair();
  PlanItem item;
  const Eigen::Isometry3d goal = PlanarPose(1.5, 0.0, 0.0, 0.3);
  item.goal_object_pose = goal;
  const PlanResult r = PlanOnce(t, item);
  Report("chair push 0.5 m, yaw 0.3", r);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message << " / " << r.validation.message;
  EXPECT_TRUE(r.validation.valid);
  EXPECT_TRUE(r.validation.world_collision_checked);
  EXPECT_TRUE(r.validation.self_collision_checked);
  CheckObjectMotion(t, r, goal, /*planar=*/true);
}

TEST(ObjectPoseGoal, BoxCarriedToAnotherTable) {
  const Task& t = Box();
  PlanItem item;
  const Eigen::Isometry3d goal = PlanarPose(1.05, 0.5, kTableTop + kRelease, 0.0);
  item.goal_object_pose = goal;
  const PlanResult r = PlanOnce(t, item);
  Report("box carry 1 m", r);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message << " / " << r.validation.message;
  EXPECT_TRUE(r.validation.valid);
  EXPECT_TRUE(r.validation.world_collision_checked);
  CheckObjectMotion(t, r, goal, /*planar=*/false);
  // Control: the straight joint-space line between the plan's start and goal
  // carries the box through the divider, and the validator sees it.
  const int T = 32;
  Eigen::MatrixXd line(r.waypoints.rows(), T);
  for (int c = 0; c < T; ++c) {
    const double s = static_cast<double>(c) / (T - 1);
    line.col(c) = (1 - s) * r.waypoints.col(0) + s * r.waypoints.col(r.waypoints.cols() - 1);
  }
  validate::ValidationOptions vo = validate::ValidationOptions::Strict();
  vo.check_limits = false;
  const validate::ValidationReport v =
      validate::ValidateTrajectory(*t.context->validation, line, 1.0, vo);
  EXPECT_EQ(v.kind, validate::ViolationKind::kWorldCollision) << v.message;
  EXPECT_THAT(v.links, ::testing::Contains("divider")) << v.message;
  EXPECT_THAT(v.links, ::testing::Contains(::testing::AnyOf("box", "box_handle"))) << v.message;
}

TEST(ObjectPoseGoal, PoseGoalOnAFixedVkcIsInvalid) {
  ASSERT_OK_AND_ASSIGN(const ObjectDescription door,
                       LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_OK_AND_ASSIGN(
      const VkcTask task,
      MakeVkcTask(Robot(), door, door.grasps[0], {.X_W_root = PlanarPose(1.1, 0.0, 0.9, M_PI)}));
  ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildVkc(MakeVkcRobot(Robot()), door.tree, task));
  ASSERT_EQ(vkc.constraint, ChainConstraint::kFixed);
  EXPECT_THAT(CheckObjectPoseGoal(vkc, task.X_WO, "goal_object_pose"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("constraint fixed")));
  PlanningContextOptions co;
  co.always_colliding_samples = 20;
  co.validation.always_colliding_samples = 20;
  ASSERT_OK_AND_ASSIGN(auto ctx, BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)),
                                                      Robot(), nullptr, "", co));
  PlanItem item;
  item.goal_object_pose = PlanarPose(1.3, 0.0, 0.9, M_PI);
  auto rs = PlanTasks(*ctx, {&item, 1}, test_util::FastPlanOptions());
  ASSERT_OK(rs.status());
  EXPECT_EQ((*rs)[0].status, PlanStatus::kInvalidInput);
  EXPECT_THAT((*rs)[0].message, HasSubstr("goal_object_pose needs a VKC whose object moves"));
}

TEST(ObjectPoseGoal, PlanarTargetOffThePlaneIsInvalid) {
  const Task& t = Chair();
  PlanItem item;
  item.goal_object_pose = PlanarPose(1.5, 0.0, 0.05, 0.3);  // 5 cm up
  PlanResult r = PlanOnce(t, item);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("leaves the planar constraint's plane: height off by 0.05 m"));
  Eigen::Isometry3d tilted = PlanarPose(1.5, 0.0, 0.0, 0.3);
  tilted.linear() =
      tilted.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix();
  item.goal_object_pose = tilted;
  r = PlanOnce(t, item);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_THAT(r.message, HasSubstr("tilt 0.05 rad"));
  // Within tolerance (0.5 mm high) is accepted: projected onto the plane.
  EXPECT_OK(
      CheckObjectPoseGoal(*t.context->vkc, PlanarPose(1.5, 0.0, 5e-4, 0.3), "goal_object_pose"));
  const Eigen::Isometry3d p = ProjectOntoPlane(*t.context->vkc, PlanarPose(1.5, 0.2, 5e-4, 0.3));
  EXPECT_TRUE(p.isApprox(PlanarPose(1.5, 0.2, 0.0, 0.3), 1e-12));
}

TEST(ObjectPoseGoal, UnreachableTargetFailsWithinItsBudget) {
  // 10 m away: the base is limited to |x| ≤ 5 m.
  const Task& t = Chair();
  PlanItem item;
  item.goal_object_pose = PlanarPose(10.0, 0.0, 0.0, 0.0);
  PlanOptions o = test_util::FastPlanOptions();
  o.time_budget_s = 10.0;
  const PlanResult r = PlanOnce(t, item, o);
  Report("chair 10 m away", r);
  EXPECT_THAT(r.status, ::testing::AnyOf(PlanStatus::kIkFail, PlanStatus::kTimedOut));
  EXPECT_FALSE(r.timed.has_value());
}

// Success and plan time over 8 random seeds per task (deterministic per
// seed); each success is re-checked independently as above.
TEST(ObjectPoseGoal, SucceedsOverSeeds) {
  struct Case {
    const char* name;
    const Task* task;
    Eigen::Isometry3d goal;
    bool planar;
  };
  const Case cases[] = {
      {"chair push", &Chair(), PlanarPose(1.5, 0.0, 0.0, 0.3), true},
      {"box carry", &Box(), PlanarPose(1.05, 0.5, kTableTop + kRelease, 0.0), false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    int ok = 0;
    std::vector<double> times;
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      PlanItem item;
      item.goal_object_pose = c.goal;
      PlanOptions o = test_util::FastPlanOptions();
      o.random_seed = seed;
      const PlanResult r = PlanOnce(*c.task, item, o);
      times.push_back(r.timings.total_s);
      if (r.status != PlanStatus::kSuccess) {
        Report(c.name, r);
        continue;
      }
      ++ok;
      CheckObjectMotion(*c.task, r, c.goal, c.planar);
    }
    std::sort(times.begin(), times.end());
    std::cout << c.name << ": " << ok << "/8 succeeded, plan time median "
              << 0.5 * (times[3] + times[4]) << " s, max " << times.back() << " s\n";
    EXPECT_GE(ok, 7);
  }
}

}  // namespace
}  // namespace automoma::tasks
