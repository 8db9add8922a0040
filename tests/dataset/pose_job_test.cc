// Object-pose tasks in dataset jobs (job.h "Object-pose tasks"):
// summit_franka pushes the chair of configs/scenes/push_and_carry.yaml (a
// planar VKC, goal_offset in the chair's own frame) and carries its box from
// table to table (a free VKC, goal_pose in W) through the production planner.
// What is stored is checked independently of the pipeline:
//  - the object's pose at every stored sample recomputed from the ROBOT model
//    alone (FK of summit_franka to its TCP, then the grasp and the handle
//    joint origin of the object URDF: X_WF = X_WE · X_HE⁻¹ · X_FH⁻¹, no VKC):
//    it starts at the placement, ends at the target within the job's
//    thresholds, and (chair) stays on the floor plane;
//  - the stored trajectory validated again by engine/validate with a VKC and
//    context built here from the object config (its declared constraint);
//  - the files read with h5py (check_episode_file.py, check_dataset.py);
//  - controls: the pipeline's re-check rejects a trajectory cut before the
//    goal (the planner's verdict alone is not enough).
// Bad job files (pose task on a fixed object, two goal keys, a planar target
// off the plane, a joint goal on an object without joints) fail before any
// work with the file, line and reason.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "engine/dataset/episode_file.h"
#include "engine/dataset/task_planner.h"
#include "engine/kinematics/model.h"
#include "engine/tasks/object_pose_goal.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/common/vkc_tasks.h"
#include "tests/dataset/dataset_test_util.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::FastTaskPlannerOptions;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::RunJobWithTaskPlanner;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

absl::StatusOr<JobConfig> Parse(const std::string& text) {
  return ParseJob(text, ProjectFile("configs"), "job.yaml");
}

const RobotDescription& Robot() {
  static const RobotDescription* r = [] {
    auto robot = LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml"));
    EXPECT_TRUE(robot.ok()) << robot.status();
    return new RobotDescription(*std::move(robot));
  }();
  return *r;
}

// ---------------------------------------------------------------------------
// Parsing and validation (no planning).

constexpr char kHeader[] = R"(name: pose_job
robot: robots/summit_franka.yaml
scenes: [scenes/push_and_carry.yaml]
objects:
)";

std::string JobWith(const std::string& objects, const std::string& out) {
  return absl::StrCat(kHeader, objects, "seed: 1\noutput: {dir: ", out, "}\n");
}

TEST(PoseJobParse, ReadsGoalOffsetAndGoalPose) {
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobWith(R"(  - element: chair
    tasks:
      - name: push_forward
        goal_offset: {xyz: [0.5, 0.0, 0.0], yaw: 0.3}
  - element: box
    tasks:
      - name: to_b
        goal_pose: {xyz: [1.05, 0.5, 0.48], rpy: [0.1, 0.2, 0.3]}
)",
                                                          "/nonexistent")));
  ASSERT_EQ(job.objects.size(), 2u);
  const JobTask& push = job.objects[0].tasks[0];
  EXPECT_EQ(push.kind, JobTaskKind::kPoseOffset);
  EXPECT_EQ(push.line, 7);  // the "- name:" line
  EXPECT_EQ(push.goal_pose.xyz, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(push.goal_pose.rpy, Eigen::Vector3d(0, 0, 0.3));
  EXPECT_TRUE(push.goal.empty());
  const JobTask& carry = job.objects[1].tasks[0];
  EXPECT_EQ(carry.kind, JobTaskKind::kPose);
  // R = Rz(y) Ry(p) Rx(r), checked against the elementary matrices.
  const double r = 0.1, p = 0.2, y = 0.3;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  const Eigen::Isometry3d X = carry.goal_pose.ToIsometry();
  EXPECT_LT((X.linear() - Rz * Ry * Rx).norm(), 1e-12);
  EXPECT_EQ(X.translation(), Eigen::Vector3d(1.05, 0.5, 0.48));
}

