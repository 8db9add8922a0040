// The sandbox, through ServerCore in-process: every file a request or a
// dataset job makes the server open goes through the asset policy, wherever
// it is named (a robot config's URDF, base_urdf/arm_urdf, package roots, a
// mesh in a URDF or a scene, an SRDF, a job's robot and scenes), and paths
// outside the roots all get one answer (no existence oracle, no disclosure
// of the server's own paths).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "server/server_core.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma::server {
namespace {

using ::automoma::testing::FileText;

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;

AssetRequest At(const std::string& path) {
  AssetRequest request;
  request.path = path;
  return request;
}

// The sandbox: files named from inside an asset root that lie outside it are
// refused wherever they are named (a robot config's URDF, a mesh in a URDF, a
// job's robot), not only the keys that look like paths.
class SandboxTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerConfig config;
    config.asset_roots = {root_.string()};
    config.worker_threads = 1;
    core_ = std::make_unique<ServerCore>(config);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (root_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string WriteOutside(const std::string& name, const std::string& text) {
    const std::string path = (outside_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // A job inside the root on robot.yaml and scene.yaml (written by the test).
  std::string WriteJob() {
    return Write("job.yaml",
                 "name: escape\nrobot: robot.yaml\nscenes: [scene.yaml]\nobjects:\n"
                 "  - element: cabinet\n    grasps: [front_center]\n    tasks:\n"
                 "      - {name: open, start: {door_joint: 0.0}, goal: {door_joint: 1.0}}\n"
                 "trajectories_per_unit: 1\noutput: {dir: out}\n");
  }
  testing::TempDir root_{"automoma_sandbox"};
  testing::TempDir outside_{"automoma_outside"};
  std::unique_ptr<ServerCore> core_;
};

TEST_F(SandboxTest, ARobotConfigInsideNamingAUrdfOutsideIsRefused) {
  // lifter7's own config, its URDF named by the absolute path outside the root.
  std::string text = FileText(ProjectFile("configs/robots/lifter7.yaml"));
  const std::string key = "urdf: lifter7.urdf";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "urdf: " + ProjectFile("configs/robots/lifter7.urdf"));
  const std::string yaml = Write("robot.yaml", text);
  const auto loaded = core_->LoadRobot(At(yaml));
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kPermissionDenied) << loaded.status();
  EXPECT_NE(loaded.status().message().find("lifter7.urdf"), std::string_view::npos)
      << loaded.status();
  // The same config as inline text is refused the same way.
  const auto inline_robot = core_->LoadRobot([&] {
    AssetRequest request;
    request.inline_text = text;
    return request;
  }());
  EXPECT_EQ(inline_robot.status().code(), absl::StatusCode::kPermissionDenied)
      << inline_robot.status();
}

TEST_F(SandboxTest, AMeshOutsideIsRefusedEvenFromAUrdfInside) {
  const std::string outside_mesh =
      (std::filesystem::temp_directory_path() / "automoma_outside_mesh.stl").string();
  std::ofstream(outside_mesh) << "solid x\nendsolid x\n";
  const std::string urdf = Write("box.urdf",
                                 "<robot name=\"box\"><link name=\"base\"><collision><geometry>"
                                 "<mesh filename=\"" +
                                     outside_mesh +
                                     "\"/></geometry></collision>"
                                     "</link></robot>");
  const auto loaded = core_->LoadObject(At(urdf));
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kPermissionDenied) << loaded.status();
  std::filesystem::remove(outside_mesh);
}

TEST_F(SandboxTest, AJobInsideNamingARobotOutsideIsRefused) {
  const std::string job =
      Write("job.yaml", "name: escape\nrobot: " + ProjectFile("configs/robots/summit_franka.yaml") +
                            "\nscenes: [" + ProjectFile("configs/scenes/kitchen_basic.yaml") +
                            "]\nobjects:\n  - element: wall_cabinet\n    grasps: [front_center]\n"
                            "    tasks:\n      - {name: open, start: {door_joint: 0.0}, "
                            "goal: {door_joint: 1.0}}\ntrajectories_per_unit: 1\noutput: {dir: " +
                            (root_ / "out").string() + "}\n");
  const auto prepared = core_->PrepareDatasetJob(At(job), "", 0);
  EXPECT_EQ(prepared.status().code(), absl::StatusCode::kPermissionDenied) << prepared.status();
  EXPECT_NE(prepared.status().message().find("summit_franka.yaml"), std::string_view::npos)
      << prepared.status();
  // And an output folder outside the roots.
  const auto out = core_->PrepareDatasetJob(At(job), "/tmp/automoma_escape_out", 0);
  EXPECT_EQ(out.status().code(), absl::StatusCode::kPermissionDenied) << out.status();
}

