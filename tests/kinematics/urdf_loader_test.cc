// URDF loading: conversion, malformed files (error code + element + line),
// repaired flaws (warnings), and mesh resolution (relative, file://,
// package:// through roots, search paths and package.xml discovery).

#include "engine/kinematics/urdf_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <unistd.h>

#include "engine/kinematics/model.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::SharedAsset;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

// ---- Conversion -----------------------------------------------------------------

constexpr char kGoodUrdf[] = R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base">
    <collision name="body">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.2"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="1" ixy="0.1" ixz="0.2" iyy="2" iyz="0.3" izz="3"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="2.0" effort="10" velocity="3"/>
  </joint>
  <link name="arm">
    <visual><geometry><cylinder radius="0.05" length="0.5"/></geometry></visual>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="wheel" type="continuous">
    <parent link="arm"/>
    <child link="wheel_link"/>
    <axis xyz="0 0 2"/>
  </joint>
  <link name="wheel_link"/>
</robot>
)";

TEST(UrdfLoaderTest, ConvertsLinksJointsGeometryAndLimits) {
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfString(kGoodUrdf, ""));
  EXPECT_EQ(tree.name, "two_link");
  EXPECT_EQ(tree.root_link, "base");
  ASSERT_THAT(tree.links, SizeIs(3));
  EXPECT_EQ(tree.links[0].name, "base");
  EXPECT_EQ(tree.links[1].name, "arm");
  ASSERT_THAT(tree.joints, SizeIs(2));

  const LinkDescription& base = *tree.FindLink("base");
  ASSERT_THAT(base.collisions, SizeIs(1));
  EXPECT_EQ(base.collisions[0].name, "body");
  EXPECT_EQ(base.collisions[0].geometry.kind, Geometry::Kind::kBox);
  EXPECT_EQ(base.collisions[0].geometry.box_size, Eigen::Vector3d(0.4, 0.3, 0.2));
  EXPECT_EQ(base.collisions[0].X_LG.translation(), Eigen::Vector3d(0, 0, 0.1));
  ASSERT_TRUE(base.inertial.has_value());
  EXPECT_EQ(base.inertial->mass, 2.5);
  EXPECT_EQ(base.inertial->inertia(0, 2), 0.2);
  EXPECT_EQ(base.inertial->inertia(2, 0), 0.2);
  EXPECT_EQ(base.inertial->inertia(1, 2), 0.3);
  EXPECT_EQ(base.inertial->X_LI.translation(), Eigen::Vector3d(0.01, 0, 0));

  const LinkDescription& arm = *tree.FindLink("arm");
  ASSERT_THAT(arm.visuals, SizeIs(1));
  EXPECT_EQ(arm.visuals[0].geometry.kind, Geometry::Kind::kCylinder);
  EXPECT_EQ(arm.visuals[0].geometry.radius, 0.05);
  EXPECT_EQ(arm.visuals[0].geometry.length, 0.5);
  EXPECT_EQ(arm.collisions[0].geometry.kind, Geometry::Kind::kSphere);

  const JointDescription& shoulder = *tree.FindJoint("shoulder");
  EXPECT_EQ(shoulder.type, JointType::kRevolute);
  EXPECT_EQ(shoulder.parent_link, "base");
  EXPECT_EQ(shoulder.child_link, "arm");
  EXPECT_EQ(shoulder.axis, Eigen::Vector3d::UnitY());
  ASSERT_TRUE(shoulder.limits.has_value());
  EXPECT_EQ(shoulder.limits->lower, -1.5);
  EXPECT_EQ(shoulder.limits->upper, 2.0);
  EXPECT_EQ(shoulder.limits->velocity, 3.0);
  EXPECT_EQ(shoulder.limits->effort, 10.0);
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((shoulder.X_PJ.linear() - R).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(shoulder.X_PJ.translation(), Eigen::Vector3d(0.1, 0.2, 0.3));

  const JointDescription& wheel = *tree.FindJoint("wheel");
  EXPECT_EQ(wheel.type, JointType::kContinuous);
  ASSERT_TRUE(wheel.limits.has_value());
  EXPECT_EQ(wheel.limits->lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(wheel.limits->upper, std::numeric_limits<double>::infinity());
  // Non-unit axis: normalized, with a warning naming the element and line.
  EXPECT_EQ(wheel.axis, Eigen::Vector3d::UnitZ());
  EXPECT_THAT(tree.warnings,
              ElementsAre(AllOf(HasSubstr("joint 'wheel' (line 25)"), HasSubstr("<axis> (line 28)"),
                                HasSubstr("normalized"))));
  EXPECT_EQ(tree.ParentJoint("arm"), tree.FindJoint("shoulder"));
  EXPECT_EQ(tree.ParentJoint("base"), nullptr);
}

// A loaded tree is always a valid tree: CompileModel accepts it.
absl::Status CompileModelCheck(const KinematicTree& tree) { return CompileModel(tree).status(); }

// ---- Malformed URDFs ---------------------------------------------------------------

struct MalformedCase {
  std::string label;
  std::string urdf;
  std::vector<std::string> message_parts;  // each must appear in the message
};

// Two links a, b and one joint j (line 4) whose body is `joint_body` (lines 5..).
std::string WithJoint(const std::string& type, const std::string& joint_body) {
  return "<robot name=\"r\">\n"           // 1
         "  <link name=\"a\"/>\n"         // 2
         "  <link name=\"b\"/>\n"         // 3
         "  <joint name=\"j\" type=\"" +  // 4
         type +
         "\">\n" + joint_body + "  </joint>\n</robot>\n";
}
const std::string kParentChild =
    "    <parent link=\"a\"/>\n    <child link=\"b\"/>\n";  // lines 5, 6
const std::string kLimit = "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n";

std::vector<MalformedCase> MalformedCases() {
  return {
      {"not XML",
       "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n",
       {"<string>: not well-formed XML", "</robot> does not match <link> opened at line 2",
        "(line 3)"}},
      {"empty text", "", {"not well-formed XML: no root element"}},
      {"unquoted attribute",
       "<robot name=r>\n</robot>\n",
       {"not well-formed XML", "is not quoted", "(line 1)"}},
      {"root is not robot",
       "<?xml version=\"1.0\"?>\n<model name=\"m\"/>\n",
       {"not a URDF: the root element is <model> (line 2)"}},
      {"no links",
       "<robot name=\"r\">\n  <material name=\"m\"/>\n</robot>\n",
       {"<robot> (line 1) has no <link>"}},
      {"missing parent link",
       WithJoint("fixed", "    <parent link=\"ghost\"/>\n    <child link=\"b\"/>\n"),
       {"joint 'j' (line 4): parent link 'ghost' is not defined"}},
      {"missing child link",
       WithJoint("fixed", "    <parent link=\"a\"/>\n    <child link=\"nobody\"/>\n"),
       {"joint 'j' (line 4): child link 'nobody' is not defined"}},
      {"no parent element",
       WithJoint("fixed", "    <child link=\"b\"/>\n"),
       {"joint 'j' (line 4): no <parent link=...>"}},
      {"cycle",
       "<robot name=\"r\">\n"
       "  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <link name=\"c\"/>\n"
       "  <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"  // 5
       "  <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"  // 6
       "  <joint name=\"j3\" type=\"fixed\"><parent link=\"c\"/><child link=\"a\"/></joint>\n"  // 7
       "</robot>\n",
       {"kinematic cycle through", "joint 'j1' (line 5)", "joint 'j2' (line 6)",
        "joint 'j3' (line 7)"}},
      {"two parents",
       "<robot name=\"r\">\n"
       "  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <link name=\"c\"/>\n"
       "  <joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n"  // 5
       "  <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"  // 6
       "</robot>\n",
       {"joint 'j2' (line 6): link 'c' is already the child of joint 'j1' (line 5)"}},
      {"two roots",
       "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n</robot>\n",
       {"several root links", "link 'a' (line 2)", "link 'b' (line 3)"}},
      {"revolute without limit",
       WithJoint("revolute", kParentChild + "    <axis xyz=\"0 0 1\"/>\n"),
       {"joint 'j' (line 4): revolute joint without <limit>"}},
      {"prismatic without limit",
       WithJoint("prismatic", kParentChild),
       {"joint 'j' (line 4): prismatic joint without <limit>"}},
      {"limit without effort",
       WithJoint("revolute",
                 kParentChild + "    <limit lower=\"0\" upper=\"1\" velocity=\"1\"/>\n"),
       {"joint 'j' (line 4): <limit> (line 7): <limit> without 'effort'"}},
      {"NaN in origin",
       WithJoint("fixed", kParentChild + "    <origin xyz=\"nan 0 0\" rpy=\"0 0 0\"/>\n"),
       {"joint 'j' (line 4): <origin> (line 7): xyz=\"nan 0 0\": non-finite number"}},
      {"inf in limit",
       WithJoint(
           "revolute",
           kParentChild + "    <limit lower=\"0\" upper=\"inf\" effort=\"1\" velocity=\"1\"/>\n"),
       {"joint 'j' (line 4): <limit> (line 7): upper=\"inf\": non-finite number"}},
      {"NaN in geometry",
       "<robot name=\"r\">\n  <link name=\"a\">\n    <collision>\n      <geometry>\n"
       "        <box size=\"1 nan 1\"/>\n      </geometry>\n    </collision>\n  "
       "</link>\n</robot>\n",
       {"link 'a' (line 2): <box> (line 5): size=\"1 nan 1\": non-finite number"}},
      {"not a number",
       WithJoint("fixed", kParentChild + "    <origin xyz=\"1 two 3\"/>\n"),
       {"<origin> (line 7): xyz=\"1 two 3\": 'two' is not a number"}},
      {"wrong count",
       WithJoint("fixed", kParentChild + "    <origin xyz=\"1 2\"/>\n"),
       {"<origin> (line 7): xyz=\"1 2\": expected 3 numbers, found 2"}},
      {"floating joint",
       WithJoint("floating", kParentChild),
       {"joint 'j' (line 4): floating joints are not supported"}},
      {"planar joint",
       WithJoint("planar", kParentChild),
       {"joint 'j' (line 4): planar joints are not supported"}},
      {"unknown joint type",
       WithJoint("ball", kParentChild),
       {"joint 'j' (line 4): unknown joint type 'ball'"}},
      {"duplicate link",
       "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"a\"/>\n</robot>\n",
       {"link 'a' (line 3): duplicate link name (first defined at line 2)"}},
      {"mimic of unknown joint",
       WithJoint("revolute",
                 kParentChild + kLimit + "    <mimic joint=\"ghost\" multiplier=\"2\"/>\n"),
       {"joint 'j' (line 4): <mimic> (line 8): mimics joint 'ghost', which is not defined"}},
      {"zero axis",
       WithJoint("revolute", kParentChild + kLimit + "    <axis xyz=\"0 0 0\"/>\n"),
       {"joint 'j' (line 4): <axis> (line 8): zero joint axis"}},
      {"unknown geometry type",
       "<robot name=\"r\">\n  <link name=\"a\">\n    <collision>\n      <geometry>\n"
       "        <capsule radius=\"1\"/>\n      </geometry>\n    </collision>\n  "
       "</link>\n</robot>\n",
       {"link 'a' (line 2): <capsule> (line 5): unknown geometry type <capsule>"}},
      {"visual without geometry",
       "<robot name=\"r\">\n  <link name=\"a\">\n    <visual/>\n  </link>\n</robot>\n",
       {"link 'a' (line 2): <visual> (line 3): <visual> without <geometry>"}},
      {"mass without value",
       "<robot name=\"r\">\n  <link name=\"a\">\n    <inertial>\n      <mass/>\n"
       "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n    "
       "</inertial>\n  </link>\n</robot>\n",
       {"link 'a' (line 2): <mass> (line 4): <mass> without 'value'"}},
      // Rejected by urdfdom itself (not pre-checked): its message is captured.
      {"robot without a name",
       "<robot>\n  <link name=\"a\"/>\n</robot>\n",
       {"<string>: urdfdom rejected the URDF: No name given for the robot."}},
      {"lower above upper",
       WithJoint(
           "prismatic",
           kParentChild + "    <limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>\n"),
       {"joint 'j' (line 4): <limit> (line 7): lower limit 1 > upper limit -1"}},
  };
}

TEST(UrdfLoaderTest, MalformedUrdfsNameTheElementAndLine) {
  const std::vector<MalformedCase> cases = MalformedCases();
  ASSERT_GE(cases.size(), 10u);
  for (const MalformedCase& c : cases) {
    const absl::StatusOr<KinematicTree> result = LoadUrdfString(c.urdf, "");
    ASSERT_FALSE(result.ok()) << c.label;
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument)
        << c.label << ": " << result.status();
    for (const std::string& part : c.message_parts) {
      EXPECT_THAT(std::string(result.status().message()), HasSubstr(part)) << c.label;
    }
  }
}

