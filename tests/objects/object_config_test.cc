#include "engine/objects/object_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(ObjectConfigTest, LoadsEveryProjectObject) {
  for (const std::string name : {"wall_cabinet", "base_cabinet_drawer", "dishwasher", "fridge"}) {
    SCOPED_TRACE(name);
    ASSERT_OK_AND_ASSIGN(ObjectDescription object,
                         LoadObjectConfig(ProjectFile("configs/objects/" + name + ".yaml")));
    EXPECT_EQ(object.name, name);
    EXPECT_FALSE(object.is_rigid());
    EXPECT_NE(object.tree.FindLink(object.fixed_link), nullptr);
    EXPECT_NE(object.tree.FindLink(object.handle_link), nullptr);
    EXPECT_GE(object.grasps.size(), 3u);
    EXPECT_FALSE(object.task_joints.empty());
    for (const auto& g : object.grasps) {
      EXPECT_EQ(g.link, object.handle_link);
      // A proper rigid transform.
      EXPECT_NEAR(
          (g.X_HG.linear() * g.X_HG.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0,
          1e-12);
      EXPECT_NEAR(g.X_HG.linear().determinant(), 1.0, 1e-12);
    }
    for (const auto& j : object.tree.joints) {
      if (j.type != JointType::kFixed && !j.mimic) {
        EXPECT_TRUE(object.default_joint_values.contains(j.name)) << j.name;
      }
    }
  }
}

TEST(ObjectConfigTest, RpyFollowsUrdfConvention) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll). Check on basis vectors by hand.
  const Eigen::Isometry3d X = PoseFromXyzRpy({1, 2, 3}, {M_PI / 2, 0, 0});
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Isometry3d Y = PoseFromXyzRpy({0, 0, 0}, {M_PI / 2, 0, M_PI / 2});
  // Roll first (y → z), then yaw (z stays z): y ↦ z.  x ↦ (yaw) y.
  EXPECT_TRUE((Y.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((Y.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(ObjectConfigTest, BareUrdfIsAnObjectWithDefaults) {
  ASSERT_OK_AND_ASSIGN(ObjectDescription object,
                       LoadObjectConfig(ProjectFile("configs/objects/dishwasher.urdf")));
  EXPECT_EQ(object.fixed_link, object.tree.root_link);
  EXPECT_EQ(object.handle_link, object.tree.root_link);
  EXPECT_TRUE(object.grasps.empty());
  EXPECT_GE(object.task_joints.size(), 2u);  // door and rack
}

struct BadObjectCase {
  std::string name;
  std::string yaml;
  absl::StatusCode code;
  std::string message;
};
void PrintTo(const BadObjectCase& c, std::ostream* os) { *os << c.name; }

class BadObjectConfigTest : public ::testing::TestWithParam<BadObjectCase> {};

TEST_P(BadObjectConfigTest, FailsWithPreciseError) {
  const auto& c = GetParam();
  EXPECT_THAT(ParseObjectConfig(c.yaml, ProjectFile("configs/objects"), "bad.yaml"),
              StatusIs(c.code, HasSubstr(c.message)));
}

const char kHeader[] = "urdf: wall_cabinet.urdf\n";
INSTANTIATE_TEST_SUITE_P(
    Cases, BadObjectConfigTest,
    ::testing::Values(
        BadObjectCase{"unknown_key", std::string(kHeader) + "handel_link: door_handle\n",
                      absl::StatusCode::kInvalidArgument, "bad.yaml:2: unknown key 'handel_link'"},
        BadObjectCase{"no_urdf", "name: x\n", absl::StatusCode::kInvalidArgument,
                      "missing required key 'urdf'"},
        BadObjectCase{"missing_urdf", "urdf: nope.urdf\n", absl::StatusCode::kNotFound,
                      "nope.urdf"},
        BadObjectCase{"bad_fixed_link", std::string(kHeader) + "fixed_link: wall\n",
                      absl::StatusCode::kInvalidArgument,
                      "fixed_link 'wall' is not a link of wall_cabinet.urdf"},
        BadObjectCase{"bad_task_joint", std::string(kHeader) + "task_joints: [hinge]\n",
                      absl::StatusCode::kInvalidArgument,
                      "joint 'hinge' is not in wall_cabinet.urdf"},
        BadObjectCase{"value_outside_limits",
                      std::string(kHeader) + "default_joint_values: {door_joint: 3.5}\n",
                      absl::StatusCode::kInvalidArgument,
                      "default value 3.5 of 'door_joint' is outside [0, 1.9]"},
        BadObjectCase{"nan_value",
                      std::string(kHeader) + "default_joint_values: {door_joint: .nan}\n",
                      absl::StatusCode::kInvalidArgument,
                      "default_joint_values.door_joint: expected a finite number, got '.nan'"},
        BadObjectCase{"short_xyz",
                      std::string(kHeader) +
                          "handle_link: door_handle\ngrasps:\n  - {name: g, xyz: [0, 0]}\n",
                      absl::StatusCode::kInvalidArgument,
                      "bad.yaml:4: grasps.g.xyz: expected 3 numbers, found 2"},
        BadObjectCase{"duplicate_grasp",
                      std::string(kHeader) +
                          "handle_link: door_handle\ngrasps:\n  - {name: g}\n  - {name: g}\n",
                      absl::StatusCode::kInvalidArgument, "duplicate grasp name 'g'"},
        BadObjectCase{"not_yaml", "urdf: [\n", absl::StatusCode::kInvalidArgument, "bad.yaml:"}),
    [](const auto& info) { return info.param.name; });

TEST(ObjectConfigTest, RootedResolverRefusesAUrdfOutsideTheRoot) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("automoma_object_rooted_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "root");
  fs::create_directories(dir / "outside");
  std::ofstream(dir / "outside/o.urdf") << R"(<robot name="o"><link name="b"/></robot>)";
  std::ofstream(dir / "root/o.urdf") << R"(<robot name="o"><link name="b"/></robot>)";
  std::ofstream(dir / "root/escape.yaml") << "urdf: ../outside/o.urdf\n";
  std::ofstream(dir / "root/ok.yaml") << "urdf: o.urdf\n";
  const RootedFileResolver files({(dir / "root").string()});
  UrdfLoadOptions rooted;
  rooted.files = &files;
  EXPECT_OK(LoadObjectConfig((dir / "root/ok.yaml").string(), rooted).status());
  EXPECT_OK(
      LoadObjectConfig((dir / "root/escape.yaml").string()).status());  // no resolver: as before
  EXPECT_THAT(LoadObjectConfig((dir / "root/escape.yaml").string(), rooted).status(),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("URDF"), HasSubstr("outside/o.urdf"))));
  EXPECT_THAT(LoadObjectConfig((dir / "outside/o.urdf").string(), rooted).status(),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("URDF")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace automoma
