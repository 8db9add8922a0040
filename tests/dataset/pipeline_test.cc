#include "engine/dataset/pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "engine/common/sha256.h"
#include "engine/dataset/episode_file.h"
#include "engine/kinematics/model.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma {
namespace {

using ::automoma::testing::FileText;

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// 1 scene × wall_cabinet × 3 grasps × 2 tasks = 6 units, 6 items each.
constexpr char kJob[] = R"(name: pipeline_test
robot: robots/summit_franka.yaml
scenes: [scenes/kitchen_basic.yaml]
objects:
  - element: wall_cabinet
    grasps: [front_center, front_upper, front_lower]
    tasks:
      - {name: open, start: {door_joint: 0.0}, goal: {door_joint: 1.2}}
      - {name: half, start: {door_joint: 0.2}, goal: {door_joint: 0.6}}
trajectories_per_unit: 6
validation: {max_position_drift: 100, max_rotation_drift: 4}
seed: 5
output: {dir: /nonexistent}
)";

// The synthetic planner, with validity by item index (every third invalid)
// so the expected counts do not depend on its internals.
UnitPlanner IndexedPlanner(int* calls = nullptr) {
  UnitPlanner synthetic = MakeSyntheticPlanner();
  return [synthetic, calls](
             const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
             const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    if (calls != nullptr) ++*calls;
    auto plans = synthetic(unit, seeds, stop);
    if (!plans.ok()) return plans;
    for (size_t i = 0; i < plans->size(); ++i) {
      EXPECT_EQ(seeds[i], ItemSeed(unit.unit->seed, static_cast<int>(i)));
      (*plans)[i].valid = i % 3 != 0;
    }
    return plans;
  };
}

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto config = ParseJob(kJob, ProjectFile("configs"), "pipeline_test.yaml");
    ASSERT_OK(config.status());
    config->output_dir = (dir_ / "validated").string();
    auto job = ValidateJob(*config);
    ASSERT_OK(job.status());
    job_ = *std::move(job);
  }

  RunOptions Options(const std::string& out, UnitPlanner planner = IndexedPlanner()) const {
    RunOptions options;
    options.output_dir = (dir_ / out).string();
    options.planner = std::move(planner);
    options.planner_name = "indexed-synthetic";
    return options;
  }

  // unit id → episodes, read back through the manifest.
  static std::map<std::string, std::vector<EpisodeRecord>> ReadDataset(const fs::path& dir) {
    std::map<std::string, std::vector<EpisodeRecord>> out;
    auto manifest = ReadManifest((dir / "manifest.json").string());
    EXPECT_OK(manifest.status());
    if (!manifest.ok()) return out;
    for (const auto& e : manifest->files) {
      auto episodes = ReadEpisodeFile((dir / e.file).string());
      EXPECT_OK(episodes.status()) << e.file;
      if (episodes.ok()) out[e.unit] = *std::move(episodes);
    }
    return out;
  }

  static void ExpectSameData(const std::map<std::string, std::vector<EpisodeRecord>>& a,
                             const std::map<std::string, std::vector<EpisodeRecord>>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [unit, episodes] : a) {
      ASSERT_TRUE(b.count(unit)) << unit;
      const auto& other = b.at(unit);
      ASSERT_EQ(episodes.size(), other.size()) << unit;
      for (size_t i = 0; i < episodes.size(); ++i) {
        EXPECT_EQ(episodes[i].seed, other[i].seed);
        EXPECT_EQ(episodes[i].joint_pos, other[i].joint_pos) << unit << " demo " << i;
        EXPECT_EQ(episodes[i].eef_pose, other[i].eef_pose);
        EXPECT_EQ(episodes[i].object_joint_pos, other[i].object_joint_pos);
      }
    }
  }

  const ::automoma::testing::TempDir dir_{"automoma_pipeline"};
  ValidatedJob job_;
};

std::string ShellSha256(const std::string& path) {
  FILE* pipe = popen(absl::StrCat("sha256sum '", path, "'").c_str(), "r");
  if (pipe == nullptr) return "";
  char buffer[65] = {};
  const size_t n = fread(buffer, 1, 64, pipe);
  pclose(pipe);
  return std::string(buffer, n);
}