// Robustness (run under ASan/UBSan too): every truncation and a set of random
// single-byte edits of a valid URDF either loads or returns InvalidArgument.
TEST(UrdfLoaderTest, TruncatedOrMutatedTextNeverCrashes) {
  const std::string good = kGoodUrdf;
  for (size_t n = 0; n < good.size(); ++n) {
    const absl::StatusOr<KinematicTree> r = LoadUrdfString(good.substr(0, n), "");
    // Only the complete document ends </robot>; the last newline is optional.
    if (n + 1 < good.size()) {
      EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << "prefix " << n;
    }
  }
  std::mt19937 rng(77);
  const std::string alphabet = "<>/=\"' a0.-,!?&;e";
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string text = good;
    text[std::uniform_int_distribution<size_t>(0, text.size() - 1)(rng)] =
        alphabet[std::uniform_int_distribution<size_t>(0, alphabet.size() - 1)(rng)];
    const absl::StatusOr<KinematicTree> r = LoadUrdfString(text, "");
    if (r.ok()) {
      ++loaded;
      EXPECT_OK(CompileModelCheck(*r));
    } else {
      ++rejected;
      EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

TEST(UrdfLoaderTest, FileErrorsStartWithTheFileName) {
  const fs::path dir = fs::temp_directory_path() / "automoma_urdf_loader_test_file";
  fs::create_directories(dir);
  const std::string path = (dir / "bad.urdf").string();
  std::ofstream(path) << WithJoint("floating", kParentChild);
  EXPECT_THAT(
      LoadUrdfFile(path),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr(path + ": joint 'j' (line 4): floating joints are not supported")));
  EXPECT_THAT(LoadUrdfFile((dir / "absent.urdf").string()),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("absent.urdf")));
  fs::remove_all(dir);
}

