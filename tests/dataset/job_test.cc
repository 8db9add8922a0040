#include "engine/dataset/job.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "tests/common/assets.h"
#include "engine/common/limits.h"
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
    return absl::StrCat("name: t\nrobot: ", robot,
                        "\nscenes: [scenes/kitchen_basic.yaml]\nobjects:\n  - element: ", element,
                        "\n    grasps: [front_center, 1]\n    tasks:\n      - {name: open, start: "
                        "{door_joint: 0.0}, "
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
  EXPECT_EQ(job.robot,
            fs::path(ProjectFile("configs/robots/summit_franka.yaml")).lexically_normal().string());
  ASSERT_EQ(job.objects.size(), 1u);
  EXPECT_EQ(job.objects[0].element, "wall_cabinet");
  ASSERT_EQ(job.objects[0].tasks.size(), 1u);
  EXPECT_DOUBLE_EQ(job.objects[0].tasks[0].goal.at("door_joint"), 1.2);
  EXPECT_DOUBLE_EQ(job.max_position_drift, 0.001);
  EXPECT_DOUBLE_EQ(job.max_rotation_drift, 0.01);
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

TEST_F(JobTest, DishwasherSwitchJobValidates) {
  ASSERT_OK_AND_ASSIGN(JobConfig job, LoadJob(ProjectFile("configs/jobs/dishwasher_switch.yaml")));
  job.output_dir = (dir_ / "switch").string();
  ASSERT_OK_AND_ASSIGN(const ValidatedJob v, ValidateJob(job));
  ASSERT_EQ(v.units.size(), 1u);
  EXPECT_EQ(v.units[0].id, "kitchen_basic__dishwasher__switch__open_fully");
  EXPECT_TRUE(v.units[0].grasp_switch);
  EXPECT_EQ(v.units[0].grasps.size(), 2u);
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
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("job.yaml:12"), HasSubstr("'trajectories'"))));
  EXPECT_THAT(Parse("robot: r.yaml\nscenes: []\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("scenes")));
  std::string text = JobText();
  text.replace(text.find("trajectories_per_unit: 2"), 24, "trajectories_per_unit: 0");
  EXPECT_THAT(Parse(text),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("trajectories_per_unit")));
  EXPECT_THAT(Parse(JobText() + "validation: {max_position_drift: -1}\n"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("validation.max_position_drift: must be > 0")));
  EXPECT_THAT(
      Parse(absl::StrCat(JobText().substr(0, JobText().find("output:")),
                         "output: {dir: x, format: csv}\n")),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unsupported output format 'csv'")));
}

TEST_F(JobTest, UnknownRobotFile) {
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobText("robots/no_such_robot.yaml")));
  EXPECT_THAT(ValidateJob(job),
              StatusIs(absl::StatusCode::kNotFound,
                       AllOf(HasSubstr("no_such_robot.yaml"), HasSubstr("does not exist"))));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may be created before every check passed";
}

TEST_F(JobTest, MissingObjectElement) {
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(JobText("robots/summit_franka.yaml", "pantry")));
  EXPECT_THAT(ValidateJob(job),
              StatusIs(absl::StatusCode::kNotFound, AllOf(HasSubstr("scene 'kitchen_basic'"),
                                                          HasSubstr("no element 'pantry'"))));
  // An element that is not an object (a box).
  ASSERT_OK_AND_ASSIGN(const JobConfig floor, Parse(JobText("robots/summit_franka.yaml", "floor")));
  EXPECT_THAT(ValidateJob(floor),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is not an object")));
}

TEST_F(JobTest, GoalBeyondJointRange) {
  // wall_cabinet.urdf: door_joint limits [0, 1.9].
  ASSERT_OK_AND_ASSIGN(const JobConfig job,
                       Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "2.5")));
  EXPECT_THAT(ValidateJob(job),
              StatusIs(absl::StatusCode::kOutOfRange,
                       AllOf(HasSubstr("goal door_joint = 2.5 is outside [0, 1.9]"),
                             HasSubstr("wall_cabinet"))));
  ASSERT_OK_AND_ASSIGN(const JobConfig same,
                       Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "0.0")));
  EXPECT_THAT(ValidateJob(same),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goal equals the start")));
}

TEST_F(JobTest, NonTaskJointAndUnknownGrasp) {
  std::string text = JobText();
  text.replace(text.find("goal: {door_joint"), 17, "goal: {hinge_x");
  ASSERT_OK_AND_ASSIGN(const JobConfig job, Parse(text));
  EXPECT_THAT(
      ValidateJob(job),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("goal joint 'hinge_x' is not a task joint of object 'wall_cabinet'")));
  text = JobText();
  text.replace(text.find("front_center"), 12, "back_side");
  ASSERT_OK_AND_ASSIGN(const JobConfig grasp, Parse(text));
  EXPECT_THAT(ValidateJob(grasp),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("has no grasp 'back_side'")));
}

