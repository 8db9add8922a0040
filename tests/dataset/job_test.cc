#include "engine/dataset/job.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "absl/strings/str_cat.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

class JobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "automoma_job_XXXXXX").string();
    dir_ = mkdtemp(pattern.data());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A job text against configs/ with the given replacements of the defaults.
  std::string JobText(const std::string& robot = "robots/summit_franka.yaml",
                      const std::string& element = "wall_cabinet", const std::string& goal = "1.2",
                      const std::string& output = "") const {
    const std::string out = output.empty() ? (dir_ / "out").string() : output;
    return absl::StrCat("name: t\nrobot: ", robot, "\nscenes: [scenes/kitchen_basic.yaml]\nobjects:\n  - element: ",
                        element,
                        "\n    grasps: [front_center, 1]\n    tasks:\n      - {name: open, start: {door_joint: 0.0}, "
                        "goal: {door_joint: ",
                        goal, "}}\ntrajectories_per_unit: 2\nseed: 9\noutput: {dir: ", out, "}\n");
  }
  absl::StatusOr<JobConfig> Parse(const std::string& text) const {
    return ParseJob(text, ProjectFile("configs"), "job.yaml");
  }
  fs::path dir_;
};

TEST_F(JobTest, DefaultJobParsesAndValidates) {
  ASSERT_OK_AND_ASSIGN(JobConfig job, LoadJob(ProjectFile("configs/jobs/default.yaml")));
  EXPECT_EQ(job.name, "default");
  EXPECT_EQ(job.robot, fs::path(ProjectFile("configs/robots/summit_franka.yaml")).lexically_normal().string());
  ASSERT_EQ(job.objects.size(), 1u);
  EXPECT_EQ(job.objects[0].element, "wall_cabinet");
  ASSERT_EQ(job.objects[0].tasks.size(), 1u);
  EXPECT_DOUBLE_EQ(job.objects[0].tasks[0].goal.at("door_joint"), 1.2);
  EXPECT_DOUBLE_EQ(job.max_position_drift, 0.01);
  EXPECT_DOUBLE_EQ(job.max_rotation_drift, 0.05);
  job.output_dir = (dir_ / "default").string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob v, ValidateJob(job));
  ASSERT_EQ(v.units.size(), 3u);  // 1 scene × 1 object × 3 grasps × 1 task
  EXPECT_EQ(v.units[0].id, "kitchen_basic__wall_cabinet__front_center__open_door");
  EXPECT_EQ(v.units[1].id, "kitchen_basic__wall_cabinet__front_upper__open_door");
  EXPECT_EQ(v.units[1].grasp, 1);
  EXPECT_TRUE(fs::is_directory(job.output_dir));
  EXPECT_EQ(v.robot->name, "summit_franka");
}

TEST_F(JobTest, PaperKitchensJobValidates) {
  ASSERT_OK_AND_ASSIGN(JobConfig job, LoadJob(ProjectFile("configs/jobs/paper_kitchens.yaml")));
  job.output_dir = (dir_ / "paper").string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob v, ValidateJob(job));
  ASSERT_EQ(v.scenes.size(), 6u);
  EXPECT_EQ(v.units.size(), 18u);  // 6 kitchens × 3 grasps × 1 task
  EXPECT_EQ(v.units.back().id, "kitchen_level6__task_wall_cabinet__front_lower__open_door");
}

TEST_F(JobTest, GraspsByNameOrIndexAndAllByDefault) {
  ASSERT_OK_AND_ASSIGN(JobConfig job, Parse(JobText()));
  ASSERT_OK_AND_ASSIGN(ValidatedJob v, ValidateJob(job));
  ASSERT_EQ(v.units.size(), 2u);
  EXPECT_EQ(v.units[0].grasp, 0);
  EXPECT_EQ(v.units[1].grasp, 1);
  job.objects[0].grasps.clear();
  ASSERT_OK_AND_ASSIGN(v, ValidateJob(job));
  EXPECT_EQ(v.units.size(), 6u);  // wall_cabinet.yaml has 6 grasps
}

