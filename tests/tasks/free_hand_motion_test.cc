// Free-hand motion (engine/tasks/free_hand_motion.h): PlanApproach with
// summit_franka to the project's wall-cabinet handle (front_center grasp,
// door closed), in free space (cabinet 1.1 m in front of the origin at
// 0.9 m, facing it) and in configs/scenes/kitchen_basic.yaml. The grasp
// configuration is the robot part of a collision-free VKC IK solution
// (SolveCollisionFreeIk on the task VKC's planning context); the start is
// the robot's retract pose with the base 1.5 m back from the grasp base.
//
// Independent checks of a success: the final TCP pose by FK of the
// free-hand model against the grasp pose computed from the ORIGINAL object
// tree (TreeFk of the handle · the grasp's X_HG, no VKC involved),
// the approach piece's TCP positions collinear along the grasp's z and its
// orientation constant (FK), the move piece re-validated strictly and the
// approach under the touch rule, the whole spliced trajectory within the
// position/velocity/acceleration limits, and a negative control (the grasp
// configuration pushed into the cabinet collides in the free-hand world).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/planner.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/tasks/tasks_test_util.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::ProjectFile;

// One approach problem: the task VKC (for IK only), the free-hand world.
struct ApproachSetup {
  std::shared_ptr<const RobotDescription> robot;
  std::shared_ptr<const ObjectDescription> object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::shared_ptr<const PlanningContext> task;  // VKC with the front_center grasp
  std::shared_ptr<const Vkc> hand;
  FreeHandContext free_hand;
  Eigen::Isometry3d X_WE_grasp;  // from the original object tree
  Eigen::VectorXd grasp, start;  // free-hand states
};

const SceneDescription& Kitchen() {
  static const SceneDescription* s = [] {
    auto scene = LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml"));
    EXPECT_TRUE(scene.ok()) << scene.status();
    return new SceneDescription(scene.ok() ? *std::move(scene) : SceneDescription{});
  }();
  return *s;
}