TEST_F(PipelineTest, WritesOneFilePerUnitWithManifestChecksums) {
  std::vector<JobProgress> reports;
  ASSERT_OK_AND_ASSIGN(
      const JobSummary summary,
      RunJob(job_, Options("run"), [&](const JobProgress& p) { reports.push_back(p); }));
  EXPECT_FALSE(summary.cancelled);
  EXPECT_EQ(summary.units_run, 6);
  EXPECT_EQ(summary.units_skipped, 0);
  EXPECT_EQ(summary.total.attempted, 36);
  EXPECT_EQ(summary.total.valid, 24);  // items 1, 2, 4, 5 of every unit
  EXPECT_DOUBLE_EQ(summary.total.success_rate, 24.0 / 36.0);
  ASSERT_EQ(summary.scenes.size(), 1u);
  EXPECT_EQ(summary.scenes[0].scene, "kitchen_basic");
  EXPECT_EQ(summary.scenes[0].base_travel_m.count, 24);
  EXPECT_GT(summary.scenes[0].base_travel_m.mean, 0);
  EXPECT_GT(summary.scenes[0].arm_rotation_rad.stddev, 0);

  ASSERT_EQ(reports.size(), 6u);
  for (size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].units_done, static_cast<int>(i) + 1);
    EXPECT_EQ(reports[i].units_total, 6);
    EXPECT_EQ(reports[i].valid, 4 * static_cast<int64_t>(i + 1));
    EXPECT_EQ(reports[i].attempted, 6 * static_cast<int64_t>(i + 1));
  }
  EXPECT_DOUBLE_EQ(reports.back().eta_s, 0.0);

  ASSERT_OK_AND_ASSIGN(const Manifest manifest, ReadManifest(summary.manifest_path));
  EXPECT_EQ(manifest.units_total, 6);
  EXPECT_EQ(manifest.seed, 5u);
  ASSERT_EQ(manifest.files.size(), 6u);
  std::set<std::string> files;
  for (const auto& e : manifest.files) {
    const std::string path = (dir_ / "run" / e.file).string();
    EXPECT_TRUE(e.complete);
    EXPECT_EQ(e.sha256, ShellSha256(path)) << "manifest checksum must be what sha256sum says";
    EXPECT_EQ(e.bytes, fs::file_size(path));
    EXPECT_EQ(e.valid, 4);
    EXPECT_EQ(e.base_travel_m.size(), 4u);
    files.insert(e.file);
  }
  int on_disk = 0;
  for (const auto& f : fs::directory_iterator(dir_ / "run"))
    on_disk += f.path().extension() == ".hdf5";
  EXPECT_EQ(on_disk, 6);
  EXPECT_EQ(files.size(), 6u);
}