TEST_F(JobTest, SyntaxErrorsNameTheLine) {
  EXPECT_THAT(Parse(JobText() + "trajectories: 3\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("job.yaml:12"), HasSubstr("'trajectories'"))));
  EXPECT_THAT(Parse("robot: r.yaml\nscenes: []\n"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("scenes")));
  std::string text = JobText();
  text.replace(text.find("trajectories_per_unit: 2"), 24, "trajectories_per_unit: 0");
  EXPECT_THAT(Parse(text), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("trajectories_per_unit")));
  EXPECT_THAT(Parse(JobText() + "validation: {max_position_drift: -1}\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_position_drift' must be > 0")));
  EXPECT_THAT(Parse(absl::StrCat(JobText().substr(0, JobText().find("output:")), "output: {dir: x, format: csv}\n")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unsupported output format 'csv'")));
}

TEST_F(JobTest, UnknownRobotFile) {
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobText("robots/no_such_robot.yaml")));
  EXPECT_THAT(ValidateJob(job), StatusIs(absl::StatusCode::kNotFound,
                                         AllOf(HasSubstr("no_such_robot.yaml"), HasSubstr("does not exist"))));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may be created before every check passed";
}

TEST_F(JobTest, MissingObjectElement) {
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobText("robots/summit_franka.yaml", "pantry")));
  EXPECT_THAT(ValidateJob(job), StatusIs(absl::StatusCode::kNotFound,
                                         AllOf(HasSubstr("scene 'kitchen_basic'"), HasSubstr("no element 'pantry'"))));
  // An element that is not an object (a box).
  ASSERT_OK_AND_ASSIGN(const JobConfig floor, Parse(JobText("robots/summit_franka.yaml", "floor")));
  EXPECT_THAT(ValidateJob(floor), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is not an object")));
}

TEST_F(JobTest, GoalBeyondJointRange) {
  // wall_cabinet.urdf: door_joint limits [0, 1.9].
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "2.5")));
  EXPECT_THAT(ValidateJob(job),
              StatusIs(absl::StatusCode::kOutOfRange,
                       AllOf(HasSubstr("goal door_joint = 2.5 is outside [0, 1.9]"), HasSubstr("wall_cabinet"))));
  ASSERT_OK_AND_ASSIGN(const JobConfig same, Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "0.0")));
  EXPECT_THAT(ValidateJob(same), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goal equals the start")));
}

TEST_F(JobTest, NonTaskJointAndUnknownGrasp) {
  std::string text = JobText();
  text.replace(text.find("goal: {door_joint"), 17, "goal: {hinge_x");
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(text));
  EXPECT_THAT(ValidateJob(job), StatusIs(absl::StatusCode::kInvalidArgument,
                                         HasSubstr("goal joint 'hinge_x' is not a task joint of object 'wall_cabinet'")));
  text = JobText();
  text.replace(text.find("front_center"), 12, "back_side");
  ASSERT_OK_AND_ASSIGN(const JobConfig grasp, Parse(text));
  EXPECT_THAT(ValidateJob(grasp), StatusIs(absl::StatusCode::kNotFound, HasSubstr("has no grasp 'back_side'")));
}

TEST_F(JobTest, UnwritableOutputDirectory) {
  // Root may write anywhere, so make the parent a regular file instead.
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  ASSERT_OK_AND_ASSIGN(const JobConfig job,
                       Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "1.2", (file / "out").string())));
  EXPECT_THAT(ValidateJob(job), StatusIs(absl::StatusCode::kFailedPrecondition,
                                         AllOf(HasSubstr("cannot be created"), HasSubstr("is not a directory"))));
}

TEST_F(JobTest, SeedsDependOnNamesAndSeedOnly) {
  const uint64_t a = UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_center", "open");
  EXPECT_EQ(a, UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_center", "open"));
  std::set<uint64_t> distinct = {a,
                                 UnitSeed(2, "kitchen_level1", "wall_cabinet", "front_center", "open"),
                                 UnitSeed(1, "kitchen_level2", "wall_cabinet", "front_center", "open"),
                                 UnitSeed(1, "kitchen_level1", "fridge", "front_center", "open"),
                                 UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_upper", "open"),
                                 UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_center", "close")};
  EXPECT_EQ(distinct.size(), 6u);
  std::set<uint64_t> items;
  for (int i = 0; i < 1000; ++i) items.insert(ItemSeed(a, i));
  EXPECT_EQ(items.size(), 1000u);
}

TEST_F(JobTest, JobHashIgnoresOutputButNotSeed) {
  ASSERT_OK_AND_ASSIGN(JobConfig job, Parse(JobText()));
  const std::string h = JobHash(job);
  EXPECT_EQ(h.size(), 64u);
  JobConfig moved = job;
  moved.output_dir = "/elsewhere";
  EXPECT_EQ(JobHash(moved), h);
  JobConfig reseeded = job;
  reseeded.seed = 10;
  EXPECT_NE(JobHash(reseeded), h);
  JobConfig more = job;
  more.trajectories_per_unit = 3;
  EXPECT_NE(JobHash(more), h);
}

}  // namespace
}  // namespace automoma
