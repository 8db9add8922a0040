// A dataset job with a grasp-switching task (job.h "Grasp switching") through
// the production planner: the dishwasher of tests/tasks/grasp_switch_test.cc
// (free space but for the dishwasher itself, 1.1 m in front of the origin)
// opened 0 → 1.2 rad, which no single grasp does. The unit over the grasps
// [front_neg_y, from_door_top_45] must write a trajectory that switches
// between them; what is stored is checked independently of the planner:
//  - the grasp attributes (two different grasps, names matching the object,
//    0 < transition_begin < switch < T − 1), also read with h5py;
//  - segment A (samples [0, transition_begin]) validated again with grasp
//    A's VKC validator and segment B ([switch, T)) with grasp B's, both VKCs
//    built here from the object and grasp configs (not the pipeline's);
//    control: B's samples fail under A's VKC (the chain opens);
//  - position/velocity/acceleration limits over the whole spliced
//    trajectory (control: a jump after the switch fails), the door held
//    still during the transition, the door at the goal at the end.
// Not re-checked here: collisions during the transition (the free-hand
// context that validated it is internal to PlanWithGraspSwitch; its own
// test re-validates it).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "engine/dataset/episode_file.h"
#include "engine/dataset/task_planner.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "absl/strings/str_cat.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/dataset/dataset_test_util.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;

constexpr char kJob[] = R"(name: grasp_switch_job_test
robot: ../../configs/robots/summit_franka.yaml
scenes: [dishwasher_free_space.yaml]
objects:
  - element: dishwasher
    grasps: [front_neg_y, from_door_top_45]
    tasks:
      - {name: open_fully, start: {door_joint: 0.0}, goal: {door_joint: 1.2}, grasp_switch: true}
trajectories_per_unit: 2
ik: {seeds: 32, clusters: 2}
seed: 1
output: {dir: /nonexistent}
)";

// The small budgets of tests/tasks (tasks_test_util.h FastPlanOptions) but
// the job's seeds and thresholds; no single-grasp attempt (this test is about
// the switch; tests/tasks covers the fallback), φ_mid = 0.8 rad first.
TaskPlannerOptions FastOptions() {
  TaskPlannerOptions o = ::automoma::testing::FastTaskPlannerOptions();
  o.grasp_switch.try_single_grasp = false;
  o.grasp_switch.split_fractions = {2.0 / 3.0, 0.5};
  return o;
}

// VKC state from a stored sample: [joint_pos, sign · object_joint_pos].
Eigen::MatrixXd VkcStates(const Vkc& vkc, const EpisodeRecord& e) {
  const int n = vkc.num_dofs(), nr = static_cast<int>(e.joint_pos.cols());
  Eigen::MatrixXd X(n, e.joint_pos.rows());
  for (Eigen::Index t = 0; t < X.cols(); ++t) {
    X.col(t).head(nr) = e.joint_pos.row(t).transpose();
    for (int i = nr; i < n; ++i) X(i, t) = vkc.dofs[i].sign * e.object_joint_pos(t, i - nr);
  }
  return X;
}

// The job, planned once for the suite; the planner's results are kept for
// the replay test.
class GraspSwitchJobTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto run = ::automoma::testing::RunJobWithTaskPlanner(
        "automoma_grasp_switch_job", kJob, ProjectFile("tests/dataset"),
        "grasp_switch_job_test.yaml", FastOptions());
    ASSERT_TRUE(run.ok()) << run.status();
    run_ = run->release();
    dir_ = &run_->dir.path();
    job_ = &run_->job;
    summary_ = &run_->summary;
    plans_ = &run_->OnlyUnitPlans();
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
  static const std::vector<PlannedTrajectory>* plans_;
};
::automoma::testing::PlannedJob* GraspSwitchJobTest::run_ = nullptr;
const fs::path* GraspSwitchJobTest::dir_ = nullptr;
const ValidatedJob* GraspSwitchJobTest::job_ = nullptr;
const JobSummary* GraspSwitchJobTest::summary_ = nullptr;
const std::vector<PlannedTrajectory>* GraspSwitchJobTest::plans_ = nullptr;