// A key that does not look like a path: the old checker only followed
// urdf/config/file keys, so a job's robot could open an SRDF anywhere.
TEST_F(SandboxTest, AJobsRobotNamingAnSrdfOutsideIsRefused) {
  std::ifstream urdf_in(ProjectFile("configs/robots/lifter7.urdf"));
  Write("lifter7.urdf",
        std::string((std::istreambuf_iterator<char>(urdf_in)), std::istreambuf_iterator<char>()));
  std::ifstream yaml_in(ProjectFile("configs/robots/lifter7.yaml"));
  std::string yaml((std::istreambuf_iterator<char>(yaml_in)), std::istreambuf_iterator<char>());
  const std::string outside_srdf =
      (std::filesystem::temp_directory_path() / "automoma_outside.srdf").string();
  std::ofstream(outside_srdf) << "<robot name=\"lifter7\"></robot>\n";
  Write("robot.yaml", yaml + "\nsrdf: " + outside_srdf + "\n");
  const std::string job =
      Write("job.yaml",
            "name: escape\nrobot: robot.yaml\nscenes: [scene.yaml]\nobjects:\n"
            "  - element: cabinet\n    grasps: [front_center]\n    tasks:\n"
            "      - {name: open, start: {door_joint: 0.0}, goal: {door_joint: 1.0}}\n"
            "trajectories_per_unit: 1\noutput: {dir: out}\n");
  const auto prepared = core_->PrepareDatasetJob(At(job), "", 0);
  EXPECT_EQ(prepared.status().code(), absl::StatusCode::kPermissionDenied) << prepared.status();
  EXPECT_NE(prepared.status().message().find("automoma_outside.srdf"), std::string_view::npos)
      << prepared.status();
  // The robot config on its own too.
  const auto robot = core_->LoadRobot(At((root_ / "robot.yaml").string()));
  EXPECT_EQ(robot.status().code(), absl::StatusCode::kPermissionDenied) << robot.status();
  std::filesystem::remove(outside_srdf);
}

// base_urdf / arm_urdf: the keys the old job checker did not follow.
TEST_F(SandboxTest, AJobsRobotWithBaseOrArmUrdfOutsideIsRefused) {
  const std::string urdf = FileText(ProjectFile("configs/robots/lifter7.urdf"));
  Write("arm.urdf", urdf);
  const std::string outside_urdf = WriteOutside("base.urdf", urdf);
  Write("scene.yaml", "name: s\nbounds: {min: [-1, -1, 0], max: [1, 1, 1]}\nelements: []\n");
  const std::string job = WriteJob();
  for (const auto& [base, arm] : {std::pair{outside_urdf, std::string("arm.urdf")},
                                  std::pair{std::string("arm.urdf"), outside_urdf}}) {
    Write("robot.yaml", "name: split\nbase_urdf: " + base + "\narm_urdf: " + arm +
                            "\nmount: {parent_link: base_link}\nbase_link: base_link\n"
                            "end_effector_link: tool0\n");
    const auto prepared = core_->PrepareDatasetJob(At(job), "", 0);
    EXPECT_EQ(prepared.status().code(), absl::StatusCode::kPermissionDenied) << prepared.status();
    EXPECT_NE(prepared.status().message().find("base.urdf"), std::string_view::npos)
        << prepared.status();
    const auto robot = core_->LoadRobot(At((root_ / "robot.yaml").string()));
    EXPECT_EQ(robot.status().code(), absl::StatusCode::kPermissionDenied) << robot.status();
  }
}