TEST(PoseJobParse, ExactlyOneGoalKeyWithLine) {
  EXPECT_THAT(Parse(JobWith(R"(  - element: chair
    tasks:
      - name: both
        goal: {door_joint: 1.0}
        goal_offset: {xyz: [0.5, 0, 0]}
)",
                            "/nonexistent"))
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:9:"),
                             HasSubstr("task 'both' has both 'goal' and 'goal_offset'"),
                             HasSubstr("exactly one of goal / goal_offset / goal_pose"))));
  EXPECT_THAT(
      Parse(JobWith(R"(  - element: chair
    tasks:
      - name: two_poses
        goal_pose: {xyz: [1.5, 1.7, 0]}
        goal_offset: {xyz: [0.5, 0, 0]}
)",
                    "/nonexistent"))
          .status(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               AllOf(HasSubstr("job.yaml:9:"), HasSubstr("'goal_pose' and 'goal_offset'"))));
  EXPECT_THAT(Parse(JobWith(R"(  - element: chair
    tasks:
      - name: none
)",
                            "/nonexistent"))
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:7:"),
                             HasSubstr("needs one of 'goal' (joint values), 'goal_offset'"))));
  EXPECT_THAT(Parse(JobWith(R"(  - element: chair
    tasks:
      - name: typo
        goal_offset: {xyz: [0.5, 0, 0], yaw: 0.1, rpy: [0, 0, 0.1]}
)",
                            "/nonexistent"))
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:8:"), HasSubstr("both 'rpy' and 'yaw'"))));
  EXPECT_THAT(Parse(JobWith(R"(  - element: chair
    tasks:
      - name: short
        goal_offset: {xyz: [0.5, 0]}
)",
                            "/nonexistent"))
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("'goal_offset.xyz' must be a list of 3 numbers")));
}

TEST(PoseJobParse, PoseTargetEntersTheJobHash) {
  auto hash = [](const std::string& offset) {
    auto job = Parse(JobWith(
        absl::StrCat("  - element: chair\n    tasks:\n      - {name: push, goal_offset: ", offset,
                     "}\n"),
        "/nonexistent"));
    EXPECT_TRUE(job.ok()) << job.status();
    return job.ok() ? JobHash(*job) : std::string();
  };
  const std::string a = hash("{xyz: [0.5, 0, 0], yaw: 0.3}");
  EXPECT_EQ(
      a, hash("{xyz: [0.5, 0.0, 0.0], rpy: [0, 0, 0.3]}"));  // the same pose, written differently
  EXPECT_NE(a, hash("{xyz: [0.5, 0, 0], yaw: 0.31}"));
  EXPECT_NE(a, hash("{xyz: [0.6, 0, 0], yaw: 0.3}"));
  // goal_offset and goal_pose with the same numbers are different tasks.
  auto job =
      Parse(JobWith("  - element: chair\n    tasks:\n      - {name: push, goal_pose: {xyz: [0.5, "
                    "0, 0], yaw: 0.3}}\n",
                    "/nonexistent"));
  ASSERT_OK(job.status());
  EXPECT_NE(a, JobHash(*job));
}

class PoseJobValidate : public ::testing::Test {
 protected:
  absl::Status Validate(const std::string& objects,
                        const std::string& scene = "scenes/push_and_carry.yaml") {
    std::string text = JobWith(objects, (dir_ / "out").string());
    text.replace(text.find("scenes/push_and_carry.yaml"),
                 std::string("scenes/push_and_carry.yaml").size(), scene);
    auto job = Parse(text);
    if (!job.ok()) return job.status();
    return ValidateJob(*job).status();
  }
  const ::automoma::testing::TempDir dir_{"automoma_pose_job_validate"};
};