// ---- Repaired flaws ------------------------------------------------------------------

TEST(UrdfLoaderTest, CommasInScaleAreRepairedWithAWarning) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string path =
      SharedAsset("habitat_replicacad_test/kitchen_counter/kitchen_counter.urdf");
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfFile(path));
  // urdfdom alone would drop these visuals; after the repair they are there.
  const LinkDescription* body = tree.FindLink("body");
  ASSERT_NE(body, nullptr);
  ASSERT_THAT(body->visuals, SizeIs(1));
  EXPECT_EQ(body->visuals[0].geometry.kind, Geometry::Kind::kMesh);
  EXPECT_EQ(body->visuals[0].geometry.mesh_scale, Eigen::Vector3d::Ones());
  EXPECT_EQ(body->visuals[0].geometry.mesh_path,
            fs::path(SharedAsset("habitat_replicacad_test/kitchen_counter/kitchen_counter.glb"))
                .lexically_normal()
                .string());
  EXPECT_THAT(
      tree.warnings,
      Contains(AllOf(HasSubstr("kitchen_counter.urdf: link 'body' (line 10): <mesh> (line 20)"),
                     HasSubstr("scale=\"1, 1, 1\": commas in a number list read as spaces"))));
  int comma_warnings = 0;
  for (const std::string& w : tree.warnings)
    comma_warnings += w.find("commas") != std::string::npos;
  EXPECT_EQ(comma_warnings, 8);  // one per <mesh scale="1, 1, 1"> in the file
  EXPECT_EQ(tree.joints.size(), 8u);
}