TEST_F(GraspSwitchJobTest, SwitchUnitWritesASplicedTrajectoryThatValidatesPiecewise) {
  const ValidatedJob& job = *job_;
  const JobSummary& summary = *summary_;
  const fs::path dir = *dir_ / "run";
  ASSERT_EQ(job.units.size(), 1u);
  const JobUnit& unit = job.units[0];
  EXPECT_EQ(unit.id, "dishwasher_free_space__dishwasher__switch__open_fully");
  EXPECT_TRUE(unit.grasp_switch);
  std::cout << "[ info ] valid " << summary.total.valid << " / " << summary.total.attempted
            << " (planner " << summary.total.planner_valid << ") in " << summary.elapsed_s
            << " s\n";
  EXPECT_EQ(summary.total.attempted, 2);
  ASSERT_GE(summary.total.valid, 1)
      << "seed 1: item 0 switches front_neg_y → from_door_top_45 at φ_mid = 0.8";

  ASSERT_OK_AND_ASSIGN(const auto episodes, ReadEpisodeFile((dir / (unit.id + ".hdf5")).string()));
  ASSERT_EQ(static_cast<int64_t>(episodes.size()), summary.total.valid);
  const SceneElement& element = *job.scenes[0]->FindElement("dishwasher");
  const ObjectDescription& object = *element.object;
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot,
                       LoadRobotConfig(ProjectFile("configs/robots/summit_franka.yaml")));
  nlohmann::json expected = {{"num_demos", episodes.size()}, {"robot", job.robot->name}};
  for (const EpisodeRecord& e : episodes) {
    SCOPED_TRACE(absl::StrCat("seed ", e.seed));
    const int T = static_cast<int>(e.joint_pos.rows());
    ASSERT_EQ(e.grasp_ids.size(), 2u);
    ASSERT_EQ(e.grasp_names.size(), 2u);
    EXPECT_NE(e.grasp_ids[0], e.grasp_ids[1]);
    for (int k = 0; k < 2; ++k) {
      ASSERT_GE(e.grasp_ids[k], 0);
      ASSERT_LT(e.grasp_ids[k], static_cast<int>(object.grasps.size()));
      EXPECT_EQ(e.grasp_names[k], object.grasps[e.grasp_ids[k]].name);
      EXPECT_THAT(e.grasp_names[k], ::testing::AnyOf("front_neg_y", "from_door_top_45"));
    }
    const int begin = e.transition_begin_index, sw = e.grasp_switch_index;
    std::cout << "[ info ] " << e.grasp_names[0] << " → " << e.grasp_names[1] << ", " << T
              << " samples, transition [" << begin << ", " << sw << "], door at release "
              << e.object_joint_pos(begin, 0) << " rad\n";
    ASSERT_GT(begin, 0);
    ASSERT_GT(sw, begin);
    ASSERT_LT(sw, T - 1);
    const double dt = e.timestamps[1] - e.timestamps[0];
    ASSERT_GT(dt, 0.0);

    // The door: 0 → 1.2, held during the transition strictly inside the range.
    EXPECT_NEAR(e.object_joint_pos(0, 0), 0.0, 1e-3);
    EXPECT_NEAR(e.object_joint_pos(T - 1, 0), 1.2, 1e-3);
    EXPECT_GT(e.object_joint_pos(begin, 0), 0.05);
    EXPECT_LT(e.object_joint_pos(begin, 0), 1.15);
    for (int t = begin; t <= sw; ++t)
      EXPECT_EQ(e.object_joint_pos(t, 0), e.object_joint_pos(begin, 0)) << t;

    // Independent VKCs and validators of the two grasps.
    std::vector<std::shared_ptr<const tasks::PlanningContext>> contexts;
    for (int k = 0; k < 2; ++k) {
      const Grasp& g = object.grasps[e.grasp_ids[k]];
      ASSERT_OK_AND_ASSIGN(
          Vkc vkc,
          ::automoma::testing::BuildObjectVkc(
              robot, object, g, {.X_W_root = element.X_WE, .joint_values = {{"door_joint", 0.0}}}));
      ASSERT_OK_AND_ASSIGN(
          auto ctx, tasks::BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), robot,
                                                job.scenes[0].get(), "dishwasher"));
      contexts.push_back(ctx);
    }
    const Vkc& va = *contexts[0]->vkc;
    const Vkc& vb = *contexts[1]->vkc;
    ASSERT_EQ(e.joint_names.size() + e.object_joint_names.size(),
              static_cast<size_t>(va.num_dofs()));
    for (size_t i = 0; i < e.joint_names.size(); ++i)
      EXPECT_EQ(e.joint_names[i], va.model.dof_names[i]);
    const Eigen::MatrixXd X = VkcStates(va, e);
    ASSERT_TRUE(X.isApprox(VkcStates(vb, e)));  // one state layout
    validate::ValidationOptions v;              // the job's thresholds (the defaults)
    const Eigen::MatrixXd XA = X.leftCols(begin + 1), XB = X.rightCols(T - sw);
    const auto rep_a = validate::ValidateTrajectory(*contexts[0]->validation, XA, dt, v);
    const auto rep_b = validate::ValidateTrajectory(*contexts[1]->validation, XB, dt, v);
    std::cout << "[ info ] segment A: " << rep_a.message
              << "\n[ info ] segment B: " << rep_b.message << "\n";
    EXPECT_TRUE(rep_a.valid) << rep_a.message;
    EXPECT_TRUE(rep_b.valid) << rep_b.message;
    EXPECT_TRUE(rep_a.world_collision_checked && rep_b.world_collision_checked);
    EXPECT_TRUE(rep_a.self_collision_checked && rep_b.self_collision_checked);
    EXPECT_LE(std::max(rep_a.max_position_drift, rep_b.max_position_drift),
              e.max_position_drift + 1e-12);

    // Controls: B's samples under A's VKC open the chain; a 0.2 rad jump of
    // the first arm joint after the switch breaks the limits.
    // (Drift only: under A's VKC the door B holds is placed where the robot
    // would pass through it, so a collision would be reported first.)
    validate::ValidationOptions drift_only = v;
    drift_only.check_collision = false;
    const auto wrong_vkc =
        validate::ValidateTrajectory(*contexts[0]->validation, XB, dt, drift_only);
    EXPECT_FALSE(wrong_vkc.valid);
    EXPECT_EQ(wrong_vkc.kind, validate::ViolationKind::kChainDrift) << wrong_vkc.message;

    // Limits over the whole spliced trajectory, junctions included.
    validate::ValidationOptions limits_only = v;
    limits_only.check_collision = false;
    limits_only.max_position_drift = limits_only.max_rotation_drift =
        std::numeric_limits<double>::infinity();
    const auto rep_limits =
        validate::ValidateTrajectory(*contexts[0]->validation, X, dt, limits_only);
    EXPECT_TRUE(rep_limits.valid) << rep_limits.message;
    Eigen::MatrixXd jump = X;
    jump.rightCols(T - sw).row(va.num_base_dofs).array() += 0.2;
    EXPECT_FALSE(
        validate::ValidateTrajectory(*contexts[0]->validation, jump, dt, limits_only).valid);

    // h5py reads the grasp attributes as documented.
    expected["demos"].push_back(
        {{"joint_names", e.joint_names},
         {"T", T},
         {"joint_pos_00", e.joint_pos(0, 0)},
         {"eef_pose_last",
          std::vector<double>(e.eef_pose.row(T - 1).data(), e.eef_pose.row(T - 1).data() + 7)},
         {"scene", e.scene},
         {"grasp_ids", e.grasp_ids},
         {"grasp_names", e.grasp_names},
         {"grasp_switch_index", sw},
         {"transition_begin_index", begin}});
  }
  std::ofstream(dir / "expected.json") << expected.dump();
  const auto checked = ::automoma::testing::RunCommand(
      absl::StrCat("/usr/bin/python3 ", ProjectFile("tests/dataset/check_episode_file.py"), " ",
                   (dir / (unit.id + ".hdf5")).string(), " ", (dir / "expected.json").string()));
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
}