TEST_F(PoseJobValidate, ResolvesTargetsPerScene) {
  ASSERT_OK_AND_ASSIGN(const JobConfig config, Parse(JobWith(R"(  - element: chair
    grasps: [back_center]
    tasks:
      - {name: push_forward, goal_offset: {xyz: [0.5, 0.0, 0.0], yaw: 0.3}}
  - element: box
    grasps: [top]
    tasks:
      - {name: to_b, goal_pose: {xyz: [1.05, 0.5, 0.48]}}
)",
                                                             (dir_ / "out").string())));
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(config));
  ASSERT_EQ(job.units.size(), 2u);
  EXPECT_EQ(job.units[0].id, "push_and_carry__chair__back_center__push_forward");
  // The chair stands at (1.0, 1.7, 0), yaw 0 (the scene file): the offset
  // (0.5 m along its x, yaw 0.3) lands at (1.5, 1.7, 0), yaw 0.3.
  ASSERT_TRUE(job.units[0].goal_object_pose && job.units[0].start_object_pose);
  const Eigen::Isometry3d& g = *job.units[0].goal_object_pose;
  EXPECT_LT((g.translation() - Eigen::Vector3d(1.5, 1.7, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(std::atan2(g.linear()(1, 0), g.linear()(0, 0)), 0.3, 1e-12);
  EXPECT_LT((job.units[0].start_object_pose->translation() - Eigen::Vector3d(1.0, 1.7, 0.0)).norm(),
            1e-12);
  EXPECT_LT(
      (job.units[1].goal_object_pose->translation() - Eigen::Vector3d(1.05, 0.5, 0.48)).norm(),
      1e-12);
  EXPECT_LT(
      (job.units[1].start_object_pose->translation() - Eigen::Vector3d(1.05, -0.5, 0.48)).norm(),
      1e-12);
}

TEST_F(PoseJobValidate, PoseTaskOnAFixedObjectFailsBeforeAnyWork) {
  EXPECT_THAT(
      Validate(R"(  - element: wall_cabinet
    tasks:
      - name: push_door
        goal_offset: {xyz: [0.5, 0, 0]}
)",
               "scenes/kitchen_basic.yaml"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               AllOf(HasSubstr("job.yaml:7: task 'push_door'"), HasSubstr("object 'wall_cabinet'"),
                     HasSubstr("has constraint fixed"))));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may be created before every check passed";
}

TEST_F(PoseJobValidate, PlanarTargetOffThePlaneFailsBeforeAnyWork) {
  EXPECT_THAT(Validate(R"(  - element: chair
    tasks:
      - name: lift
        goal_offset: {xyz: [0.5, 0, 0.05], yaw: 0.3}
)"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:7: task 'lift' in scene 'push_and_carry'"),
                             HasSubstr("leaves the plane of planar object 'chair'"),
                             HasSubstr("height off by 0.05 m"))));
  EXPECT_THAT(Validate(R"(  - element: chair
    tasks:
      - name: tilt
        goal_offset: {xyz: [0.5, 0, 0], rpy: [0.05, 0, 0]}
)"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:7:"), HasSubstr("tilt 0.05 rad"))));
  // Within the planner's tolerance (0.5 mm) is accepted; the same lift on
  // the FREE box is fine (it may leave any plane).
  EXPECT_OK(
      Validate("  - element: chair\n    tasks:\n      - {name: ok, goal_offset: {xyz: [0.5, 0, "
               "0.0005]}}\n"));
  EXPECT_OK(
      Validate("  - element: box\n    tasks:\n      - {name: up, goal_offset: {xyz: [0, 0, 0.05], "
               "yaw: 0.2}}\n"));
  fs::remove_all(dir_ / "out");
  EXPECT_THAT(Validate("  - element: box\n    tasks:\n      - {name: stay, goal_pose: {xyz: [1.05, "
                       "-0.5, 0.48]}}\n"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("the target equals the element's placement")));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// ValidateJob's plane check agrees with the planner's own