// ---- Mesh resolution -------------------------------------------------------------------

class MeshResolutionTest : public ::testing::Test {
 protected:
  // ws/my_pkg/{package.xml, meshes/a.stl, urdf/}, ws/other_pkg/{package.xml, b.stl},
  // elsewhere/c.stl, roots/alt_pkg/meshes/a.stl
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("automoma_mesh_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    Write("ws/my_pkg/package.xml",
          "<?xml version=\"1.0\"?>\n<package format=\"2\">\n  <!-- <name>wrong</name> -->\n  "
          "<name> my_pkg </name>\n</package>\n");
    Write("ws/my_pkg/meshes/a.stl", "solid a\nendsolid a\n");
    Write("ws/other_pkg/package.xml", "<package><name>other_pkg</name></package>\n");
    Write("ws/other_pkg/b.stl", "solid b\nendsolid b\n");
    Write("elsewhere/c.stl", "solid c\nendsolid c\n");
    Write("roots/alt/meshes/a.stl", "solid alt\nendsolid alt\n");
    urdf_dir_ = root_ / "ws/my_pkg/urdf";
    fs::create_directories(urdf_dir_);
  }
  void TearDown() override { fs::remove_all(root_); }

  void Write(const std::string& relative, const std::string& text) {
    fs::create_directories((root_ / relative).parent_path());
    std::ofstream(root_ / relative) << text;
  }
  // A one-link URDF with one collision mesh per entry; the first <mesh> is on line 5.
  static std::string MeshUrdf(const std::vector<std::string>& uris) {
    std::string s = "<robot name=\"m\">\n  <link name=\"l\">\n";
    for (const std::string& u : uris) {
      s += "    <collision>\n      <geometry>\n        <mesh filename=\"" + u +
           "\"/>\n      </geometry>\n    </collision>\n";
    }
    return s + "  </link>\n</robot>\n";
  }
  std::string P(const std::string& relative) const {
    return (root_ / relative).lexically_normal().string();
  }

  fs::path root_;
  fs::path urdf_dir_;
};

