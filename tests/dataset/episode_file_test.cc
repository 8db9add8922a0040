#include "engine/dataset/episode_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include <filesystem>
#include <fstream>
#include <random>

#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

EpisodeRecord MakeEpisode(int T, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  EpisodeRecord e;
  e.scene = "kitchen_level2";
  e.object = "wall_cabinet";
  e.task = "open door_joint to 1.2";
  e.grasp_ids = {0, 3};
  e.grasp_names = {"front_center", "front_flipped"};
  e.transition_begin_index = T / 4;  // a switch: A on [0, T/4], released to T/2, B from T/2
  e.grasp_switch_index = T / 2;
  e.seed = 42 + seed;
  e.max_position_drift = 0.001 * seed;
  e.max_rotation_drift = 0.002;
  e.planning_time_s = 0.05;
  for (int j = 0; j < n; ++j) e.joint_names.push_back("joint_" + std::to_string(j));
  e.object_joint_names = {"door_joint"};
  auto random = [&](int rows, int cols) {
    RowMatrix m(rows, cols);
    for (int i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
    return m;
  };
  e.joint_pos = random(T, n);
  e.object_joint_pos = random(T, 1);
  e.base_pose = random(T, 3);
  e.eef_pose = random(T, 7);
  e.object_link_pose = random(T, 7);
  e.timestamps = Eigen::VectorXd::LinSpaced(T, 0.0, 0.15 * (T - 1));
  e.actions = e.joint_pos;
  e.actions.topRows(T - 1) = e.joint_pos.bottomRows(T - 1);
  return e;
}

class EpisodeFileTest : public ::testing::Test {
 protected:
  const ::automoma::testing::TempDir dir_{"automoma_episodes"};
};

TEST_F(EpisodeFileTest, RoundTripIsExact) {
  const std::vector<EpisodeRecord> episodes = {MakeEpisode(32, 11, 1), MakeEpisode(17, 11, 2)};
  const DatasetFileInfo info{"job.yaml", "summit_franka", "0.1.0", R"({"dt": 0.15})"};
  const std::string path = (dir_ / "unit.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, info, episodes));
  DatasetFileInfo read_info;
  ASSERT_OK_AND_ASSIGN(auto read, ReadEpisodeFile(path, &read_info));
  EXPECT_EQ(read_info.robot, "summit_franka");
  EXPECT_EQ(read_info.env_args_json, R"({"dt": 0.15})");
  ASSERT_EQ(read.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(read[i].joint_names, episodes[i].joint_names);
    EXPECT_EQ(read[i].grasp_ids, episodes[i].grasp_ids);
    EXPECT_EQ(read[i].grasp_names, episodes[i].grasp_names);
    EXPECT_EQ(read[i].grasp_switch_index, episodes[i].joint_pos.rows() / 2);
    EXPECT_EQ(read[i].transition_begin_index, episodes[i].joint_pos.rows() / 4);
    EXPECT_EQ(read[i].seed, episodes[i].seed);
    EXPECT_EQ(read[i].joint_pos, episodes[i].joint_pos);  // bitwise
    EXPECT_EQ(read[i].eef_pose, episodes[i].eef_pose);
    EXPECT_EQ(read[i].actions, episodes[i].actions);
    EXPECT_EQ(read[i].timestamps, episodes[i].timestamps);
  }
  // Nothing but the file is left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// An object-pose demo (job.h "Object-pose tasks"): no object joints (T × 0
// obs/object_joint_pos), obs/object_pose and the goal attributes; exact
// round trip, read by h5py, which recomputes the goal error (control: the
// same file against a goal tolerance the last pose misses fails).
TEST_F(EpisodeFileTest, PoseDemoRoundTripsWithZeroObjectJoints) {
  EpisodeRecord e = MakeEpisode(12, 10, 5);
  e.grasp_ids = {0};
  e.grasp_names = {"top"};
  e.grasp_switch_index = e.transition_begin_index = -1;
  e.object_joint_names.clear();
  e.object_joint_pos.resize(12, 0);
  e.task_kind = "pose";
  const Eigen::Quaterniond q_start(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q_goal(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  e.object_pose.resize(12, 7);
  for (int t = 0; t < 12; ++t) {
    const double s = t / 11.0;
    const Eigen::Quaterniond q = q_start.slerp(s, q_goal);
    e.object_pose.row(t) << 1.0, -0.5 + s, 0.48 + 0.2 * std::sin(M_PI * s), q.w(), q.x(), q.y(),
        q.z();
  }
  e.object_pose(11, 0) += 0.004;  // ends 4 mm off the goal
  e.start_object_pose = {1.0, -0.5, 0.48, q_start.w(), q_start.x(), q_start.y(), q_start.z()};
  e.goal_object_pose = {1.0, 0.5, 0.48, q_goal.w(), q_goal.x(), q_goal.y(), q_goal.z()};
  e.goal_position_error = 0.004;
  e.goal_rotation_error = 0.0;
  const std::string path = (dir_ / "pose.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, {"job.yaml", "summit_franka", "0.1.0", "{}"}, {e}));
  ASSERT_OK_AND_ASSIGN(const auto read, ReadEpisodeFile(path));
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].object_joint_pos.rows(), 12);
  EXPECT_EQ(read[0].object_joint_pos.cols(), 0);
  EXPECT_TRUE(read[0].object_joint_names.empty());
  EXPECT_EQ(read[0].task_kind, "pose");
  EXPECT_EQ(read[0].object_pose, e.object_pose);
  EXPECT_EQ(read[0].goal_object_pose, e.goal_object_pose);
  EXPECT_EQ(read[0].start_object_pose, e.start_object_pose);
  EXPECT_EQ(read[0].goal_position_error, 0.004);
  auto python = [&](double tolerance) {
    nlohmann::json expected = {{"num_demos", 1}, {"robot", "summit_franka"}};
    expected["demos"].push_back(
        {{"joint_names", e.joint_names},
         {"T", 12},
         {"joint_pos_00", e.joint_pos(0, 0)},
         {"eef_pose_last",
          std::vector<double>(e.eef_pose.row(11).data(), e.eef_pose.row(11).data() + 7)},
         {"scene", e.scene},
         {"grasp_ids", e.grasp_ids},
         {"task_kind", "pose"},
         {"goal_object_pose", e.goal_object_pose},
         {"goal_tolerance", {tolerance, 0.01}}});
    std::ofstream((dir_ / "expected.json").string()) << expected.dump();
    return ::automoma::testing::RunCommand(
        "/usr/bin/python3 " +
        ::automoma::testing::ProjectFile("tests/dataset/check_episode_file.py") + " " + path + " " +
        (dir_ / "expected.json").string());
  };
  const auto ok = python(0.005);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const auto off = python(0.003);
  EXPECT_NE(off.exit_code, 0);
  EXPECT_THAT(off.output, HasSubstr("final object pose off the goal"));
  // A joint demo reads back as "joints" without pose attributes.
  ASSERT_OK(WriteEpisodeFile(path, {"job.yaml", "summit_franka", "0.1.0", "{}"},
                             {MakeEpisode(6, 10, 6)}));
  ASSERT_OK_AND_ASSIGN(const auto joints, ReadEpisodeFile(path));
  EXPECT_EQ(joints[0].task_kind, "joints");
  EXPECT_TRUE(joints[0].goal_object_pose.empty());
  EXPECT_EQ(joints[0].object_pose.size(), 0);
  // Shapes are checked before writing.
  EpisodeRecord bad = e;
  bad.object_pose.resize(12, 6);
  EXPECT_THAT(WriteEpisodeFile(path, {"job.yaml", "summit_franka", "0.1.0", "{}"}, {bad}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("object_pose is 12×6")));
}

TEST_F(EpisodeFileTest, PythonH5pyReadsTheDocumentedLayout) {
  std::vector<EpisodeRecord> episodes = {MakeEpisode(32, 11, 3), MakeEpisode(5, 11, 4)};
  episodes[1].grasp_ids = {2};  // one grasp, no switch
  episodes[1].grasp_names = {"front_lower"};
  episodes[1].grasp_switch_index = episodes[1].transition_begin_index = -1;
  const std::string path = (dir_ / "unit.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, {"job.yaml", "summit_franka", "0.1.0", "{}"}, episodes));
  nlohmann::json expected = {{"num_demos", 2}, {"robot", "summit_franka"}};
  for (const auto& e : episodes) {
    expected["demos"].push_back(
        {{"joint_names", e.joint_names},
         {"T", e.joint_pos.rows()},
         {"joint_pos_00", e.joint_pos(0, 0)},
         {"eef_pose_last", std::vector<double>(e.eef_pose.row(e.eef_pose.rows() - 1).data(),
                                               e.eef_pose.row(e.eef_pose.rows() - 1).data() + 7)},
         {"scene", e.scene},
         {"grasp_ids", e.grasp_ids},
         {"grasp_names", e.grasp_names},
         {"grasp_switch_index", e.grasp_switch_index},
         {"transition_begin_index", e.transition_begin_index}});
  }
  std::ofstream(dir_ / "expected.json") << expected.dump();
  const std::string command =
      "/usr/bin/python3 " +
      ::automoma::testing::ProjectFile("tests/dataset/check_episode_file.py") + " " + path + " " +
      (dir_ / "expected.json").string();
  const ::automoma::testing::CommandResult checked = ::automoma::testing::RunCommand(command);
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
}

TEST_F(EpisodeFileTest, ReplacesAnExistingFileAtomically) {
  const std::string path = (dir_ / "unit.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, {}, {MakeEpisode(8, 4, 5)}));
  ASSERT_OK(WriteEpisodeFile(path, {}, {MakeEpisode(9, 4, 6), MakeEpisode(9, 4, 7)}));
  ASSERT_OK_AND_ASSIGN(auto read, ReadEpisodeFile(path));
  EXPECT_EQ(read.size(), 2u);
}

TEST_F(EpisodeFileTest, BadRecordsAreRejectedAndNothingIsWritten) {
  const std::string path = (dir_ / "unit.hdf5").string();
  EpisodeRecord wrong_names = MakeEpisode(8, 4, 8);
  wrong_names.joint_names.pop_back();
  EXPECT_THAT(WriteEpisodeFile(path, {}, {wrong_names}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("joint_pos has 4 columns for 3 names")));
  EpisodeRecord short_eef = MakeEpisode(8, 4, 9);
  short_eef.eef_pose.conservativeResize(7, 7);
  EXPECT_THAT(WriteEpisodeFile(path, {}, {MakeEpisode(8, 4, 1), short_eef}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("episode 1: eef_pose is 7×7, expected 8×7")));
  EpisodeRecord nan = MakeEpisode(8, 4, 10);
  nan.base_pose(3, 1) = std::nan("");
  EXPECT_THAT(
      WriteEpisodeFile(path, {}, {nan}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("base_pose has non-finite values")));
  EpisodeRecord names = MakeEpisode(8, 4, 11);
  names.grasp_names.pop_back();
  EXPECT_THAT(
      WriteEpisodeFile(path, {}, {names}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("grasp_names and grasp_ids differ")));
  EpisodeRecord late_switch = MakeEpisode(8, 4, 12);
  late_switch.grasp_switch_index = 8;
  EXPECT_THAT(WriteEpisodeFile(path, {}, {late_switch}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("transition [2, 8] is not inside the 8 samples")));
  EpisodeRecord half_switch = MakeEpisode(8, 4, 13);
  half_switch.transition_begin_index = -1;
  EXPECT_THAT(WriteEpisodeFile(path, {}, {half_switch}),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THAT(
      WriteEpisodeFile((dir_ / "no/such/dir/unit.hdf5").string(), {}, {MakeEpisode(8, 4, 1)}),
      StatusIs(absl::StatusCode::kInternal, HasSubstr("unit.hdf5")));
}

// Files from before grasp_names / transition_begin_index (h5py removes the
// two attributes) still read: empty names, -1.
TEST_F(EpisodeFileTest, FilesWithoutTheGraspNamesStillRead) {
  const std::string path = (dir_ / "unit.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, {}, {MakeEpisode(16, 4, 14)}));
  const auto removed = ::automoma::testing::RunCommand(
      "/usr/bin/python3 -c \"import h5py, sys; d = h5py.File(sys.argv[1], 'r+')['data/demo_0']; "
      "del d.attrs['grasp_names']; del d.attrs['transition_begin_index']\" " +
      path);
  ASSERT_EQ(removed.exit_code, 0) << removed.output;
  ASSERT_OK_AND_ASSIGN(auto read, ReadEpisodeFile(path));
  ASSERT_EQ(read.size(), 1u);
  EXPECT_TRUE(read[0].grasp_names.empty());
  EXPECT_EQ(read[0].transition_begin_index, -1);
  EXPECT_EQ(read[0].grasp_switch_index, 8);
  EXPECT_EQ(read[0].grasp_ids, (std::vector<int>{0, 3}));
}

TEST_F(EpisodeFileTest, TruncatedFileIsDataLoss) {
  const std::string path = (dir_ / "unit.hdf5").string();
  ASSERT_OK(WriteEpisodeFile(path, {}, {MakeEpisode(32, 11, 1)}));
  fs::resize_file(path, fs::file_size(path) / 2);
  EXPECT_THAT(ReadEpisodeFile(path),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("unreadable")));
  EXPECT_THAT(ReadEpisodeFile((dir_ / "none.hdf5").string()),
              StatusIs(absl::StatusCode::kNotFound, ::testing::_));
}

}  // namespace
}  // namespace automoma