// (tasks::CheckObjectPoseGoal on the chair's planar VKC at its placement)
// across the tolerance boundaries.
TEST_F(PoseJobValidate, PlaneCheckAgreesWithThePlanner) {
  ASSERT_OK_AND_ASSIGN(const SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/push_and_carry.yaml")));
  const SceneElement& chair = *scene.FindElement("chair");
  const Grasp& grasp = chair.object->grasps[0];
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildObjectVkc(Robot(), *chair.object, grasp,
                                                     {.X_W_root = chair.X_WE,
                                                      .constraint = ChainConstraint::kPlanar}));
  int accepted = 0, refused = 0;
  for (const double dz : {0.0, 5e-4, 0.0015, 0.05}) {
    for (const double roll : {0.0, 0.005, 0.02}) {
      SCOPED_TRACE(absl::StrCat("dz ", dz, ", roll ", roll));
      JobPose offset;
      offset.xyz = Eigen::Vector3d(0.4, -0.1, dz);
      offset.rpy = Eigen::Vector3d(roll, 0.0, 0.2);
      const bool planner_ok =
          tasks::CheckObjectPoseGoal(vkc, chair.X_WE * offset.ToIsometry(), "goal").ok();
      const absl::Status job = Validate(absl::StrCat(
          "  - element: chair\n    tasks:\n      - {name: p, goal_offset: {xyz: [0.4, -0.1, ", dz,
          "], rpy: [", roll, ", 0, 0.2]}}\n"));
      EXPECT_EQ(job.ok(), planner_ok) << job;
      (planner_ok ? accepted : refused) += 1;
    }
  }
  EXPECT_EQ(accepted, 4);  // dz ≤ 1 mm and roll ≤ 0.01 rad
  EXPECT_EQ(refused, 8);
}

TEST_F(PoseJobValidate, JointGoalOnAnObjectWithoutJointsAndSwitchingAreRefused) {
  EXPECT_THAT(
      Validate("  - element: chair\n    tasks:\n      - {name: open, goal: {door_joint: 1.0}}\n"),
      StatusIs(
          absl::StatusCode::kInvalidArgument,
          AllOf(HasSubstr("job.yaml:7: task 'open'"),
                HasSubstr("object 'chair' (constraint planar)"), HasSubstr("has no task joints"))));
  EXPECT_THAT(Validate("  - element: box\n    tasks:\n      - {name: sw, goal_offset: {xyz: [0, 1, "
                       "0]}, grasp_switch: true}\n"),
              StatusIs(absl::StatusCode::kUnimplemented,
                       HasSubstr("grasp_switch is for joint-value goals")));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST(PoseJobConfig, ProjectJobValidates) {
  ASSERT_OK_AND_ASSIGN(JobConfig config, LoadJob(ProjectFile("configs/jobs/push_and_carry.yaml")));
  const ::automoma::testing::TempDir dir("automoma_pose_job_config");
  config.output_dir = dir.string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(config));
  ASSERT_EQ(job.units.size(), 2u);
  EXPECT_TRUE(job.units[0].goal_object_pose.has_value());
  EXPECT_TRUE(job.units[1].goal_object_pose.has_value());
}

// ---------------------------------------------------------------------------
// End to end with the production planner.

constexpr char kJob[] = R"(name: pose_job_test
robot: robots/summit_franka.yaml
scenes: [scenes/push_and_carry.yaml]
objects:
  - element: chair
    grasps: [back_center]
    tasks:
      - {name: push_forward, goal_offset: {xyz: [0.5, 0.0, 0.0], yaw: 0.3}}
  - element: box
    grasps: [top]
    tasks:
      - {name: to_table_b, goal_pose: {xyz: [1.05, 0.5, 0.48], rpy: [0, 0, 0]}}
trajectories_per_unit: 2
ik: {seeds: 32, clusters: 2}
seed: 1
output: {dir: /nonexistent}
)";