absl::StatusOr<ApproachSetup> MakeSetup(bool kitchen) {
  ApproachSetup s;
  AUTOMOMA_ASSIGN_OR_RETURN(RobotDescription robot,
                            LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml")));
  s.robot = std::make_shared<const RobotDescription>(std::move(robot));
  AUTOMOMA_ASSIGN_OR_RETURN(ObjectDescription object,
                            LoadObjectConfig(ProjectFile("configs/objects/wall_cabinet.yaml")));
  s.object = std::make_shared<const ObjectDescription>(std::move(object));
  const SceneDescription* scene = kitchen ? &Kitchen() : nullptr;
  if (kitchen) {
    const SceneElement* e = scene->FindElement("wall_cabinet");
    if (e == nullptr) return absl::NotFoundError("wall_cabinet");
    s.X_WO = e->X_WE;
  } else {
    s.X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.X_WO.translation() = Eigen::Vector3d(1.1, 0.0, 0.9);
  }
  const Grasp* grasp = nullptr;
  for (const Grasp& g : s.object->grasps) {
    if (g.name == "front_center") grasp = &g;
  }
  if (grasp == nullptr) return absl::NotFoundError("front_center");
  // The grasp pose from the original tree (door closed).
  const auto X_links =
      ::automoma::testing::TreeFk(s.object->tree, s.X_WO, s.object->default_joint_values);
  s.X_WE_grasp = X_links.at(grasp->link) * grasp->X_HG;

  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc,
                            BuildObjectVkc(*s.robot, *s.object, *grasp, {.X_W_root = s.X_WO}));
  AUTOMOMA_ASSIGN_OR_RETURN(
      s.task, BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), *s.robot, scene,
                                   kitchen ? "wall_cabinet" : ""));
  const Vkc& v = *s.task->vkc;

  // VKC IK at the closed door, seeded with the base 0.8 m in front of the
  // cabinet facing it and the arm at its retract pose.
  const Eigen::Vector3d front = s.X_WO.linear().col(0);  // out of the cabinet's front
  const Eigen::Vector3d p_base = s.X_WO.translation() + 0.8 * front;
  const double yaw = std::atan2(-front.y(), -front.x());
  AUTOMOMA_ASSIGN_OR_RETURN(Eigen::VectorXd seed,
                            RobotVectorToVkc(v, s.robot->model, s.robot->retract_config, 0.0));
  seed[0] = p_base.x();
  seed[1] = p_base.y();
  seed[2] = yaw;
  AUTOMOMA_ASSIGN_OR_RETURN(IkGoal goal, MakeVkcGoal(v, s.object->default_joint_values));
  goal.seeds = seed;
  IkOptions io;
  io.tolerance = IkTolerance::Strict();
  io.num_seeds = 32;
  io.joint_weights = s.task->dof.joint_weights;
  io.random_seed = 7;
  AUTOMOMA_ASSIGN_OR_RETURN(std::vector<IkResult> ik,
                            SolveCollisionFreeIk(v.model, &v, IkCollisionModelFromPlanning(*s.task),
                                                 std::span(&goal, 1), io));
  if (ik[0].solutions.empty())
    return absl::InternalError("no collision-free grasp IK: " + ik[0].message);
  const int nr = v.num_dofs() - v.num_object_dofs;
  s.grasp = ik[0].solutions[0].q.head(nr);

  s.hand = nullptr;
  AUTOMOMA_ASSIGN_OR_RETURN(s.hand, BuildFreeHandVkc(*s.robot, v.X_W_robot_root));
  if (s.hand->num_dofs() != nr)
    return absl::InternalError("free-hand DoFs differ from the task VKC's robot part");
  FreeHandWorld w;
  w.object = s.object;
  w.X_WO = s.X_WO;
  w.scene = scene;
  w.object_element = kitchen ? "wall_cabinet" : "";
  AUTOMOMA_ASSIGN_OR_RETURN(s.free_hand, BuildFreeHandContext(s.hand, *s.robot, w));

  // Start: retract arm, the base 1.5 m further back along the cabinet's
  // front normal, facing the cabinet.
  AUTOMOMA_ASSIGN_OR_RETURN(
      s.start, RobotVectorToVkc(*s.hand, s.robot->model, s.robot->retract_config, 0.0));
  s.start[0] = s.grasp[0] + 1.5 * front.x();
  s.start[1] = s.grasp[1] + 1.5 * front.y();
  s.start[2] = yaw;
  return s;
}

const ApproachSetup& Get(bool kitchen) {
  static const ApproachSetup* setups[2] = {nullptr, nullptr};
  const ApproachSetup*& s = setups[kitchen ? 1 : 0];
  if (s == nullptr) {
    auto made = MakeSetup(kitchen);
    EXPECT_TRUE(made.ok()) << made.status();
    s = new ApproachSetup(made.ok() ? *std::move(made) : ApproachSetup{});
  }
  return *s;
}

Eigen::Isometry3d Tcp(const Vkc& hand, const Eigen::VectorXd& r) {
  Data data(hand.model);
  ForwardKinematics(hand.model, data, r, hand.X_W_robot_root);
  return data.X_WL[hand.end_effector_link];
}

double Angle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

