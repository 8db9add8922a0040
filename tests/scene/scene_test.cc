#include "engine/scene/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/kinematics/model.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(SceneTest, DefaultKitchenLoads) {
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml")));
  EXPECT_EQ(scene.name, "kitchen_basic");
  EXPECT_EQ(scene.elements.size(), 8u);
  EXPECT_TRUE(scene.bounds.min().isApprox(Eigen::Vector3d(-2.5, -2.0, -0.05)));
  const SceneElement* cabinet = scene.FindElement("wall_cabinet");
  ASSERT_NE(cabinet, nullptr);
  EXPECT_THAT(cabinet->tags, ::testing::ElementsAre("task"));
  EXPECT_EQ(cabinet->joint_values.at("door_joint"), 0.0);
}

TEST(SceneTest, ObjectShapesArePosedByFkOfThePlacedObject) {
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml")));
  const SceneElement& cabinet = *scene.FindElement("wall_cabinet");
  // Independent pose: the door's collision box, computed from the tree by hand.
  ASSERT_OK_AND_ASSIGN(Model model, CompileModel(cabinet.object->tree));
  Data data(model);
  ForwardKinematics(model, data, NeutralConfiguration(model), cabinet.X_WE);
  int door_shapes = 0;
  for (const auto& s : StaticShapes(scene)) {
    if (s.element != "wall_cabinet" || s.link != "door") continue;
    const auto& link = *cabinet.object->tree.FindLink("door");
    EXPECT_TRUE(s.X_WG.isApprox(
        data.X_WL[model.LinkIndex("door")] * link.collisions[door_shapes].X_LG, 1e-12));
    ++door_shapes;
  }
  EXPECT_GT(door_shapes, 0);
  // The cabinet faces −x: its front (x = 0.35 in the object) is at world x = 2.0 − 0.35.
  ASSERT_OK_AND_ASSIGN(Eigen::AlignedBox3d box, ElementBounds(scene, "wall_cabinet"));
  EXPECT_NEAR(box.max().x(), 2.0, 1e-9);
  EXPECT_LT(box.min().x(), 2.0 - 0.35);
  EXPECT_NEAR(box.min().z(), 1.28, 1e-9);
}

TEST(SceneTest, EsdfSeesPrimitivesAndObjectsAndExcludesTheTaskObject) {
  ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                       LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml")));
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-1.9, -1.9, 0.05), Eigen::Vector3d(1.95, 1.0, 2.2));
  ASSERT_OK_AND_ASSIGN(sdf::Esdf esdf, BuildSceneEsdf(scene, box, 0.04));
  const double h = 0.04, tol = h * std::sqrt(3.0) / 2 + 1e-9;
  // Above the table top (z = 0.75) at its centre: distance 0.25.
  EXPECT_NEAR(esdf.Distance(Eigen::Vector3d(-1.2, -0.8, 1.0)), 0.25, tol);
  // Inside the table: negative.
  EXPECT_LT(esdf.Distance(Eigen::Vector3d(-1.2, -0.8, 0.4)), 0.0);
  // In front of the wall cabinet's door (door front at x ≈ 2 − 0.35 − 0.018 − handle).
  const Eigen::Vector3d in_front(1.45, -0.3, 1.7);
  const double with_cabinet = esdf.Distance(in_front);
  ASSERT_OK_AND_ASSIGN(sdf::Esdf without, BuildSceneEsdf(scene, box, 0.04, {"wall_cabinet"}));
  EXPECT_LT(with_cabinet, 0.25);
  EXPECT_GT(without.Distance(in_front),
            with_cabinet + 0.1);  // the moving object is not a static obstacle
}

TEST(SceneTest, OctomapElementsAreOccupancy) {
  const fs::path dir = fs::temp_directory_path() / "automoma_scene_octomap";
  fs::create_directories(dir);
  octomap::OcTree tree(0.05);
  // A 0.4 × 0.4 × 0.15 m slab around z = 0.5 (three 5 cm cells thick).
  for (double x = -0.2; x <= 0.2; x += 0.025) {
    for (double y = -0.2; y <= 0.2; y += 0.025) {
      for (double z = 0.45; z <= 0.55; z += 0.025) tree.updateNode(octomap::point3d(x, y, z), true);
    }
  }
  ASSERT_TRUE(tree.writeBinary((dir / "map.bt").string()));
  std::ofstream(dir / "scene.yaml")
      << "name: mapped\nbounds: {min: [-1, -1, 0], max: [1, 1, 1]}\n"
         "elements:\n  - {name: map, type: octomap, file: map.bt, xyz: [0.3, 0, 0]}\n";
  ASSERT_OK_AND_ASSIGN(SceneDescription scene, LoadScene((dir / "scene.yaml").string()));
  ASSERT_OK_AND_ASSIGN(sdf::Esdf esdf, BuildSceneEsdf(scene, scene.bounds, 0.05));
  EXPECT_LT(esdf.Distance(Eigen::Vector3d(0.3, 0, 0.5)), 0.0);  // the occupied slab, shifted by xyz
  EXPECT_GT(esdf.Distance(Eigen::Vector3d(0.3, 0, 0.9)), 0.25);  // ~0.33 m above its top
  ASSERT_OK_AND_ASSIGN(Eigen::AlignedBox3d box, ElementBounds(scene, "map"));
  EXPECT_NEAR(box.center().x(), 0.3, 0.05);
  fs::remove_all(dir);
}

