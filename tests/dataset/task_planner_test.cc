// The pipeline with the real engine/tasks planner on one kitchen_basic unit:
// the written trajectories must close the chain as an independent FK of the
// object alone sees it (handle pose through robot + grasp == handle pose
// through the cabinet's own joint).

#include "engine/dataset/task_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/dataset/episode_file.h"
#include "engine/kinematics/model.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;

constexpr char kJob[] = R"(name: task_planner_test
robot: robots/summit_franka.yaml
scenes: [scenes/kitchen_basic.yaml]
objects:
  - element: wall_cabinet
    grasps: [front_lower]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 1.2}}
trajectories_per_unit: 2
seed: 1
output: {dir: /nonexistent}
)";

TEST(TaskPlannerTest, WrittenTrajectoriesCloseTheChainByIndependentObjectFk) {
  std::string pattern = (fs::temp_directory_path() / "automoma_task_planner_XXXXXX").string();
  const fs::path dir = mkdtemp(pattern.data());
  ASSERT_OK_AND_ASSIGN(JobConfig config, ParseJob(kJob, ProjectFile("configs"), "task_planner_test.yaml"));
  config.output_dir = dir.string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(config));
  RunOptions options;
  options.planner = MakeTaskPlanner(job);
  options.planner_name = "tasks";
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job, options));
  EXPECT_EQ(summary.total.attempted, 2);
  ASSERT_GE(summary.total.valid, 1) << "front_lower opens the kitchen_basic door in every seed so far";

  const SceneElement& element = *job.scenes[0]->FindElement("wall_cabinet");
  const ObjectDescription& cabinet = *element.object;
  ASSERT_OK_AND_ASSIGN(const Model object_model, CompileModel(cabinet.tree));
  Data object_data(object_model);
  const int handle = object_model.LinkIndex(cabinet.handle_link);
  const int door = object_model.DofIndex("door_joint");
  ASSERT_GE(handle, 0);
  ASSERT_GE(door, 0);
  ASSERT_OK_AND_ASSIGN(const auto episodes,
                       ReadEpisodeFile((dir / "kitchen_basic__wall_cabinet__front_lower__open_door.hdf5").string()));
  ASSERT_EQ(static_cast<int64_t>(episodes.size()), summary.total.valid);
  for (const EpisodeRecord& e : episodes) {
    const Eigen::Index T = e.joint_pos.rows();
    EXPECT_NEAR(e.object_joint_pos(0, 0), 0.0, 1e-3);
    EXPECT_NEAR(e.object_joint_pos(T - 1, 0), 1.2, 1e-3);
    EXPECT_LE(e.max_position_drift, 0.01);
    EXPECT_LE(e.max_rotation_drift, 0.05);
    for (Eigen::Index t = 0; t < T; ++t) {
      Eigen::VectorXd q = NeutralConfiguration(object_model);
      q[door] = e.object_joint_pos(t, 0);
      ForwardKinematics(object_model, object_data, q, element.X_WE);
      const Eigen::Isometry3d& X_WH = object_data.X_WL[handle];
      const Eigen::Vector3d p(e.object_link_pose(t, 0), e.object_link_pose(t, 1), e.object_link_pose(t, 2));
      const Eigen::Quaterniond r(e.object_link_pose(t, 3), e.object_link_pose(t, 4), e.object_link_pose(t, 5),
                                 e.object_link_pose(t, 6));
      EXPECT_LT((p - X_WH.translation()).norm(), 0.01) << "waypoint " << t;
      EXPECT_LT(r.angularDistance(Eigen::Quaterniond(X_WH.linear())), 0.05) << "waypoint " << t;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace automoma