TEST_F(PipelineTest, EpisodesMatchIndependentRobotForwardKinematics) {
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job_, Options("fk")));
  ASSERT_OK_AND_ASSIGN(const Manifest manifest, ReadManifest(summary.manifest_path));
  const RobotDescription& robot = *job_.robot;
  Data data(robot.model);
  const ObjectDescription& cabinet = *job_.scenes[0]->FindElement("wall_cabinet")->object;
  int checked = 0;
  for (const auto& e : manifest.files) {
    DatasetFileInfo info;
    ASSERT_OK_AND_ASSIGN(const std::vector<EpisodeRecord> episodes,
                         ReadEpisodeFile((dir_ / "fk" / e.file).string(), &info));
    EXPECT_EQ(info.robot, "summit_franka");
    EXPECT_EQ(info.job, "pipeline_test");
    EXPECT_THAT(info.env_args_json, HasSubstr("\"grasp\":\"" + e.grasp + "\""));
    const Grasp* grasp = nullptr;
    for (const auto& g : cabinet.grasps) grasp = g.name == e.grasp ? &g : grasp;
    ASSERT_NE(grasp, nullptr);
    for (const EpisodeRecord& ep : episodes) {
      const Eigen::Index T = ep.joint_pos.rows();
      ASSERT_EQ(ep.joint_names.size(), 10u);  // base 3 + panda 7
      EXPECT_EQ(ep.joint_names[0], "base_x");
      EXPECT_EQ(ep.object_joint_names, std::vector<std::string>{"door_joint"});
      EXPECT_EQ(ep.base_pose, ep.joint_pos.leftCols(3));
      EXPECT_EQ(ep.actions.topRows(T - 1), ep.joint_pos.bottomRows(T - 1));
      EXPECT_EQ(ep.actions.row(T - 1), ep.joint_pos.row(T - 1));
      EXPECT_NEAR(ep.timestamps[1], 0.15, 1e-12);
      const double goal = e.task == "open" ? 1.2 : 0.6;
      const double start = e.task == "open" ? 0.0 : 0.2;
      EXPECT_NEAR(ep.object_joint_pos(0, 0), start, 1e-12);
      EXPECT_NEAR(ep.object_joint_pos(T - 1, 0), goal, 1e-12);
      for (Eigen::Index t = 0; t < T; t += 7) {
        Eigen::VectorXd q = NeutralConfiguration(robot.model);
        for (size_t j = 0; j < ep.joint_names.size(); ++j) {
          const int dof = robot.model.DofIndex(ep.joint_names[j]);
          ASSERT_GE(dof, 0) << ep.joint_names[j];
          q[dof] = ep.joint_pos(t, j);
        }
        ForwardKinematics(robot.model, data, q);
        const Eigen::Isometry3d& X_WTcp = data.X_WL[robot.end_effector];
        const Eigen::Quaterniond r(ep.eef_pose(t, 3), ep.eef_pose(t, 4), ep.eef_pose(t, 5),
                                   ep.eef_pose(t, 6));
        EXPECT_LT((ep.eef_pose.row(t).head(3).transpose() - X_WTcp.translation()).norm(), 1e-9);
        EXPECT_LT(r.angularDistance(Eigen::Quaterniond(X_WTcp.linear())), 1e-9);
        // The handle rides on the TCP through the grasp: X_WH = X_WTcp · X_HTcp⁻¹.
        const Eigen::Isometry3d X_WH = X_WTcp * grasp->X_HG.inverse();
        EXPECT_LT((ep.object_link_pose.row(t).head(3).transpose() - X_WH.translation()).norm(),
                  1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST_F(PipelineTest, SameSeedSameDataForAnyThreadCount) {
  ASSERT_OK(RunJob(job_, Options("one")).status());
  RunOptions two = Options("two");
  two.num_threads = 2;
  ASSERT_OK(RunJob(job_, two).status());
  ExpectSameData(ReadDataset(dir_ / "one"), ReadDataset(dir_ / "two"));

  ValidatedJob reseeded = job_;
  reseeded.config.seed = 6;
  for (auto& u : reseeded.units) {
    const auto& scene = *reseeded.scenes[u.scene];
    const auto& object = reseeded.config.objects[u.object];
    u.seed = UnitSeed(6, scene.name, object.element,
                      scene.FindElement(object.element)->object->grasps[u.grasp].name,
                      object.tasks[u.task].name);
  }
  ASSERT_OK(RunJob(reseeded, Options("reseeded")).status());
  const auto a = ReadDataset(dir_ / "one"), b = ReadDataset(dir_ / "reseeded");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a.begin()->second[0].joint_pos, b.begin()->second[0].joint_pos);
}

TEST_F(PipelineTest, ResumeAfterCancelSkipsFinishedUnitsAndRedoesBrokenOnes) {
  ASSERT_OK(RunJob(job_, Options("reference")).status());

  std::atomic<bool> cancel{false};
  RunOptions first = Options("resumed");
  first.stop.flag = &cancel;
  ASSERT_OK_AND_ASSIGN(const JobSummary cut, RunJob(job_, first, [&](const JobProgress& p) {
                         cancel = p.units_done >= 2;
                       }));
  EXPECT_TRUE(cut.cancelled);
  EXPECT_EQ(cut.units_run, 2);

  // Without --resume the directory is refused.
  EXPECT_THAT(RunJob(job_, Options("resumed")),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("--resume")));

  // A stray temporary (a crash mid-write) is removed.
  std::ofstream(dir_ / "resumed" / "kitchen_basic__wall_cabinet__front_upper__open.hdf5.tmp-999")
      << "torn";
  int calls = 0;
  RunOptions resume = Options("resumed", IndexedPlanner(&calls));
  resume.resume = true;
  ASSERT_OK_AND_ASSIGN(const JobSummary rest, RunJob(job_, resume));
  EXPECT_FALSE(rest.cancelled);
  EXPECT_EQ(rest.units_skipped, 2);
  EXPECT_EQ(rest.units_run, 4);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(rest.total.valid, 24);
  EXPECT_FALSE(
      fs::exists(dir_ / "resumed" / "kitchen_basic__wall_cabinet__front_upper__open.hdf5.tmp-999"));
  ExpectSameData(ReadDataset(dir_ / "reference"), ReadDataset(dir_ / "resumed"));

  // A file whose bytes changed after it was listed is planned again.
  {
    std::ofstream corrupt(dir_ / "resumed" / "kitchen_basic__wall_cabinet__front_center__half.hdf5",
                          std::ios::binary | std::ios::app);
    corrupt << "garbage";
  }
  calls = 0;
  ASSERT_OK_AND_ASSIGN(const JobSummary again, RunJob(job_, resume));
  EXPECT_EQ(again.units_skipped, 5);
  EXPECT_EQ(calls, 1);
  ExpectSameData(ReadDataset(dir_ / "reference"), ReadDataset(dir_ / "resumed"));
  calls = 0;
  ASSERT_OK_AND_ASSIGN(const JobSummary idle, RunJob(job_, resume));
  EXPECT_EQ(idle.units_skipped, 6);
  EXPECT_EQ(calls, 0);
}

TEST_F(PipelineTest, ResumeRefusesAnotherJobOrPlanner) {
  ASSERT_OK(RunJob(job_, Options("a")).status());
  ValidatedJob reseeded = job_;
  reseeded.config.seed = 77;
  RunOptions resume = Options("a");
  resume.resume = true;
  EXPECT_THAT(RunJob(reseeded, resume),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("different job")));
  resume.planner_name = "another";
  EXPECT_THAT(RunJob(job_, resume),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("planner")));
}

