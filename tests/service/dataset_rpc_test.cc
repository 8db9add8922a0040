// GenerateDataset over a real socket: a one-unit job streams progress and a
// final message, writes its manifest and episode file in the requested
// folder, refuses a second run without resume, resumes, and holds the job,
// its files and the output folder to the asset roots.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "client/client.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::ServerProcess;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Streamed {
  std::vector<v1::DatasetProgress> messages;
  grpc::Status status;
};

Streamed Generate(Client& client, const v1::GenerateDatasetRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  Streamed out;
  auto reader = client.stub().GenerateDataset(&context, request);
  for (v1::DatasetProgress m; reader->Read(&m);) out.messages.push_back(m);
  out.status = reader->Finish();
  return out;
}

TEST(DatasetRpcTest, OneUnitJobStreamsProgressWritesFilesAndResumes) {
  const ::automoma::testing::TempDir dir("automoma_dataset_rpc");
  const fs::path& root = dir.path();
  ServerProcess server({"--config", ProjectFile("configs/server.yaml"), "--asset-root",
                        ProjectFile("configs"), "--asset-root", root.string()});
  ASSERT_TRUE(server.started()) << server.error();
  Client client(ClientOptions{.address = server.grpc_address(), .deadline_s = 300});

  const std::string job =
      "name: rpc_test\n"
      "robot: " +
      ProjectFile("configs/robots/summit_franka.yaml") +
      "\n"
      "scenes: [" +
      ProjectFile("configs/scenes/kitchen_basic.yaml") +
      "]\n"
      "objects:\n"
      "  - element: wall_cabinet\n"
      "    grasps: [front_center]\n"
      "    tasks:\n"
      "      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}\n"
      "trajectories_per_unit: 1\n"
      "ik: {seeds: 32, clusters: 2}\n"
      "seed: 3\n"
      "output: {dir: " +
      (root / "job_default").string() + ", format: hdf5}\n";
  v1::GenerateDatasetRequest request;
  request.mutable_job()->set_inline_text(job);
  request.set_output_dir((root / "out").string());
  const Streamed first = Generate(client, request);
  ASSERT_TRUE(first.status.ok()) << first.status.error_message() << "\n" << server.Stderr();
  ASSERT_GE(first.messages.size(), 1u);
  const v1::DatasetProgress& last = first.messages.back();
  EXPECT_TRUE(last.finished());
  EXPECT_EQ(last.units_total(), 1u);
  EXPECT_EQ(last.units_done(), 1u);
  EXPECT_EQ(last.attempted_trajectories(), 1u);
  ASSERT_EQ(last.output_files_size(), 1);
  EXPECT_TRUE(fs::exists(last.output_files(0))) << last.output_files(0);
  EXPECT_EQ(fs::path(last.output_files(0)).parent_path(), root / "out");
  int episode_files = 0;
  for (const auto& entry : fs::directory_iterator(root / "out")) {
    episode_files += entry.path().extension() == ".hdf5" || entry.path().extension() == ".h5";
  }
  EXPECT_EQ(episode_files, 1);

  // Again without resume: the folder holds a manifest.
  const Streamed again = Generate(client, request);
  EXPECT_EQ(again.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
      << again.status.error_message();
  request.set_resume(true);
  const Streamed resumed = Generate(client, request);
  ASSERT_TRUE(resumed.status.ok()) << resumed.status.error_message();
  EXPECT_TRUE(resumed.messages.back().finished());
  EXPECT_EQ(resumed.messages.back().valid_trajectories(), last.valid_trajectories());

  // Asset roots: the job file, the files it names and the output folder.
  v1::GenerateDatasetRequest escape = request;
  escape.mutable_job()->set_path("/etc/passwd");
  EXPECT_EQ(Generate(client, escape).status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  escape = request;
  escape.set_output_dir("/var/tmp/automoma_out");
  const Streamed out_escape = Generate(client, escape);
  EXPECT_EQ(out_escape.status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(out_escape.status.error_message(), HasSubstr("output folder"));
  escape = request;
  std::string bad_robot = job;
  bad_robot.replace(bad_robot.find(ProjectFile("configs/robots/summit_franka.yaml")),
                    ProjectFile("configs/robots/summit_franka.yaml").size(), "/etc/hostname");
  escape.mutable_job()->set_inline_text(bad_robot);
  EXPECT_EQ(Generate(client, escape).status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  escape.mutable_job()->set_inline_text("name: x\nunknown_key: 1\n");
  EXPECT_EQ(Generate(client, escape).status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  escape.clear_job();
  const Streamed empty = Generate(client, escape);
  EXPECT_EQ(empty.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(empty.status.error_message(), HasSubstr("job is empty"));
  ASSERT_OK_AND_ASSIGN(HealthState health, client.CheckHealth());
  EXPECT_EQ(health, HealthState::kServing);
}

}  // namespace
}  // namespace automoma