TEST_F(MeshResolutionTest, RelativeFileAndPackageUris) {
  const std::string abs_c = P("elsewhere/c.stl");
  ASSERT_OK_AND_ASSIGN(
      const KinematicTree tree,
      LoadUrdfString(MeshUrdf({"../meshes/a.stl", "file://" + abs_c, abs_c,
                               "package://my_pkg/meshes/a.stl", "package://other_pkg/b.stl"}),
                     urdf_dir_.string()));
  const auto& c = tree.FindLink("l")->collisions;
  ASSERT_THAT(c, SizeIs(5));
  EXPECT_EQ(c[0].geometry.mesh_path, P("ws/my_pkg/meshes/a.stl"));  // relative to the URDF's folder
  EXPECT_EQ(c[0].geometry.mesh_uri, "../meshes/a.stl");
  EXPECT_EQ(c[1].geometry.mesh_path, abs_c);                        // file://
  EXPECT_EQ(c[2].geometry.mesh_path, abs_c);                        // absolute
  EXPECT_EQ(c[3].geometry.mesh_path, P("ws/my_pkg/meshes/a.stl"));  // package.xml of an ancestor
  EXPECT_EQ(c[4].geometry.mesh_path, P("ws/other_pkg/b.stl"));      // ancestor/NAME/package.xml
  EXPECT_THAT(tree.warnings, IsEmpty());
}