TEST_F(PipelineTest, RecheckRejectsDriftLimitAndGoalViolations) {
  // Synthetic trajectories do not close the chain: with real thresholds
  // every one of them is rejected although the planner calls them valid.
  ValidatedJob strict = job_;
  strict.config.max_position_drift = 0.01;
  strict.config.max_rotation_drift = 0.05;
  RunOptions options = Options("strict");
  options.planner_name = "strict";
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(strict, options));
  EXPECT_EQ(summary.total.attempted, 36);
  EXPECT_EQ(summary.total.valid, 0);
  EXPECT_EQ(summary.total.planner_valid, 24);  // the indexed planner calls 2 of every 3 valid
  ASSERT_OK_AND_ASSIGN(
      const auto episodes,
      ReadEpisodeFile(
          (dir_ / "strict" / "kitchen_basic__wall_cabinet__front_center__open.hdf5").string()));
  EXPECT_TRUE(episodes.empty());

  // Out of joint limits, and short of the goal.
  UnitPlanner synthetic = MakeSyntheticPlanner();
  auto broken = [synthetic](
                    const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                    const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    auto plans = synthetic(unit, seeds, stop);
    if (!plans.ok()) return plans;
    for (size_t i = 0; i < plans->size(); ++i) {
      auto& p = (*plans)[i];
      p.valid = true;
      if (i == 0)
        p.waypoints(3, 10) = unit.vkc->model.upper[3] + 0.01;  // panda_joint1 past its limit
      if (i == 1)
        p.waypoints(p.waypoints.rows() - 1, p.waypoints.cols() - 1) -=
            0.01;  // door short of the goal
    }
    return plans;
  };
  ASSERT_OK_AND_ASSIGN(const JobSummary rechecked, RunJob(job_, Options("broken", broken)));
  EXPECT_EQ(rechecked.total.valid, 6 * 4);  // items 0 and 1 of each unit rejected
  EXPECT_EQ(rechecked.total.planner_valid, 6 * 6);
}