struct BadScene {
  std::string name;
  std::string yaml;
  absl::StatusCode code;
  std::string message;
};
void PrintTo(const BadScene& c, std::ostream* os) { *os << c.name; }
class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, FailsWithPreciseError) {
  EXPECT_THAT(ParseScene(GetParam().yaml, ProjectFile("configs/scenes"), "bad.yaml"),
              StatusIs(GetParam().code, HasSubstr(GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSceneTest,
    ::testing::Values(
        BadScene{"unknown_key", "name: x\nelemnts: []\n", absl::StatusCode::kInvalidArgument,
                 "bad.yaml:2: unknown key 'elemnts'"},
        BadScene{"no_elements", "name: x\n", absl::StatusCode::kInvalidArgument,
                 "bad.yaml:1: missing required key 'elements'"},
        BadScene{"bad_type", "elements:\n  - {name: a, type: cone}\n",
                 absl::StatusCode::kInvalidArgument, "elements.a.type: unknown type 'cone'"},
        BadScene{"negative_size", "elements:\n  - {name: a, type: box, size: [1, -1, 1]}\n",
                 absl::StatusCode::kInvalidArgument, "elements.a.size: must be > 0"},
        BadScene{"nan_pose",
                 "elements:\n  - {name: a, type: sphere, radius: 1, xyz: [0, .nan, 0]}\n",
                 absl::StatusCode::kInvalidArgument,
                 "elements.a.xyz: expected a finite number, got '.nan'"},
        BadScene{"missing_radius", "elements:\n  - {name: a, type: cylinder, length: 1}\n",
                 absl::StatusCode::kInvalidArgument, "type cylinder needs 'radius'"},
        BadScene{"duplicate",
                 "elements:\n  - {name: a, type: sphere, radius: 1}\n  - {name: a, type: sphere, "
                 "radius: 1}\n",
                 absl::StatusCode::kInvalidArgument, "duplicate element name 'a'"},
        BadScene{"missing_mesh", "elements:\n  - {name: m, type: mesh, file: nothere.obj}\n",
                 absl::StatusCode::kNotFound, "nothere.obj"},
        BadScene{"missing_object", "elements:\n  - {name: o, type: object, config: nope.yaml}\n",
                 absl::StatusCode::kNotFound, "nope.yaml"},
        BadScene{"bad_object_joint",
                 "elements:\n  - {name: o, type: object, config: ../objects/fridge.yaml, joints: "
                 "{hinge: 1}}\n",
                 absl::StatusCode::kInvalidArgument, "'hinge' is not an actuated joint of fridge"},
        BadScene{"bad_bounds", "bounds: {min: [0, 0, 0], max: [1, 0, 1]}\nelements: []\n",
                 absl::StatusCode::kInvalidArgument, "bounds.max must exceed"},
        BadScene{"unknown_element_key",
                 "elements:\n  - {name: a, type: sphere, radius: 1, colour: red}\n",
                 absl::StatusCode::kInvalidArgument, "elements.a: unknown key 'colour'"}),
    [](const auto& info) { return info.param.name; });

TEST(SceneTest, RootedResolverRefusesElementFilesOutsideTheRoot) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("automoma_scene_rooted_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "root");
  fs::create_directories(dir / "outside");
  std::ofstream(dir / "outside/m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "root/m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "outside/o.urdf") << R"(<robot name="o"><link name="b"/></robot>)";
  std::ofstream(dir / "root/mesh.yaml")
      << "elements:\n  - {name: m, type: mesh, file: ../outside/m.obj}\n";
  std::ofstream(dir / "root/object.yaml")
      << "elements:\n  - {name: o, type: object, config: ../outside/o.urdf}\n";
  std::ofstream(dir / "root/ok.yaml") << "elements:\n  - {name: m, type: mesh, file: m.obj}\n";
  std::ofstream(dir / "outside/scene.yaml")
      << "elements:\n  - {name: m, type: mesh, file: ../root/m.obj}\n";
  const RootedFileResolver files({(dir / "root").string()});
  UrdfLoadOptions rooted;
  rooted.files = &files;
  EXPECT_OK(LoadScene((dir / "root/ok.yaml").string(), rooted).status());
  EXPECT_OK(LoadScene((dir / "root/mesh.yaml").string()).status());  // no resolver: as before
  EXPECT_THAT(
      LoadScene((dir / "root/mesh.yaml").string(), rooted).status(),
      StatusIs(absl::StatusCode::kPermissionDenied,
               AllOf(HasSubstr("mesh.yaml:2: elements.m.file: mesh file"), HasSubstr("m.obj"))));
  EXPECT_THAT(LoadScene((dir / "root/object.yaml").string(), rooted).status(),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("object config"), HasSubstr("o.urdf"))));
  EXPECT_THAT(LoadScene((dir / "outside/scene.yaml").string(), rooted).status(),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("scene file")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace automoma