// The independent checks of the file comment on a successful approach.
void CheckApproach(const ApproachSetup& s, const ApproachResult& r, const ApproachOptions& ao) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  const Vkc& hand = *s.hand;
  const Eigen::MatrixXd& X = r.waypoints;
  ASSERT_EQ(X.rows(), hand.num_dofs());
  const int T = static_cast<int>(X.cols());
  ASSERT_GT(r.approach_begin, 0);
  ASSERT_LT(r.approach_begin, T - 1);
  ASSERT_GT(r.dt, 0.0);
  EXPECT_LT((X.col(0) - s.start).cwiseAbs().maxCoeff(), 1e-9);

  // Ends at the grasp: TCP by FK vs the grasp pose from the object tree.
  const Eigen::Isometry3d X_end = Tcp(hand, X.col(T - 1));
  const double end_p = (X_end.translation() - s.X_WE_grasp.translation()).norm();
  const double end_r = Angle(X_end.linear(), s.X_WE_grasp.linear());
  std::cout << "[ info ] final TCP vs grasp: " << end_p * 1e3 << " mm, " << end_r << " rad\n";
  EXPECT_LT(end_p, 1e-3);
  EXPECT_LT(end_r, 0.01);

  // The approach is a straight line along the grasp's +z, orientation held.
  const Eigen::Vector3d z = s.X_WE_grasp.linear().col(2);
  const Eigen::Vector3d p_end = X_end.translation();
  double off_line = 0.0, turn = 0.0, back = 0.0;
  for (int t = r.approach_begin; t < T; ++t) {
    const Eigen::Isometry3d X_t = Tcp(hand, X.col(t));
    const Eigen::Vector3d d = X_t.translation() - p_end;
    off_line = std::max(off_line, (d - d.dot(z) * z).norm());
    turn = std::max(turn, Angle(X_t.linear(), X_end.linear()));
    back = std::max(back, -d.dot(z));
    EXPECT_LE(d.dot(z), 1e-3) << "the TCP passes the grasp at " << t;
  }
  std::cout << "[ info ] approach: " << T - r.approach_begin << " samples, off the line "
            << off_line * 1e3 << " mm, orientation change " << turn << " rad, length " << back
            << " m\n";
  EXPECT_LT(off_line, 1e-3);
  EXPECT_LT(turn, 0.01);
  EXPECT_NEAR(back, ao.approach.distance, 1e-3);
  // The approach is monotone: the distance to the grasp along z never grows.
  double prev = std::numeric_limits<double>::infinity();
  for (int t = r.approach_begin; t < T; ++t) {
    const double ahead = -(Tcp(hand, X.col(t)).translation() - p_end).dot(z);
    EXPECT_LE(ahead, prev + 1e-4) << t;
    prev = ahead;
  }
  // The move starts far away: the TCP travels (the start is ~1.5 m back).
  EXPECT_GT((Tcp(hand, X.col(0)).translation() - p_end).norm(), 1.0);

  // Exact validation, re-run here on the spliced columns.
  const auto strict = validate::ValidationOptions::Strict();
  const Eigen::MatrixXd move = X.leftCols(r.approach_begin + 1);
  const Eigen::MatrixXd approach = X.rightCols(T - r.approach_begin);
  const auto rm =
      validate::ValidateTrajectory(*s.free_hand.context->validation, move, r.dt, strict);
  EXPECT_TRUE(rm.valid) << rm.message;
  EXPECT_TRUE(rm.world_collision_checked);
  EXPECT_TRUE(rm.self_collision_checked);
  const auto ra =
      ValidateFreeHandSamples(s.free_hand, approach, r.dt, PieceRule::kGripperMayTouch, strict);
  EXPECT_TRUE(ra.valid) << ra.message;
  const auto rs =
      validate::ValidateTrajectory(*s.free_hand.context->validation, approach, r.dt, strict);
  std::cout << "[ info ] approach under the strict rule: " << rs.message << " (touch-free reported "
            << r.approach_touch_free << ")\n";
  EXPECT_EQ(rs.valid, r.approach_touch_free);
  // Limits (position, velocity, acceleration) over the whole trajectory,
  // the splice included.
  const auto rl = validate::ValidateTrajectory(*s.free_hand.without_object, X, r.dt, strict);
  EXPECT_TRUE(rl.valid) << rl.message;

  // Negative control: the free-hand world holds the cabinet — the grasp
  // configuration with the base pushed 0.3 m toward the cabinet collides.
  Eigen::VectorXd pushed = s.grasp;
  const Eigen::Vector3d front = s.X_WO.linear().col(0);
  pushed[0] -= 0.3 * front.x();
  pushed[1] -= 0.3 * front.y();
  const auto rp = validate::ValidateTrajectory(*s.free_hand.context->validation,
                                               Eigen::MatrixXd(pushed), r.dt, strict);
  EXPECT_FALSE(rp.valid);
  EXPECT_EQ(rp.kind, validate::ViolationKind::kWorldCollision) << rp.message;
}