// X_WF of the object's root from the robot model alone (header comment).
Eigen::Isometry3d RobotOnlyObjectPose(const ObjectDescription& object, const Grasp& grasp,
                                      const EpisodeRecord& e, Eigen::Index t) {
  const Model& robot = Robot().model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.num_dofs);
  for (int i = 0; i < robot.num_dofs; ++i) {
    const auto it = std::find(e.joint_names.begin(), e.joint_names.end(), robot.dof_names[i]);
    EXPECT_NE(it, e.joint_names.end()) << robot.dof_names[i];
    if (it != e.joint_names.end()) q[i] = e.joint_pos(t, it - e.joint_names.begin());
  }
  Data data(robot);
  ForwardKinematics(robot, data, q, Eigen::Isometry3d::Identity());
  const JointDescription* handle_joint = nullptr;
  for (const JointDescription& j : object.tree.joints) {
    if (j.child_link == grasp.link) handle_joint = &j;
  }
  EXPECT_NE(handle_joint, nullptr);
  EXPECT_EQ(handle_joint->parent_link, object.tree.root_link);
  return data.X_WL[Robot().end_effector] * grasp.X_HG.inverse() * handle_joint->X_PJ.inverse();
}

double Angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

std::vector<double> PoseVector(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {
      X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z()};
}

class PoseJobTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto run = RunJobWithTaskPlanner("automoma_pose_job", kJob, ProjectFile("configs"),
                                     "pose_job_test.yaml", FastTaskPlannerOptions());
    ASSERT_TRUE(run.ok()) << run.status();
    run_ = run->release();
    dir_ = &run_->dir.path();
    job_ = &run_->job;
    summary_ = &run_->summary;
    plans_ = &run_->plans;
  }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(summary_, nullptr) << "the job did not run"; }
  static ::automoma::testing::PlannedJob* run_;
  static const fs::path* dir_;
  static const ValidatedJob* job_;
  static const JobSummary* summary_;
  static const std::map<std::string, std::vector<PlannedTrajectory>>* plans_;
};
::automoma::testing::PlannedJob* PoseJobTest::run_ = nullptr;
const fs::path* PoseJobTest::dir_ = nullptr;
const ValidatedJob* PoseJobTest::job_ = nullptr;
const JobSummary* PoseJobTest::summary_ = nullptr;
const std::map<std::string, std::vector<PlannedTrajectory>>* PoseJobTest::plans_ = nullptr;