TEST_F(JobTest, UnwritableOutputDirectory) {
  // Root may write anywhere, so make the parent a regular file instead.
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  ASSERT_OK_AND_ASSIGN(
      const JobConfig job,
      Parse(JobText("robots/summit_franka.yaml", "wall_cabinet", "1.2", (file / "out").string())));
  EXPECT_THAT(ValidateJob(job),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       AllOf(HasSubstr("cannot be created"), HasSubstr("is not a directory"))));
}

TEST_F(JobTest, SeedsDependOnNamesAndSeedOnly) {
  const uint64_t a = UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_center", "open");
  EXPECT_EQ(a, UnitSeed(1, "kitchen_level1", "wall_cabinet", "front_center", "open"));
  std::set<uint64_t> distinct = {
      a,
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

// A job text with the task's grasp_switch value (raw YAML) and grasp list.
std::string WithSwitch(std::string text, const std::string& value,
                       const std::string& grasps = "[front_center, 1]") {
  text.replace(text.find("goal: {door_joint: 1.2}}"), 24,
               absl::StrCat("goal: {door_joint: 1.2}, grasp_switch: ", value, "}"));
  text.replace(text.find("grasps: [front_center, 1]"), 25, absl::StrCat("grasps: ", grasps));
  return text;
}

TEST_F(JobTest, GraspSwitchMustBeABoolean) {
  ASSERT_OK_AND_ASSIGN(const JobConfig on, Parse(WithSwitch(JobText(), "true")));
  EXPECT_TRUE(on.objects[0].tasks[0].grasp_switch);
  ASSERT_OK_AND_ASSIGN(const JobConfig off, Parse(WithSwitch(JobText(), "false")));
  EXPECT_FALSE(off.objects[0].tasks[0].grasp_switch);
  ASSERT_OK_AND_ASSIGN(const JobConfig absent, Parse(JobText()));
  EXPECT_FALSE(absent.objects[0].tasks[0].grasp_switch);
  for (const std::string bad : {"yes", "1", "maybe", "[true]", "{a: 1}"}) {
    EXPECT_THAT(Parse(WithSwitch(JobText(), bad)),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(HasSubstr("job.yaml:8:"),
                               HasSubstr("grasp_switch: expected true or false"))))
        << bad;
  }
}

TEST_F(JobTest, GraspSwitchTaskIsOneUnitOverTheGraspList) {
  // Two tasks: the switching one is one unit, the other one per grasp.
  std::string text = WithSwitch(JobText(), "true");
  text.replace(text.find("trajectories_per_unit"), 0,
               "      - {name: half, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}\n");
  ASSERT_OK_AND_ASSIGN(JobConfig job, Parse(text));
  ASSERT_OK_AND_ASSIGN(ValidatedJob v, ValidateJob(job));
  ASSERT_EQ(v.units.size(), 3u);
  EXPECT_EQ(v.units[0].id, "kitchen_basic__wall_cabinet__switch__open");
  EXPECT_TRUE(v.units[0].grasp_switch);
  EXPECT_EQ(v.units[0].grasps, (std::vector<int>{0, 1}));
  EXPECT_EQ(v.units[0].grasp, 0);
  EXPECT_EQ(v.units[0].seed, UnitSeed(9, "kitchen_basic", "wall_cabinet", kSwitchGraspId, "open"));
  EXPECT_EQ(v.units[1].id, "kitchen_basic__wall_cabinet__front_center__half");
  EXPECT_FALSE(v.units[1].grasp_switch);
  EXPECT_EQ(v.units[1].grasps, (std::vector<int>{0}));
  EXPECT_EQ(v.units[2].grasps, (std::vector<int>{1}));
  // No grasp list: all of the object's grasps form the context list.
  job.objects[0].grasps.clear();
  ASSERT_OK_AND_ASSIGN(v, ValidateJob(job));
  ASSERT_EQ(v.units.size(), 7u);  // 1 switching unit + 6 grasps of "half"
  EXPECT_EQ(v.units[0].grasps, (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST_F(JobTest, GraspSwitchNeedsTwoGraspsOnOneLinkBeforeAnyWork) {
  ASSERT_OK_AND_ASSIGN(const JobConfig one, Parse(WithSwitch(JobText(), "true", "[front_center]")));
  EXPECT_THAT(
      ValidateJob(one),
      StatusIs(absl::StatusCode::kInvalidArgument,
               AllOf(HasSubstr("task 'open'"), HasSubstr("grasp_switch needs at least two grasps"),
                     HasSubstr("the job lists 1 for object 'wall_cabinet' (front_center)"))));
  ASSERT_OK_AND_ASSIGN(const JobConfig twice,
                       Parse(WithSwitch(JobText(), "true", "[front_center, 0]")));
  EXPECT_THAT(ValidateJob(twice),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("grasp_switch lists a grasp twice (front_center, front_center)")));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may be created before every check passed";

  // Objects of their own (the wall cabinet's URDF): one grasp only, and two
  // grasps on different links.
  const std::string urdf = ProjectFile("configs/objects/wall_cabinet.urdf");
  const std::string head =
      absl::StrCat("urdf: ", urdf,
                   "\nfixed_link: cabinet_body\nhandle_link: door_handle\ntask_joints: "
                   "[door_joint]\ndefault_joint_values: {door_joint: 0.0}\ngrasps:\n");
  std::ofstream(dir_ / "one_grasp.yaml")
      << "name: one_grasp\n"
      << head << "  - {name: only, xyz: [0, 0, 0], rpy: [0, -1.5707963267949, 0]}\n";
  std::ofstream(dir_ / "two_links.yaml")
      << "name: two_links\n"
      << head << "  - {name: bar, xyz: [0, 0, 0], rpy: [0, -1.5707963267949, 0]}\n"
      << "  - {name: carcass, link: cabinet_body, xyz: [0.3, 0, 0.3], rpy: [0, "
         "-1.5707963267949, 0]}\n";
  for (const std::string object : {"one_grasp", "two_links"}) {
    std::ofstream(dir_ / (object + "_scene.yaml"))
        << "name: " << object
        << "_scene\nelements:\n  - {name: cabinet, type: object, config: " << object
        << ".yaml, xyz: [1.5, 0, 1.35], rpy: [0, 0, 3.14159265358979]}\n";
  }
  auto job_for = [&](const std::string& object) {
    return absl::StrCat(
        "robot: ", ProjectFile("configs/robots/summit_franka.yaml"), "\nscenes: [", object,
        "_scene.yaml]\nobjects:\n  - element: cabinet\n    tasks:\n      - {name: open, goal: "
        "{door_joint: 1.2}, grasp_switch: true}\noutput: {dir: ",
        (dir_ / "out").string(), "}\n");
  };
  ASSERT_OK_AND_ASSIGN(const JobConfig single, ParseJob(job_for("one_grasp"), dir_.string(),
                                                        (dir_ / "single.yaml").string()));
  EXPECT_THAT(ValidateJob(single),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("single.yaml"),
                             HasSubstr("the object has 1 for object 'one_grasp' (only)"))));
  ASSERT_OK_AND_ASSIGN(const JobConfig links, ParseJob(job_for("two_links"), dir_.string(),
                                                       (dir_ / "links.yaml").string()));
  EXPECT_THAT(ValidateJob(links),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("grasp_switch needs grasps on one link; 'bar' holds "
                                 "'door_handle', 'carcass' holds 'cabinet_body'")));
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing may be created before every check passed";
}