void Print(const char* label, const ApproachResult& r) {
  std::cout << "[ info ] " << label << ": " << PlanStatusName(r.status) << " " << r.message << "; "
            << r.waypoints.cols() << " samples at " << r.dt << " s (approach from "
            << r.approach_begin << "), IK " << r.ik_s << " s, trajopt " << r.trajopt_s
            << " s, validate " << r.validate_s << " s, total " << r.total_s << " s\n";
}

PlanOptions TestOptions() {
  PlanOptions o = test_util::FastPlanOptions();
  o.validation = validate::ValidationOptions::Strict();
  return o;
}

TEST(FreeHandMotionTest, ApproachesTheCabinetHandleInFreeSpace) {
  const ApproachSetup& s = Get(false);
  ASSERT_NE(s.hand, nullptr);
  const ApproachOptions ao;
  ASSERT_OK_AND_ASSIGN(ApproachResult r,
                       PlanApproach(s.free_hand, s.start, s.grasp, TestOptions(), ao));
  Print("free space", r);
  CheckApproach(s, r, ao);
}

TEST(FreeHandMotionTest, ApproachesTheCabinetHandleInTheKitchen) {
  const ApproachSetup& s = Get(true);
  ASSERT_NE(s.hand, nullptr);
  const ApproachOptions ao;
  ASSERT_OK_AND_ASSIGN(ApproachResult r,
                       PlanApproach(s.free_hand, s.start, s.grasp, TestOptions(), ao));
  Print("kitchen", r);
  CheckApproach(s, r, ao);
}

// From the side: the base 1.5 m away (1.0 m back, 1.1 m to the left of the
// grasp base), turned a quarter turn away: the move turns and drives past
// the dishwasher.
TEST(FreeHandMotionTest, ApproachesTheCabinetHandleFromTheSideInTheKitchen) {
  const ApproachSetup& s = Get(true);
  ASSERT_NE(s.hand, nullptr);
  ApproachSetup side = s;
  side.start[0] = s.grasp[0] - 1.0;
  side.start[1] = s.grasp[1] + 1.1;
  side.start[2] = M_PI / 2;
  std::cout << "[ info ] start base (" << side.start[0] << ", " << side.start[1]
            << "), grasp base (" << s.grasp[0] << ", " << s.grasp[1] << ", yaw " << s.grasp[2]
            << ")\n";
  const ApproachOptions ao;
  ASSERT_OK_AND_ASSIGN(ApproachResult r,
                       PlanApproach(side.free_hand, side.start, side.grasp, TestOptions(), ao));
  Print("kitchen, from the side", r);
  CheckApproach(side, r, ao);
}

// The straight line alone: K+1 columns, TCP along −z by d, orientation held.
TEST(FreeHandMotionTest, StraightRetreatFollowsTheTcpZ) {
  const ApproachSetup& s = Get(false);
  ASSERT_NE(s.hand, nullptr);
  StraightLineOptions lo;
  lo.distance = 0.1;
  lo.steps = 5;
  ASSERT_OK_AND_ASSIGN(StraightLine line,
                       StraightTcpRetreat(*s.hand, s.free_hand.context->dof, s.grasp, lo, 3));
  ASSERT_TRUE(line.ok) << line.message;
  ASSERT_EQ(line.path.cols(), 6);
  const Eigen::Isometry3d X0 = Tcp(*s.hand, s.grasp);
  for (int k = 0; k <= lo.steps; ++k) {
    const double s_k = lo.distance * 0.5 * (1.0 - std::cos(M_PI * k / lo.steps));
    const Eigen::Isometry3d X = Tcp(*s.hand, line.path.col(k));
    const Eigen::Vector3d expected = X0.translation() - s_k * X0.linear().col(2);
    EXPECT_LT((X.translation() - expected).norm(), 1e-3) << k;
    EXPECT_LT(Angle(X.linear(), X0.linear()), 0.01) << k;
  }
  // A branch-flip bound no step can meet fails without an error.
  lo.max_ik_step = 1e-6;
  ASSERT_OK_AND_ASSIGN(StraightLine flip,
                       StraightTcpRetreat(*s.hand, s.free_hand.context->dof, s.grasp, lo, 3));
  EXPECT_FALSE(flip.ok);
  EXPECT_THAT(flip.message, ::testing::HasSubstr("jumps"));
}