// A package root outside: the meshes it would supply are refused.
TEST_F(SandboxTest, ARobotsPackageRootOutsideIsRefused) {
  fs::create_directories(outside_.path() / "pkg" / "meshes");
  WriteOutside("pkg/package.xml", "<package><name>pkg</name></package>\n");
  WriteOutside("pkg/meshes/m.stl", "solid x\nendsolid x\n");
  Write("r.urdf",
        "<robot name=\"r\"><link name=\"base\"><collision><geometry><mesh "
        "filename=\"package://pkg/meshes/m.stl\"/></geometry></collision></link></robot>");
  Write("robot.yaml",
        "name: r\nurdf: r.urdf\npackage_roots: {pkg: " + (outside_.path() / "pkg").string() +
            "}\nbase_link: base\nend_effector_link: base\n");
  const auto robot = core_->LoadRobot(At((root_ / "robot.yaml").string()));
  EXPECT_EQ(robot.status().code(), absl::StatusCode::kPermissionDenied) << robot.status();
  // The same through a job.
  Write("scene.yaml", "name: s\nbounds: {min: [-1, -1, 0], max: [1, 1, 1]}\nelements: []\n");
  const auto prepared = core_->PrepareDatasetJob(At(WriteJob()), "", 0);
  EXPECT_EQ(prepared.status().code(), absl::StatusCode::kPermissionDenied) << prepared.status();
}

// A job's scene naming a mesh outside.
TEST_F(SandboxTest, AJobsSceneMeshOutsideIsRefused) {
  Write("robot.yaml", FileText(ProjectFile("configs/robots/lifter7.yaml")));
  Write("lifter7.urdf", FileText(ProjectFile("configs/robots/lifter7.urdf")));
  const std::string mesh = WriteOutside("wall.stl", "solid x\nendsolid x\n");
  Write("scene.yaml",
        "name: s\nbounds: {min: [-1, -1, 0], max: [1, 1, 1]}\nelements:\n"
        "  - {name: wall, type: mesh, file: " +
            mesh + ", xyz: [0, 0, 0]}\n");
  const auto prepared = core_->PrepareDatasetJob(At(WriteJob()), "", 0);
  EXPECT_EQ(prepared.status().code(), absl::StatusCode::kPermissionDenied) << prepared.status();
  const auto scene = core_->LoadScene(At((root_ / "scene.yaml").string()), 0.1);
  EXPECT_EQ(scene.status().code(), absl::StatusCode::kPermissionDenied) << scene.status();
}

// Defect 5 of issue 14: a missing mesh outside the roots answered NOT_FOUND,
// an existing one PERMISSION_DENIED. Now both (and a symlink inside pointing
// to either) get the same code and message, and no server path outside the
// roots appears in it.
TEST_F(SandboxTest, OutsideMeshesGiveOneAnswerWhetherOrNotTheyExist) {
  const std::string existing = WriteOutside("exists.stl", "solid x\nendsolid x\n");
  const std::string missing = (outside_.path() / "exists_not.stl").string();
  fs::create_symlink(existing, root_.path() / "link_existing.stl");
  fs::create_symlink(missing, root_.path() / "link_missing.stl");
  const auto answer = [&](const std::string& mesh, const std::string& shown, bool via_link) {
    const std::string urdf =
        "<robot name=\"box\"><link name=\"base\"><collision><geometry>"
        "<mesh filename=\"" +
        mesh + "\"/></geometry></collision></link></robot>";
    const auto loaded = core_->LoadObject(At(Write("box.urdf", urdf)));
    std::string message(loaded.status().message());
    EXPECT_EQ(loaded.status().code(), absl::StatusCode::kPermissionDenied) << message;
    if (via_link) {
      EXPECT_EQ(message.find(outside_.string()), std::string::npos)
          << "a link target outside the roots is disclosed: " << message;
    }
    while (message.find(shown) != std::string::npos) {
      message.replace(message.find(shown), shown.size(), "MESH");
    }
    return message;
  };
  const std::string reference = answer(existing, existing, false);
  EXPECT_EQ(answer(missing, missing, false), reference);
  const std::string link_existing = (root_.path() / "link_existing.stl").string();
  const std::string link_missing = (root_.path() / "link_missing.stl").string();
  EXPECT_EQ(answer(link_existing, link_existing, true), answer(link_missing, link_missing, true));
}

}  // namespace
}  // namespace automoma::server