TEST_F(JobTest, JobHashSeesGraspSwitchAndKeepsOlderHashes) {
  ASSERT_OK_AND_ASSIGN(const JobConfig absent, Parse(JobText()));
  ASSERT_OK_AND_ASSIGN(const JobConfig off, Parse(WithSwitch(JobText(), "false")));
  ASSERT_OK_AND_ASSIGN(const JobConfig on, Parse(WithSwitch(JobText(), "true")));
  EXPECT_EQ(JobHash(off), JobHash(absent));
  EXPECT_NE(JobHash(on), JobHash(absent));
}

// Objects fixed to the world below their URDF root (a link-only "mount"
// root above the wall cabinet's body): ordinary tasks are accepted (the
// pipeline targets the fixed link's pose, task_planner_test), grasp
// switching is refused before any work.
TEST_F(JobTest, ObjectFixedBelowItsRootAcceptedButNotForGraspSwitching) {
  std::ifstream in(ProjectFile("configs/objects/wall_cabinet.urdf"));
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string text = urdf.str();
  text.replace(
      text.find("<link name=\"cabinet_body\">"), 0,
      "<link name=\"mount\"/><joint name=\"mount_joint\" type=\"fixed\"><parent link=\"mount\"/>"
      "<child link=\"cabinet_body\"/><origin xyz=\"0 0 0.2\"/></joint>\n");
  std::ofstream(dir_ / "mounted.urdf") << text;
  std::ofstream(dir_ / "mounted.yaml")
      << "name: mounted\nurdf: mounted.urdf\nfixed_link: cabinet_body\nhandle_link: "
         "door_handle\ntask_joints: "
         "[door_joint]\ngrasps:\n  - {name: a, xyz: [0, 0, 0], rpy: [0, -1.5707963267949, 0]}\n"
         "  - {name: b, xyz: [0, 0, 0.05], rpy: [0, -1.5707963267949, 0]}\n";
  std::ofstream(dir_ / "scene.yaml")
      << "name: s\nelements:\n  - {name: cabinet, type: object, config: mounted.yaml, "
         "xyz: [1.5, 0, 1.15], rpy: [0, 0, 3.14159265358979]}\n";
  auto job = [&](bool grasp_switch) {
    return absl::StrCat("robot: ", ProjectFile("configs/robots/summit_franka.yaml"),
                        "\nscenes: [scene.yaml]\nobjects:\n  - element: cabinet\n    tasks:\n      "
                        "- {name: open, goal: "
                        "{door_joint: 1.2}, grasp_switch: ",
                        grasp_switch ? "true" : "false",
                        "}\noutput: {dir: ", (dir_ / "out").string(), "}\n");
  };
  ASSERT_OK_AND_ASSIGN(const JobConfig switching,
                       ParseJob(job(true), dir_.string(), (dir_ / "j.yaml").string()));
  EXPECT_THAT(
      ValidateJob(switching),
      StatusIs(absl::StatusCode::kUnimplemented,
               AllOf(HasSubstr("grasp_switch needs the object fixed to the world at its root link"),
                     HasSubstr("fixed at 'cabinet_body' (root 'mount')"))));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  ASSERT_OK_AND_ASSIGN(const JobConfig ordinary,
                       ParseJob(job(false), dir_.string(), (dir_ / "j.yaml").string()));
  ASSERT_OK_AND_ASSIGN(const ValidatedJob v, ValidateJob(ordinary));
  EXPECT_EQ(v.units.size(), 2u);
}