// The touch rule, exactly. Pushing the grasp configuration along the TCP's
// +z (the base slides toward the cabinet) first makes the GRIPPER touch the
// cabinet (strict rule fails on a gripper link vs the object, the touch
// rule passes), then the arm (both fail). A box of the scene around the
// fingers is not the object: the touch rule fails on it (rule (b)).
TEST(FreeHandMotionTest, TouchRuleLetsTheGripperTouchOnlyTheObject) {
  const ApproachSetup& s = Get(false);
  ASSERT_NE(s.hand, nullptr);
  const auto strict = validate::ValidationOptions::Strict();
  const Eigen::Vector3d z = s.X_WE_grasp.linear().col(2);
  const auto& G = s.free_hand.gripper_links;
  ASSERT_FALSE(G.empty());
  auto is_gripper = [&](const validate::ValidationReport& r) {
    for (const std::string& l : r.links) {
      if (std::find(G.begin(), G.end(), l) != G.end()) return true;
    }
    return false;
  };
  double gripper_only = -1.0, arm_too = -1.0;
  for (double d = 0.005; d <= 0.3 && arm_too < 0.0; d += 0.005) {
    Eigen::VectorXd x = s.grasp;
    x[0] += d * z.x();
    x[1] += d * z.y();
    const Eigen::MatrixXd X = x;
    const auto rs = ValidateFreeHandSamples(s.free_hand, X, 0.02, PieceRule::kStrict, strict);
    const auto rt =
        ValidateFreeHandSamples(s.free_hand, X, 0.02, PieceRule::kGripperMayTouch, strict);
    if (!rs.valid && gripper_only < 0.0) {
      std::cout << "[ info ] pushed " << d << " m: strict " << rs.message << "; touch rule "
                << rt.message << "\n";
      EXPECT_EQ(rs.kind, validate::ViolationKind::kWorldCollision);
      EXPECT_TRUE(is_gripper(rs)) << rs.message;
      EXPECT_THAT(rs.message, ::testing::HasSubstr("free_hand_object"));
      if (rt.valid) gripper_only = d;
    }
    if (!rt.valid) {
      std::cout << "[ info ] pushed " << d << " m: touch rule " << rt.message << "\n";
      EXPECT_EQ(rt.kind, validate::ViolationKind::kWorldCollision);
      EXPECT_FALSE(is_gripper(rt)) << rt.message;
      arm_too = d;
    }
  }
  EXPECT_GT(gripper_only, 0.0) << "no push where only the gripper touches";
  EXPECT_GT(arm_too, gripper_only);

  // A scene box around the fingers at the grasp: not the object.
  const Eigen::Vector3d p = s.X_WE_grasp.translation();
  const std::string yaml = absl::StrFormat(R"(name: finger_box
bounds: {min: [-1.5, -2.0, -0.1], max: [3.0, 2.0, 2.3]}
elements:
  - {name: finger_box, type: box, size: [0.08, 0.08, 0.08], xyz: [%.6f, %.6f, %.6f]}
)",
                                           p.x(), p.y(), p.z());
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       ParseScene(yaml, ProjectFile("configs/scenes"), "finger_box.yaml"));
  FreeHandWorld w;
  w.object = s.object;
  w.X_WO = s.X_WO;
  w.scene = &scene;
  ASSERT_OK_AND_ASSIGN(FreeHandContext boxed, BuildFreeHandContext(s.hand, *s.robot, w));
  const auto rb = ValidateFreeHandSamples(boxed, Eigen::MatrixXd(s.grasp), 0.02,
                                          PieceRule::kGripperMayTouch, strict);
  std::cout << "[ info ] finger box: " << rb.message << "\n";
  ASSERT_FALSE(rb.valid);
  EXPECT_EQ(rb.kind, validate::ViolationKind::kWorldCollision);
  EXPECT_THAT(rb.message, ::testing::HasSubstr("finger_box"));
  ASSERT_OK_AND_ASSIGN(ApproachResult r, PlanApproach(boxed, s.start, s.grasp, TestOptions()));
  EXPECT_EQ(r.status, PlanStatus::kGoalInCollision) << r.message;
}