// Deterministic: a second run with a fresh planner (no shared context
// cache) writes the same trajectories, bit for bit, and the same grasps.
TEST_F(GraspSwitchJobTest, SameJobAndSeedGiveTheSameSwitches) {
  RunOptions options;
  options.output_dir = (*dir_ / "again").string();
  options.planner = MakeTaskPlanner(*job_, FastOptions());
  options.planner_name = "tasks";
  ASSERT_OK_AND_ASSIGN(const JobSummary again, RunJob(*job_, options));
  EXPECT_EQ(again.total.valid, summary_->total.valid);
  const std::string file = job_->units[0].id + ".hdf5";
  ASSERT_OK_AND_ASSIGN(const auto a, ReadEpisodeFile((*dir_ / "run" / file).string()));
  ASSERT_OK_AND_ASSIGN(const auto b, ReadEpisodeFile((*dir_ / "again" / file).string()));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].joint_pos, b[i].joint_pos);
    EXPECT_EQ(a[i].object_joint_pos, b[i].object_joint_pos);
    EXPECT_EQ(a[i].grasp_ids, b[i].grasp_ids);
    EXPECT_EQ(a[i].grasp_switch_index, b[i].grasp_switch_index);
    EXPECT_EQ(a[i].transition_begin_index, b[i].transition_begin_index);
  }
}

