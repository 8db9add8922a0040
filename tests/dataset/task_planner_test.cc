// The pipeline with the real engine/tasks planner on one kitchen_basic unit:
// the written trajectories must close the chain as an independent FK of the
// object alone sees it (handle pose through robot + grasp == handle pose
// through the cabinet's own joint).

#include "engine/dataset/task_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

#include "engine/dataset/episode_file.h"
#include "engine/kinematics/model.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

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
  const ::automoma::testing::TempDir dir("automoma_task_planner");
  ASSERT_OK_AND_ASSIGN(JobConfig config,
                       ParseJob(kJob, ProjectFile("configs"), "task_planner_test.yaml"));
  config.output_dir = dir.string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(config));
  RunOptions options;
  options.planner = MakeTaskPlanner(job);
  options.planner_name = "tasks";
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job, options));
  EXPECT_EQ(summary.total.attempted, 2);
  ASSERT_GE(summary.total.valid, 1)
      << "front_lower opens the kitchen_basic door in every seed so far";

  const SceneElement& element = *job.scenes[0]->FindElement("wall_cabinet");
  const ObjectDescription& cabinet = *element.object;
  ASSERT_OK_AND_ASSIGN(const Model object_model, CompileModel(cabinet.tree));
  Data object_data(object_model);
  const int handle = object_model.LinkIndex(cabinet.handle_link);
  const int door = object_model.DofIndex("door_joint");
  ASSERT_GE(handle, 0);
  ASSERT_GE(door, 0);
  ASSERT_OK_AND_ASSIGN(
      const auto episodes,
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
      const Eigen::Vector3d p(e.object_link_pose(t, 0), e.object_link_pose(t, 1),
                              e.object_link_pose(t, 2));
      const Eigen::Quaterniond r(e.object_link_pose(t, 3), e.object_link_pose(t, 4),
                                 e.object_link_pose(t, 5), e.object_link_pose(t, 6));
      EXPECT_LT((p - X_WH.translation()).norm(), 0.01) << "waypoint " << t;
      EXPECT_LT(r.angularDistance(Eigen::Quaterniond(X_WH.linear())), 0.05) << "waypoint " << t;
    }
  }
}