// Rigid relocation end to end: the project's box (configs/objects/box.yaml,
// grasp "top") released 3 cm above table A, carried over a divider to table
// B (the scene of object_pose_goal_test), the robot starting at its retract
// pose ~1.5 m from the box. Checks: the schedule (−1 then the grasp), the
// TCP at the junction against the grasp pose from the box's own tree, the
// box's final pose by FK of the free-hand model (X_WF = X_WE · X_HG⁻¹
// · X_FH⁻¹, no VKC), each part re-validated (approach: move strict,
// straight approach under the touch rule; carry: strict on the carry VKC),
// and the limits over the whole spliced trajectory.
TEST(FreeHandMotionTest, RelocatesTheBoxFromTableToTable) {
  constexpr double kTableTop = 0.45, kRelease = 0.03;
  const std::string yaml = test_util::kTableRoomYaml;
  ASSERT_OK_AND_ASSIGN(const SceneDescription scene,
                       ParseScene(yaml, ProjectFile("configs/scenes"), "table_room.yaml"));
  const std::shared_ptr<const RobotDescription> robot = test_util::SummitFranka();
  ASSERT_NE(robot, nullptr);
  ASSERT_OK_AND_ASSIGN(ObjectDescription box_desc,
                       LoadObjectConfig(ProjectFile("configs/objects/box.yaml")));
  const auto box = std::make_shared<const ObjectDescription>(std::move(box_desc));
  const int g = 0;
  const Grasp& grasp = box->grasps.at(g);
  Eigen::Isometry3d X_WF0 = Eigen::Isometry3d::Identity(), X_WF1 = Eigen::Isometry3d::Identity();
  X_WF0.translation() = Eigen::Vector3d(1.05, -0.5, kTableTop + kRelease);
  X_WF1.translation() = Eigen::Vector3d(1.05, 0.5, kTableTop + kRelease);

  ASSERT_OK_AND_ASSIGN(Vkc vkc,
                       BuildObjectVkc(*robot, *box, grasp,
                                      {.X_W_root = X_WF0, .constraint = ChainConstraint::kFree}));
  ASSERT_OK_AND_ASSIGN(auto carry, BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)),
                                                        *robot, &scene, ""));
  ASSERT_OK_AND_ASSIGN(auto hand, BuildFreeHandVkc(*robot, carry->vkc->X_W_robot_root));
  FreeHandWorld w;
  w.object = box;
  w.X_WO = X_WF0;
  w.scene = &scene;
  ASSERT_OK_AND_ASSIGN(const FreeHandContext world, BuildFreeHandContext(hand, *robot, w));
  ASSERT_OK_AND_ASSIGN(Eigen::VectorXd start,
                       RobotVectorToVkc(*hand, robot->model, robot->retract_config, 0.0));
  start[0] = -0.45;
  start[1] = -0.5;
  start[2] = 0.0;

  ASSERT_OK_AND_ASSIGN(RelocationResult r,
                       PlanRelocation(*carry, g, world, start, X_WF1, TestOptions()));
  std::cout << "[ info ] relocation: " << PlanStatusName(r.plan.status) << " " << r.plan.message
            << "; " << r.plan.waypoints.cols() << " samples (carry from " << r.carry_begin
            << "), total " << r.plan.timings.total_s << " s (IK " << r.plan.timings.ik_s
            << ", trajopt " << r.plan.timings.trajopt_s << ", validate "
            << r.plan.timings.validate_s << ")\n";
  Print("relocation approach", r.approach);
  ASSERT_EQ(r.plan.status, PlanStatus::kSuccess) << r.plan.message;
  const Eigen::MatrixXd& X = r.plan.waypoints;
  const int T = static_cast<int>(X.cols());
  ASSERT_EQ(X.rows(), hand->num_dofs());
  ASSERT_GT(r.carry_begin, r.approach.approach_begin);
  ASSERT_LT(r.carry_begin, T - 1);
  EXPECT_LT((X.col(0) - start).cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(static_cast<int>(r.plan.grasp_schedule.size()), T);
  for (int t = 0; t < T; ++t) EXPECT_EQ(r.plan.grasp_schedule[t], t < r.carry_begin ? -1 : g) << t;

  // The hand closes at the grasp: the TCP vs the box tree's handle · grasp.
  const auto X_F = ::automoma::testing::TreeFk(box->tree, Eigen::Isometry3d::Identity(),
                                               box->default_joint_values);
  const Eigen::Isometry3d X_FH = X_F.at(grasp.link);
  const Eigen::Isometry3d X_WE_grasp = X_WF0 * X_FH * grasp.X_HG;
  const Eigen::Isometry3d X_junction = Tcp(*hand, X.col(r.carry_begin));
  EXPECT_LT((X_junction.translation() - X_WE_grasp.translation()).norm(), 1e-3);
  EXPECT_LT(Angle(X_junction.linear(), X_WE_grasp.linear()), 0.01);
  // The box ends at its target (held: X_WF = X_WE · X_HG⁻¹ · X_FH⁻¹).
  const Eigen::Isometry3d X_WF_end =
      Tcp(*hand, X.col(T - 1)) * grasp.X_HG.inverse() * X_FH.inverse();
  const double end_p = (X_WF_end.translation() - X_WF1.translation()).norm();
  const double end_r = Angle(X_WF_end.linear(), X_WF1.linear());
  std::cout << "[ info ] box final pose vs target: " << end_p * 1e3 << " mm, " << end_r << " rad\n";
  EXPECT_LT(end_p, 1e-3);
  EXPECT_LT(end_r, 0.01);
  // The box moved: it was carried ~1 m.
  const Eigen::Isometry3d X_WF_mid =
      Tcp(*hand, X.col((r.carry_begin + T) / 2)) * grasp.X_HG.inverse() * X_FH.inverse();
  EXPECT_GT(X_WF_mid.translation().z(), kTableTop + kRelease - 1e-3);

  // Each part re-validated; limits over the whole.
  const auto strict = validate::ValidationOptions::Strict();
  const int ab = r.approach.approach_begin;
  const auto rm = validate::ValidateTrajectory(*world.context->validation, X.leftCols(ab + 1),
                                               r.plan.dt, strict);
  EXPECT_TRUE(rm.valid) << rm.message;
  const auto ra = ValidateFreeHandSamples(world, X.middleCols(ab, r.carry_begin - ab + 1),
                                          r.plan.dt, PieceRule::kGripperMayTouch, strict);
  EXPECT_TRUE(ra.valid) << ra.message;
  const auto rc = validate::ValidateTrajectory(*carry->validation, X.rightCols(T - r.carry_begin),
                                               r.plan.dt, strict);
  EXPECT_TRUE(rc.valid) << rc.message;
  EXPECT_TRUE(rc.world_collision_checked);
  validate::ValidationOptions limits_only = strict;
  limits_only.check_collision = false;
  const auto rl = validate::ValidateTrajectory(*carry->validation, X, r.plan.dt, limits_only);
  EXPECT_TRUE(rl.valid) << rl.message;
  // Control: the box is in the free-hand world — the approach's end state
  // with the base 0.25 m toward the box collides there.
  Eigen::VectorXd pushed = X.col(r.carry_begin);
  const Eigen::Vector2d toward =
      (X_WF0.translation().head<2>() - Eigen::Vector2d(pushed[0], pushed[1])).normalized();
  pushed[0] += 0.25 * toward.x();
  pushed[1] += 0.25 * toward.y();
  const auto rp = validate::ValidateTrajectory(*world.context->validation, Eigen::MatrixXd(pushed),
                                               r.plan.dt, strict);
  EXPECT_FALSE(rp.valid);

  // The approach fails (start inside table A): the relocation fails with
  // its status, no trajectory, no schedule.
  Eigen::VectorXd bad_start = start;
  bad_start[0] = 1.05;
  bad_start[1] = -0.5;
  ASSERT_OK_AND_ASSIGN(RelocationResult bad,
                       PlanRelocation(*carry, g, world, bad_start, X_WF1, TestOptions()));
  EXPECT_EQ(bad.plan.status, PlanStatus::kStartInCollision) << bad.plan.message;
  EXPECT_EQ(bad.plan.waypoints.cols(), 0);
  EXPECT_TRUE(bad.plan.grasp_schedule.empty());
  EXPECT_EQ(bad.carry.status, PlanStatus::kSuccess);

  // A carry VKC that is not rigid/kFree is rejected.
  const ApproachSetup& s = Get(false);
  ASSERT_NE(s.task, nullptr);
  EXPECT_THAT(PlanRelocation(*s.task, 0, world, start, X_WF1, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

// Bad inputs: failure statuses (no trajectory), or InvalidArgument.
TEST(FreeHandMotionTest, FailsOnCollidingOrUnreachableInputs) {
  const ApproachSetup& s = Get(false);
  ASSERT_NE(s.hand, nullptr);
  const Eigen::Vector3d front = s.X_WO.linear().col(0);
  // Start in collision: the grasp configuration with the base 0.4 m into the cabinet.
  Eigen::VectorXd inside = s.grasp;
  inside[0] -= 0.4 * front.x();
  inside[1] -= 0.4 * front.y();
  ASSERT_OK_AND_ASSIGN(ApproachResult a, PlanApproach(s.free_hand, inside, s.grasp, TestOptions()));
  Print("start in collision", a);
  EXPECT_EQ(a.status, PlanStatus::kStartInCollision);
  EXPECT_EQ(a.waypoints.cols(), 0);
  EXPECT_EQ(a.move_validation.kind, validate::ViolationKind::kWorldCollision);
  // Grasp colliding: the arm, not only the gripper, in the cabinet.
  ASSERT_OK_AND_ASSIGN(ApproachResult b, PlanApproach(s.free_hand, s.start, inside, TestOptions()));
  Print("grasp in collision", b);
  EXPECT_EQ(b.status, PlanStatus::kGoalInCollision);
  EXPECT_EQ(b.waypoints.cols(), 0);
  // Grasp unreachable: an arm joint beyond its limit.
  Eigen::VectorXd beyond = s.grasp;
  beyond[3] = s.hand->model.upper[3] + 0.5;
  ASSERT_OK_AND_ASSIGN(ApproachResult c, PlanApproach(s.free_hand, s.start, beyond, TestOptions()));
  EXPECT_EQ(c.status, PlanStatus::kInvalidInput) << c.message;
  // Pre-grasp unreachable: the straight line cannot be followed within the step bound.
  ApproachOptions stiff;
  stiff.approach.max_ik_step = 1e-6;
  ASSERT_OK_AND_ASSIGN(ApproachResult d,
                       PlanApproach(s.free_hand, s.start, s.grasp, TestOptions(), stiff));
  EXPECT_EQ(d.status, PlanStatus::kIkFail) << d.message;
  // Malformed calls.
  EXPECT_THAT(PlanApproach(s.free_hand, s.start.head(3), s.grasp, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  ApproachOptions bad;
  bad.move_waypoints = 2;
  EXPECT_THAT(PlanApproach(s.free_hand, s.start, s.grasp, TestOptions(), bad).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_THAT(PlanApproach(FreeHandContext{}, s.start, s.grasp, TestOptions()).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  FreeHandWorld no_object;
  EXPECT_THAT(BuildFreeHandContext(s.hand, *s.robot, no_object).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

}  // namespace
}  // namespace automoma::tasks