// The pipeline's own re-check of a switched trajectory (pipeline.h): the
// planner's results replayed — unchanged they are written again, bitwise;
// with the door moved during the transition, with A and B swapped, or with
// the switch claimed early (B's VKC on samples where the hand is away) they
// are rejected although the planner calls them valid.
TEST_F(GraspSwitchJobTest, PipelineRecheckRejectsCorruptedSwitches) {
  ASSERT_EQ(plans_->size(), 2u);
  int first = -1;
  for (size_t i = 0; i < plans_->size(); ++i) {
    if ((*plans_)[i].valid && (*plans_)[i].switch_index >= 0 && first < 0)
      first = static_cast<int>(i);
  }
  ASSERT_GE(first, 0) << "no switched trajectory to replay";
  const PlannedTrajectory& good = (*plans_)[first];
  auto replay = [&](const std::string& name,
                    const PlannedTrajectory& plan) -> absl::StatusOr<JobSummary> {
    RunOptions options;
    options.output_dir = (*dir_ / name).string();
    options.planner_name = "replay";
    options.planner = [plan](
                          const PlanningUnit&, const std::vector<uint64_t>& seeds,
                          const StopCondition&) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
      return std::vector<PlannedTrajectory>(seeds.size(), plan);
    };
    return RunJob(*job_, options);
  };
  {
    ASSERT_OK_AND_ASSIGN(const JobSummary same, replay("same", good));
    EXPECT_EQ(same.total.valid, 2);
    const std::string file = job_->units[0].id + ".hdf5";
    ASSERT_OK_AND_ASSIGN(const auto original, ReadEpisodeFile((*dir_ / "run" / file).string()));
    ASSERT_OK_AND_ASSIGN(const auto replayed, ReadEpisodeFile((*dir_ / "same" / file).string()));
    ASSERT_EQ(replayed.size(), 2u);
    const EpisodeRecord& a = original.at(0);  // the first valid item
    EXPECT_EQ(replayed[0].joint_pos, a.joint_pos);
    EXPECT_EQ(replayed[0].object_link_pose, a.object_link_pose);
    EXPECT_EQ(replayed[0].grasp_ids, a.grasp_ids);
  }
  const int nr = static_cast<int>(good.waypoints.rows()) - 1;
  PlannedTrajectory moved = good;
  moved.waypoints(nr, (good.transition_begin + good.switch_index) / 2) += 0.05;
  PlannedTrajectory swapped = good;
  std::swap(swapped.grasp_a, swapped.grasp_b);
  PlannedTrajectory early = good;
  early.switch_index = good.transition_begin + 1;
  const std::pair<std::string, PlannedTrajectory> bad[] = {
      {"moved", moved}, {"swapped", swapped}, {"early", early}};
  for (const auto& [name, plan] : bad) {
    ASSERT_OK_AND_ASSIGN(const JobSummary s, replay(name, plan));
    EXPECT_EQ(s.total.planner_valid, 2) << name;
    EXPECT_EQ(s.total.valid, 0) << name;
  }
  // Indices outside the trajectory are the planner's error, not a rejection.
  PlannedTrajectory outside = good;
  outside.switch_index = static_cast<int>(good.waypoints.cols());
  EXPECT_THAT(replay("outside", outside).status(),
              ::automoma::testing::StatusIs(absl::StatusCode::kInternal,
                                            ::testing::HasSubstr("transition")));
}

}  // namespace
}  // namespace automoma