TEST_F(MeshResolutionTest, PackageRootsAndSearchPathsComeFirst) {
  UrdfLoadOptions options;
  options.package_roots["my_pkg"] = P("roots/alt");
  ASSERT_OK_AND_ASSIGN(
      KinematicTree tree,
      LoadUrdfString(MeshUrdf({"package://my_pkg/meshes/a.stl"}), urdf_dir_.string(), options));
  EXPECT_EQ(tree.FindLink("l")->collisions[0].geometry.mesh_path, P("roots/alt/meshes/a.stl"));

  UrdfLoadOptions search;
  search.package_search_paths = {P("ws")};
  search.discover_packages = false;
  ASSERT_OK_AND_ASSIGN(tree, LoadUrdfString(MeshUrdf({"package://other_pkg/b.stl"}), "", search));
  EXPECT_EQ(tree.FindLink("l")->collisions[0].geometry.mesh_path, P("ws/other_pkg/b.stl"));
}

TEST_F(MeshResolutionTest, UnknownPackageIsNotFoundNamingThePackage) {
  EXPECT_THAT(
      LoadUrdfString(MeshUrdf({"package://nope_pkg/x.stl"}), urdf_dir_.string()),
      StatusIs(absl::StatusCode::kNotFound, AllOf(HasSubstr("link 'l' (line 2): <mesh> (line 5)"),
                                                  HasSubstr("package://nope_pkg/x.stl"),
                                                  HasSubstr("unknown package 'nope_pkg'"))));
  UrdfLoadOptions no_discovery;
  no_discovery.discover_packages = false;
  EXPECT_THAT(
      LoadUrdfString(MeshUrdf({"package://my_pkg/meshes/a.stl"}), urdf_dir_.string(), no_discovery),
      StatusIs(absl::StatusCode::kNotFound, HasSubstr("unknown package 'my_pkg'")));
}

TEST_F(MeshResolutionTest, MissingMeshFileErrorsOrWarns) {
  const std::string urdf = MeshUrdf({"../meshes/a.stl", "../meshes/missing.stl"});
  EXPECT_THAT(LoadUrdfString(urdf, urdf_dir_.string()),
              StatusIs(absl::StatusCode::kNotFound,
                       AllOf(HasSubstr("<mesh> (line 10)"),
                             HasSubstr("mesh file '" + P("ws/my_pkg/meshes/missing.stl") +
                                       "' does not exist"))));
  UrdfLoadOptions warn;
  warn.missing_mesh = MissingMeshPolicy::kWarn;
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfString(urdf, urdf_dir_.string(), warn));
  EXPECT_EQ(tree.FindLink("l")->collisions[1].geometry.mesh_path, "");
  EXPECT_EQ(tree.FindLink("l")->collisions[1].geometry.mesh_uri, "../meshes/missing.stl");
  EXPECT_THAT(tree.warnings,
              ElementsAre(AllOf(HasSubstr("<mesh> (line 10)"), HasSubstr("missing.stl"))));
  UrdfLoadOptions ignore;
  ignore.missing_mesh = MissingMeshPolicy::kIgnore;
  ASSERT_OK_AND_ASSIGN(const KinematicTree quiet, LoadUrdfString(urdf, urdf_dir_.string(), ignore));
  EXPECT_THAT(quiet.warnings, IsEmpty());
}