// An object fixed to the world below its URDF root: the wall cabinet's URDF
// with a link-only root "mount" and a fixed joint mount → cabinet_body
// (offset and yaw), placed so that the body stands where kitchen_basic puts
// the cabinet. The job accepts it; the VKC's chain target is the body's
// world pose (X_WE · X_mount_body, not X_WE); the written trajectory closes
// the chain on the body as an independent FK of the object alone sees it.
TEST(TaskPlannerTest, ObjectFixedBelowItsRootLink) {
  const ::automoma::testing::TempDir dir("automoma_task_planner");
  std::ifstream in(ProjectFile("configs/objects/wall_cabinet.urdf"));
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string text = urdf.str();
  const std::string body = "<link name=\"cabinet_body\">";
  ASSERT_NE(text.find(body), std::string::npos);
  text.replace(
      text.find(body), 0,
      "<link name=\"mount\"/>\n  <joint name=\"mount_joint\" type=\"fixed\"><parent "
      "link=\"mount\"/>"
      "<child link=\"cabinet_body\"/><origin xyz=\"0.05 0.1 0.2\" rpy=\"0 0 0.3\"/></joint>\n  ");
  std::ofstream(dir / "mounted_cabinet.urdf") << text;
  std::ifstream config_in(ProjectFile("configs/objects/wall_cabinet.yaml"));
  std::stringstream config;
  config << config_in.rdbuf();
  std::string yaml = config.str();
  yaml.replace(yaml.find("urdf: wall_cabinet.urdf"), 23, "urdf: mounted_cabinet.urdf");
  yaml.replace(yaml.find("name: wall_cabinet"), 18, "name: mounted_cabinet");
  std::ofstream(dir / "mounted_cabinet.yaml") << yaml;
  // Body where kitchen_basic has it: (2.0, −0.3, 1.35), yaw π.
  Eigen::Isometry3d X_W_body = Eigen::Isometry3d::Identity();
  X_W_body.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_W_body.translation() = Eigen::Vector3d(2.0, -0.3, 1.35);
  Eigen::Isometry3d X_mount_body = Eigen::Isometry3d::Identity();
  X_mount_body.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_mount_body.translation() = Eigen::Vector3d(0.05, 0.1, 0.2);
  const Eigen::Isometry3d X_W_mount = X_W_body * X_mount_body.inverse();
  std::ofstream(dir / "scene.yaml") << absl::StrFormat(
      "name: mounted\nbounds: {min: [-2.5, -2.0, -0.05], max: [2.5, 2.0, 2.5]}\nelements:\n"
      "  - {name: floor, type: box, size: [5.0, 4.0, 0.05], xyz: [0, 0, -0.025]}\n"
      "  - {name: wall_east, type: box, size: [0.1, 4.0, 2.5], xyz: [2.05, 0, 1.25]}\n"
      "  - {name: cabinet, type: object, config: mounted_cabinet.yaml, xyz: [%.17g, %.17g, %.17g], "
      "rpy: [0, 0, %.17g], joints: {door_joint: 0.0}}\n",
      X_W_mount.translation().x(), X_W_mount.translation().y(), X_W_mount.translation().z(),
      M_PI - 0.3);
  const std::string job_text =
      absl::StrCat("name: mounted\nrobot: ", ProjectFile("configs/robots/summit_franka.yaml"),
                   "\nscenes: [scene.yaml]\nobjects:\n  - element: cabinet\n    grasps: "
                   "[front_lower]\n    tasks:\n"
                   "      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 1.2}}\n"
                   "trajectories_per_unit: 1\nseed: 1\noutput: {dir: ",
                   (dir / "out").string(), "}\n");
  ASSERT_OK_AND_ASSIGN(const JobConfig config_job,
                       ParseJob(job_text, dir.string(), "mounted.yaml"));
  ASSERT_OK_AND_ASSIGN(const ValidatedJob job, ValidateJob(config_job));
  const SceneElement& element = *job.scenes[0]->FindElement("cabinet");
  const ObjectDescription& cabinet = *element.object;
  ASSERT_EQ(cabinet.tree.root_link, "mount");
  ASSERT_EQ(cabinet.fixed_link, "cabinet_body");

  RunOptions options;
  const UnitPlanner planner = MakeTaskPlanner(job);
  Eigen::Isometry3d chain_target = Eigen::Isometry3d::Identity();
  options.planner = [&](const PlanningUnit& unit, const std::vector<uint64_t>& seeds,
                        const StopCondition& stop) {
    chain_target = unit.vkc->X_WF_target;
    return planner(unit, seeds, stop);
  };
  options.planner_name = "tasks";
  ASSERT_OK_AND_ASSIGN(const JobSummary summary, RunJob(job, options));
  EXPECT_TRUE(chain_target.isApprox(X_W_body, 1e-12)) << chain_target.matrix();
  EXPECT_FALSE(chain_target.isApprox(element.X_WE, 1e-3));
  ASSERT_EQ(summary.total.valid, 1) << "front_lower opens the mounted door (seed 1)";

  // Independent: the handle by FK of the object alone from its root at X_WE.
  ASSERT_OK_AND_ASSIGN(const Model object_model, CompileModel(cabinet.tree));
  Data object_data(object_model);
  const int handle = object_model.LinkIndex(cabinet.handle_link);
  const int door = object_model.DofIndex("door_joint");
  ASSERT_OK_AND_ASSIGN(
      const auto episodes,
      ReadEpisodeFile((dir / "out" / "mounted__cabinet__front_lower__open_door.hdf5").string()));
  ASSERT_EQ(episodes.size(), 1u);
  const EpisodeRecord& e = episodes[0];
  const Eigen::Index T = e.joint_pos.rows();
  EXPECT_NEAR(e.object_joint_pos(T - 1, 0), 1.2, 1e-3);
  for (Eigen::Index t = 0; t < T; ++t) {
    Eigen::VectorXd q = NeutralConfiguration(object_model);
    q[door] = e.object_joint_pos(t, 0);
    ForwardKinematics(object_model, object_data, q, element.X_WE);
    const Eigen::Isometry3d& X_WH = object_data.X_WL[handle];
    const Eigen::Vector3d p(e.object_link_pose(t, 0), e.object_link_pose(t, 1),
                            e.object_link_pose(t, 2));
    EXPECT_LT((p - X_WH.translation()).norm(), 0.01) << "waypoint " << t;
  }
}

}  // namespace
}  // namespace automoma