TEST_F(PipelineTest, PlannerErrorsStopTheJobAndKeepFinishedUnits) {
  int calls = 0;
  UnitPlanner synthetic = MakeSyntheticPlanner();
  auto failing = [&](const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                     const StopCondition& stop) -> absl::StatusOr<std::vector<PlannedTrajectory>> {
    if (++calls == 3) return absl::InternalError("solver exploded");
    return synthetic(unit, seeds, stop);
  };
  EXPECT_THAT(RunJob(job_, Options("fail", failing)),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("exploded")));
  ASSERT_OK_AND_ASSIGN(const Manifest manifest,
                       ReadManifest((dir_ / "fail" / "manifest.json").string()));
  EXPECT_EQ(manifest.files.size(), 2u);
  RunOptions none = Options("none");
  none.planner = nullptr;
  EXPECT_THAT(RunJob(job_, none),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("planner")));
}

// ---- The output folder (issue #14): planted links, swaps, the job lock.

int CountFiles(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST_F(PipelineTest, DanglingTemporaryLinksOfEveryUnitCreateNothingOutside) {
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  fs::create_directories(dir_ / "planted");
  const std::string pid = absl::StrCat(::getpid());
  for (const JobUnit& unit : job_.units) {
    fs::create_symlink(outside / unit.id, dir_ / "planted" / (unit.id + ".hdf5.tmp-" + pid));
  }
  fs::create_symlink(outside / "manifest", dir_ / "planted" / ("manifest.json.tmp-" + pid));
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job_, Options("planted")));
  EXPECT_EQ(summary.units_run, 6);
  EXPECT_EQ(CountFiles(outside), 0) << "a planted link was followed";
  EXPECT_EQ(ReadDataset(dir_ / "planted").size(), 6u);
}

TEST_F(PipelineTest, OutputFolderSwappedForALinkMidJobWritesNothingOutside) {
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  bool swapped = false;
  ASSERT_OK_AND_ASSIGN(const JobSummary summary,
                       RunJob(job_, Options("swap"), [&](const JobProgress&) {
                         if (swapped) return;
                         swapped = true;
                         fs::rename(dir_ / "swap", dir_ / "swap_moved");
                         fs::create_directory_symlink(outside, dir_ / "swap");
                       }));
  ASSERT_TRUE(swapped);
  EXPECT_EQ(summary.units_run, 6);
  EXPECT_EQ(CountFiles(outside), 0) << "files followed the swapped path";
  EXPECT_EQ(ReadDataset(dir_ / "swap_moved").size(), 6u);
}

TEST_F(PipelineTest, FolderSwappedBetweenValidationAndRunIsNotFollowed) {
  // The server validates (asset roots) and runs later: the run writes into
  // the folder that was validated, not whatever the path names by then.
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  auto config = ParseJob(kJob, ProjectFile("configs"), "pipeline_test.yaml");
  ASSERT_OK(config.status());
  config->output_dir = (dir_ / "checked").string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(*config));
  fs::rename(dir_ / "checked", dir_ / "checked_moved");
  fs::create_directory_symlink(outside, dir_ / "checked");
  RunOptions options = Options("unused");
  options.output_dir.clear();
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job, options));
  EXPECT_EQ(summary.units_run, 6);
  EXPECT_EQ(CountFiles(outside), 0);
  EXPECT_EQ(ReadDataset(dir_ / "checked_moved").size(), 6u);
}

TEST_F(PipelineTest, SecondJobIntoTheSameFolderIsRefusedWhileTheFirstRuns) {
  absl::Status second;
  bool tried = false;
  ASSERT_OK_AND_ASSIGN(const JobSummary first,
                       RunJob(job_, Options("shared"), [&](const JobProgress&) {
                         if (tried) return;
                         tried = true;
                         RunOptions again = Options("shared");
                         again.resume = true;  // so only the lock can refuse it
                         second = RunJob(job_, again).status();
                       }));
  EXPECT_EQ(first.units_run, 6);
  EXPECT_THAT(second, StatusIs(absl::StatusCode::kFailedPrecondition,
                               HasSubstr("is in use by another job")));
  // The validated job's own folder handle locks too (a reopened description).
  bool tried_validated = false;
  RunOptions own = Options("unused");
  own.output_dir.clear();
  ASSERT_OK(RunJob(job_, own, [&](const JobProgress&) {
              if (tried_validated) return;
              tried_validated = true;
              RunOptions again = Options("unused");
              again.output_dir.clear();
              again.resume = true;
              second = RunJob(job_, again).status();
            }).status());
  EXPECT_THAT(second, StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("in use")));
  // Released at the end: a resume now runs (and has nothing left to do).
  RunOptions resume = Options("shared");
  resume.resume = true;
  ASSERT_OK_AND_ASSIGN(const JobSummary resumed, RunJob(job_, resume));
  EXPECT_EQ(resumed.units_skipped, 6);
}