TEST_F(PoseJobTest, PushAndCarryEpisodesReachTheirTargetsByIndependentFkAndValidateAgain) {
  const ValidatedJob& job = *job_;
  const fs::path dir = *dir_ / "run";
  std::cout << "[ info ] valid " << summary_->total.valid << " / " << summary_->total.attempted
            << " (planner " << summary_->total.planner_valid << ") in " << summary_->elapsed_s
            << " s\n";
  ASSERT_EQ(job.units.size(), 2u);
  EXPECT_EQ(summary_->total.attempted, 4);
  const double max_dp = job.config.max_position_drift, max_dr = job.config.max_rotation_drift;
  for (const JobUnit& unit : job.units) {
    SCOPED_TRACE(unit.id);
    const SceneElement& element =
        *job.scenes[0]->FindElement(job.config.objects[unit.object].element);
    const ObjectDescription& object = *element.object;
    const Grasp& grasp = object.grasps[unit.grasp];
    const bool planar = object.constraint == ChainConstraint::kPlanar;
    EXPECT_EQ(planar, unit.id.find("chair") != std::string::npos);
    const Eigen::Isometry3d& goal = *unit.goal_object_pose;
    const std::string file = (dir / (unit.id + ".hdf5")).string();
    ASSERT_OK_AND_ASSIGN(const auto episodes, ReadEpisodeFile(file));
    ASSERT_GE(episodes.size(), 1u) << "each unit has written a valid episode with seed 1 so far";

    // A validator of its own: VKC from the object config with its declared
    // constraint, at the scene's placement.
    ASSERT_OK_AND_ASSIGN(Vkc vkc, BuildObjectVkc(Robot(), object, grasp,
                                                 {.X_W_root = element.X_WE,
                                                  .constraint = planar ? ChainConstraint::kPlanar
                                                                       : ChainConstraint::kFree}));
    ASSERT_EQ(vkc.num_object_dofs, 0);
    ASSERT_OK_AND_ASSIGN(
        auto ctx, tasks::BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), Robot(),
                                              job.scenes[0].get(), element.name));

    nlohmann::json expected = {{"num_demos", episodes.size()}, {"robot", job.robot->name}};
    for (const EpisodeRecord& e : episodes) {
      SCOPED_TRACE(absl::StrCat("seed ", e.seed));
      const Eigen::Index T = e.joint_pos.rows();
      EXPECT_EQ(e.object_joint_pos.rows(), T);
      EXPECT_EQ(e.object_joint_pos.cols(), 0);
      EXPECT_TRUE(e.object_joint_names.empty());
      EXPECT_EQ(e.task_kind, planar ? "pose_offset" : "pose");
      ASSERT_EQ(e.goal_object_pose.size(), 7u);
      const std::vector<double> goal_v = PoseVector(goal);
      for (int k = 0; k < 7; ++k) EXPECT_NEAR(e.goal_object_pose[k], goal_v[k], 1e-12);
      ASSERT_EQ(e.object_pose.rows(), T);

      double max_dz = 0, max_tilt = 0, max_stored = 0;
      for (Eigen::Index t = 0; t < T; ++t) {
        const Eigen::Isometry3d X = RobotOnlyObjectPose(object, grasp, e, t);
        max_dz = std::max(max_dz, std::abs(X.translation().z() - element.X_WE.translation().z()));
        max_tilt = std::max(max_tilt, std::acos(std::clamp(X.linear().col(2).z(), -1.0, 1.0)));
        max_stored = std::max(max_stored,
                              (X.translation() - e.object_pose.row(t).head(3).transpose()).norm());
      }
      const Eigen::Isometry3d X0 = RobotOnlyObjectPose(object, grasp, e, 0);
      const Eigen::Isometry3d XT = RobotOnlyObjectPose(object, grasp, e, T - 1);
      std::cout << "[ info ] " << T << " samples, dt " << e.timestamps[1] - e.timestamps[0]
                << " s, end (" << XT.translation().transpose() << "), goal error "
                << (XT.translation() - goal.translation()).norm() << " m / "
                << Angle(goal.linear(), XT.linear()) << " rad, max |dz| " << max_dz << ", tilt "
                << max_tilt << "\n";
      EXPECT_LT(max_stored, 1e-6) << "obs/object_pose is the object's root";
      EXPECT_LE((X0.translation() - element.X_WE.translation()).norm(), max_dp);
      EXPECT_LE(Angle(element.X_WE.linear(), X0.linear()), max_dr);
      EXPECT_LE((XT.translation() - goal.translation()).norm(), max_dp);
      EXPECT_LE(Angle(goal.linear(), XT.linear()), max_dr);
      EXPECT_NEAR(e.goal_position_error, (XT.translation() - goal.translation()).norm(), 1e-6);
      // Control: the object really moved (the goal is ≥ 0.5 m away).
      EXPECT_GT((XT.translation() - X0.translation()).norm(), 0.45);
      if (planar) {
        EXPECT_LE(max_dz, max_dp);
        EXPECT_LE(max_tilt, max_dr);
        EXPECT_LE(e.max_position_drift, max_dp);
        EXPECT_LE(e.max_rotation_drift, max_dr);
      } else {
        EXPECT_GT(max_dz, 0.1) << "the box goes over the 0.65 m divider";
        EXPECT_EQ(e.max_position_drift, 0.0);  // kFree: no chain drift
      }

      // engine/validate on the stored samples at their spacing.
      const double dt = e.timestamps[1] - e.timestamps[0];
      const Eigen::MatrixXd X = e.joint_pos.transpose();
      validate::ValidationOptions v;
      v.max_position_drift = max_dp;
      v.max_rotation_drift = max_dr;
      const validate::ValidationReport rep =
          validate::ValidateTrajectory(*ctx->validation, X, dt, v);
      EXPECT_TRUE(rep.valid) << rep.message;
      EXPECT_TRUE(rep.world_collision_checked);
      EXPECT_TRUE(rep.self_collision_checked);
      if (planar) {
        EXPECT_NEAR(rep.max_position_drift, e.max_position_drift, 1e-9);
      }

      expected["demos"].push_back(
          {{"joint_names", e.joint_names},
           {"T", T},
           {"joint_pos_00", e.joint_pos(0, 0)},
           {"eef_pose_last",
            std::vector<double>(e.eef_pose.row(T - 1).data(), e.eef_pose.row(T - 1).data() + 7)},
           {"scene", e.scene},
           {"grasp_ids", e.grasp_ids},
           {"task_kind", e.task_kind},
           {"goal_object_pose", goal_v},
           {"goal_tolerance", {max_dp, max_dr}}});
    }
    // h5py reads the layout, the zero-column object joints and the goal.
    const std::string expected_path = (*dir_ / (unit.id + ".expected.json")).string();
    std::ofstream(expected_path) << expected.dump();
    const auto checked = ::automoma::testing::RunCommand(
        absl::StrCat("/usr/bin/python3 ", ProjectFile("tests/dataset/check_episode_file.py"), " ",
                     file, " ", expected_path));
    EXPECT_EQ(checked.exit_code, 0) << checked.output;
  }
  // The manifest and every file as check_dataset.py reads them.
  const auto checked = ::automoma::testing::RunCommand(
      absl::StrCat("/usr/bin/python3 ", ProjectFile("tests/dataset/check_dataset.py"), " ",
                   dir.string(), " ", dir.string()));
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
}