TEST_F(JobTest, RootedResolverRefusesARobotOutsideTheRoot) {
  fs::create_directories(dir_ / "root");
  const fs::path job_file = dir_ / "root/job.yaml";
  // Absolute paths into configs/, which lies outside the root.
  std::ofstream(job_file) << JobText(ProjectFile("configs/robots/summit_franka.yaml"),
                                     "wall_cabinet", "1.2", (dir_ / "root/out").string())
                          << "";
  {
    std::ifstream in(job_file);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("scenes/kitchen_basic.yaml"), 25,
              ProjectFile("configs/scenes/kitchen_basic.yaml"));
    std::ofstream(job_file) << s;
  }
  const RootedFileResolver root_only({(dir_ / "root").string()});
  ASSERT_OK_AND_ASSIGN(const JobConfig job, LoadJob(job_file.string(), &root_only));
  EXPECT_THAT(ValidateJob(job, &root_only),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("job.yaml"), HasSubstr("robot config '" + job.robot + "'"),
                             HasSubstr("outside the allowed asset roots"))));
  EXPECT_FALSE(fs::exists(dir_ / "root/out")) << "nothing may be created before every check passed";
  // With configs/ allowed too the job validates; an output folder outside every root is refused.
  const RootedFileResolver both({(dir_ / "root").string(), ProjectFile("configs")});
  ASSERT_OK_AND_ASSIGN(const ValidatedJob v, ValidateJob(job, &both));
  EXPECT_EQ(v.units.size(), 2u);
  JobConfig elsewhere = job;
  elsewhere.output_dir = (dir_ / "out_elsewhere/deeper").string();
  EXPECT_THAT(ValidateJob(elsewhere, &both),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("output directory")));
  EXPECT_FALSE(fs::exists(dir_ / "out_elsewhere"));
  // A job file outside every root is refused before it is read.
  EXPECT_THAT(LoadJob(ProjectFile("configs/jobs/default.yaml"), &root_only),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("job file")));
}

// Issue #14: trajectories_per_unit sizes a unit's seed list before anything
// is planned (2e9 of them asked for 16 GB); it and ik.seeds are bounded.
TEST_F(JobTest, SizesAJobDrivesAreBoundedAndTheErrorNamesTheLimit) {
  std::string text = JobText();
  text.replace(text.find("trajectories_per_unit: 2"), 24, "trajectories_per_unit: 2000000000");
  EXPECT_THAT(Parse(text), StatusIs(absl::StatusCode::kInvalidArgument,
                                    AllOf(HasSubstr("trajectories_per_unit"),
                                          HasSubstr("kMaxTrajectoriesPerUnit"))));
  EXPECT_THAT(Parse(JobText() + "ik: {seeds: 1000000000}\n"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("ik.seeds"), HasSubstr("kMaxPlanIkSeeds"))));
  text = JobText();
  text.replace(text.find("trajectories_per_unit: 2"), 24,
               absl::StrCat("trajectories_per_unit: ", limits::kMaxTrajectoriesPerUnit));
  EXPECT_OK(Parse(text + "ik: {seeds: 100000}\n").status());
}

}  // namespace
}  // namespace automoma