TEST_F(PipelineTest, ResumeRefusesLinksAndNeverEchoesTheManifest) {
  ASSERT_OK(RunJob(job_, Options("links")).status());
  const fs::path out = dir_ / "links";
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  RunOptions resume = Options("links");
  resume.resume = true;

  // manifest.json as a link to an outside file.
  std::ofstream(outside / "secret") << "SECRET";
  fs::rename(out / "manifest.json", dir_ / "manifest.saved");
  fs::create_symlink(outside / "secret", out / "manifest.json");
  EXPECT_THAT(RunJob(job_, resume),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       AllOf(HasSubstr("manifest.json"), HasSubstr("symbolic link"),
                             Not(HasSubstr("SECRET")), Not(HasSubstr("'S'")))));
  EXPECT_EQ(FileText(outside / "secret"), "SECRET");
  // Without resume too: a link is not "a dataset", and it is never replaced.
  EXPECT_THAT(RunJob(job_, Options("links")),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("symbolic link")));
  EXPECT_EQ(FileText(outside / "secret"), "SECRET");

  // Not JSON: a position, not the bytes.
  fs::remove(out / "manifest.json");
  std::ofstream(out / "manifest.json") << "SECRET";
  EXPECT_THAT(RunJob(job_, resume),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("not valid JSON (at byte"), Not(HasSubstr("SECRET")),
                             Not(HasSubstr("'S'")))));
  fs::remove(out / "manifest.json");
  fs::rename(dir_ / "manifest.saved", out / "manifest.json");

  // A unit file swapped for a link to an identical outside copy.
  const std::string unit = job_.units[0].id + ".hdf5";
  fs::rename(out / unit, outside / unit);
  fs::create_symlink(outside / unit, out / unit);
  const std::string before = FileText(outside / unit);
  EXPECT_THAT(RunJob(job_, resume), StatusIs(absl::StatusCode::kFailedPrecondition,
                                             AllOf(HasSubstr(unit), HasSubstr("symbolic link"))));
  EXPECT_EQ(FileText(outside / unit), before);
  fs::remove(out / unit);
  fs::rename(outside / unit, out / unit);

  // A manifest entry naming a file elsewhere is not trusted: that unit is
  // planned again, the named file is not read.
  ASSERT_OK_AND_ASSIGN(Manifest manifest, ReadManifest((out / "manifest.json").string()));
  fs::copy_file(out / unit, outside / "copy.hdf5");
  manifest.files[0].file = "../outside/copy.hdf5";
  ASSERT_OK(WriteManifest((out / "manifest.json").string(), manifest));
  int calls = 0;
  RunOptions counted = Options("links", IndexedPlanner(&calls));
  counted.resume = true;
  ASSERT_OK_AND_ASSIGN(const JobSummary resumed, RunJob(job_, counted));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(resumed.units_skipped, 5);
}

TEST_F(PipelineTest, StaleTemporariesOfADeadRunAreRemovedButLinksNeverFollowed) {
  ASSERT_OK(RunJob(job_, Options("stale")).status());
  const fs::path out = dir_ / "stale";
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  std::ofstream(outside / "victim") << "keep";
  std::ofstream(out / "manifest.json.tmp-123-4-abc") << "torn";
  fs::create_symlink(outside / "victim", out / "x.hdf5.tmp-123-5-abc");
  RunOptions resume = Options("stale");
  resume.resume = true;
  ASSERT_OK(RunJob(job_, resume).status());
  EXPECT_FALSE(fs::exists(out / "manifest.json.tmp-123-4-abc"));
  EXPECT_TRUE(fs::is_symlink(out / "x.hdf5.tmp-123-5-abc"));
  EXPECT_EQ(FileText(outside / "victim"), "keep");
}

TEST(ComputeStatsTest, MeanAndPopulationStddev) {
  const EffortStats s = ComputeStats({1, 2, 3, 4});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(1.25));
  EXPECT_EQ(ComputeStats({}).count, 0);
}

}  // namespace
}  // namespace automoma