TEST(ResolveMeshUriTest, RejectsWhatCannotBeResolved) {
  EXPECT_THAT(ResolveMeshUri("meshes/a.stl", ""),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("relative mesh path 'meshes/a.stl' but no base folder")));
  EXPECT_THAT(ResolveMeshUri("http://example.com/a.stl", "/tmp"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unsupported URI scheme")));
  EXPECT_THAT(ResolveMeshUri("", "/tmp"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("empty")));
  EXPECT_THAT(ResolveMeshUri("package:///a.stl", "/tmp"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("without a package name")));
  ASSERT_OK_AND_ASSIGN(const std::string p, ResolveMeshUri("file:///x/../y/a.stl", ""));
  EXPECT_EQ(p, "/y/a.stl");
}

TEST(SharedAssetMeshTest, PackageAndRelativePathsOfTheSharedAssets) {
  SKIP_WITHOUT_SHARED_ASSETS();
  // panda_moveit_resources: package:// found by walking up to its package.xml.
  // Its visual .dae files were not copied: by default that is NotFound naming the file.
  const std::string moveit =
      SharedAsset("panda_moveit_resources/moveit_resources_panda_description/urdf/panda.urdf");
  EXPECT_THAT(
      LoadUrdfFile(moveit),
      StatusIs(
          absl::StatusCode::kNotFound,
          AllOf(HasSubstr("package://moveit_resources_panda_description/meshes/visual/link0.dae"),
                HasSubstr("meshes/visual/link0.dae' does not exist"))));
  UrdfLoadOptions no_visuals;
  no_visuals.load_visuals = false;
  ASSERT_OK_AND_ASSIGN(KinematicTree tree, LoadUrdfFile(moveit, no_visuals));
  EXPECT_THAT(tree.warnings, IsEmpty());
  EXPECT_EQ(tree.FindLink("panda_link0")->collisions[0].geometry.mesh_path,
            fs::path(SharedAsset("panda_moveit_resources/moveit_resources_panda_description/meshes/"
                                 "collision/link0.stl"))
                .lexically_normal()
                .string());
  EXPECT_THAT(tree.FindLink("panda_link0")->visuals, IsEmpty());

  // franka_panda_curobo: relative paths.
  ASSERT_OK_AND_ASSIGN(
      tree, LoadUrdfFile(SharedAsset("franka_panda_curobo/franka_panda.urdf"), no_visuals));
  EXPECT_EQ(tree.FindLink("panda_link3")->collisions[0].geometry.mesh_path,
            fs::path(SharedAsset("franka_panda_curobo/meshes/collision/link3.obj"))
                .lexically_normal()
                .string());

  // summit_xls: package://robotnik_sensors is a sibling package of summit_xl_description.
  UrdfLoadOptions warn;
  warn.missing_mesh = MissingMeshPolicy::kWarn;
  ASSERT_OK_AND_ASSIGN(
      tree, LoadUrdfFile(
                SharedAsset("summit_xls_robotnik/summit_xl_description/robots/summit_xls_std.urdf"),
                warn));
  bool found_sensor = false;
  for (const LinkDescription& l : tree.links) {
    for (const GeometryInstance& g : l.collisions) {
      if (g.geometry.mesh_uri == "package://robotnik_sensors/meshes/sick_s300.dae") {
        found_sensor = true;
        EXPECT_EQ(g.geometry.mesh_path,
                  fs::path(SharedAsset("summit_xls_robotnik/robotnik_sensors/meshes/sick_s300.dae"))
                      .lexically_normal()
                      .string());
      }
    }
  }
  EXPECT_TRUE(found_sensor);

  // sektion cabinet: every package://sektion_cabinet_model mesh resolves and exists.
  ASSERT_OK_AND_ASSIGN(
      tree, LoadUrdfFile(SharedAsset(
                "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet_2.urdf")));
  EXPECT_THAT(tree.warnings, IsEmpty());
}

}  // namespace
}  // namespace automoma