// Deterministic: a fresh planner writes the same trajectories, bit for bit.
TEST_F(PoseJobTest, SameJobAndSeedGiveTheSameTrajectories) {
  RunOptions options;
  options.output_dir = (*dir_ / "again").string();
  options.planner = MakeTaskPlanner(*job_, FastTaskPlannerOptions());
  options.planner_name = "tasks";
  ASSERT_OK_AND_ASSIGN(const JobSummary again, RunJob(*job_, options));
  EXPECT_EQ(again.total.valid, summary_->total.valid);
  for (const JobUnit& unit : job_->units) {
    ASSERT_OK_AND_ASSIGN(const auto a,
                         ReadEpisodeFile((*dir_ / "run" / (unit.id + ".hdf5")).string()));
    ASSERT_OK_AND_ASSIGN(const auto b,
                         ReadEpisodeFile((*dir_ / "again" / (unit.id + ".hdf5")).string()));
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].seed, b[i].seed);
      EXPECT_EQ(a[i].joint_pos, b[i].joint_pos);
      EXPECT_EQ(a[i].object_pose, b[i].object_pose);
      EXPECT_EQ(a[i].timestamps, b[i].timestamps);
    }
  }
}

TEST_F(PoseJobTest, PipelineRecheckRejectsATrajectoryCutBeforeTheGoal) {
  // Replay the planner's own results with every valid one cut at half its
  // samples (still "valid" for the planner): the re-check must refuse them
  // all (the object is not at the target), and the unchanged replay writes
  // them all again.
  auto replay = [](bool cut) {
    return [cut](const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                 const StopCondition&) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
      std::vector<PlannedTrajectory> plans = plans_->at(unit.unit->id);
      EXPECT_EQ(plans.size(), seeds.size());
      for (PlannedTrajectory& p : plans) {
        if (cut && p.valid)
          p.waypoints = Eigen::MatrixXd(p.waypoints.leftCols(p.waypoints.cols() / 2));
      }
      return plans;
    };
  };
  for (const bool cut : {true, false}) {
    RunOptions options;
    options.output_dir = (*dir_ / (cut ? "cut" : "replay")).string();
    options.planner = replay(cut);
    options.planner_name = "replay";
    ASSERT_OK_AND_ASSIGN(const JobSummary s, RunJob(*job_, options));
    EXPECT_EQ(s.total.planner_valid, summary_->total.planner_valid);
    EXPECT_EQ(s.total.valid, cut ? 0 : summary_->total.valid);
  }
}

}  // namespace
}  // namespace automoma
