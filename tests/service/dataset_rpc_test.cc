// GenerateDataset over a real socket: a one-unit job streams progress and a
// final message, writes its manifest and episode file in the requested
// folder, refuses a second run without resume, resumes, and holds the job,
// its files and the output folder to the asset roots. The output folder
// (issue #14): a folder locked by another job is FAILED_PRECONDITION, a
// manifest.json link is refused without echoing its target, a folder swapped
// for a link mid-job gets nothing outside, and jobs beyond
// max_concurrent_jobs are RESOURCE_EXHAUSTED.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "client/client.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"
#include "tests/service/server_process.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::ServerProcess;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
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

// A job on the wall cabinet: `grasps` × `tasks` units (open_door, then
// close_part, half_open), `items` trajectories each.
std::string CabinetJob(const fs::path& default_out, int grasps, int tasks, int items) {
  const char* grasp_names[] = {"front_center", "front_upper", "front_lower"};
  const char* task_lines[] = {
      "      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}\n",
      "      - {name: close_part, start: {door_joint: 0.6}, goal: {door_joint: 0.2}}\n",
      "      - {name: half_open, start: {door_joint: 0.2}, goal: {door_joint: 0.8}}\n"};
  std::string job = "name: rpc_test\nrobot: " + ProjectFile("configs/robots/summit_franka.yaml") +
                    "\nscenes: [" + ProjectFile("configs/scenes/kitchen_basic.yaml") +
                    "]\nobjects:\n  - element: wall_cabinet\n    grasps: [";
  for (int g = 0; g < grasps; ++g) job += std::string(g ? ", " : "") + grasp_names[g];
  job += "]\n    tasks:\n";
  for (int t = 0; t < tasks; ++t) job += task_lines[t];
  job += "trajectories_per_unit: " + std::to_string(items) +
         "\nik: {seeds: 32, clusters: 2}\nseed: 3\noutput: {dir: " + default_out.string() +
         ", format: hdf5}\n";
  return job;
}

int CountEntries(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

class DatasetOutputRpcTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(outside_.path() / "empty");
    std::ofstream(outside_.path() / "secret") << "SECRET";
  }

  // A server allowed only `root_` (and configs/); `max_jobs` > 0 sets
  // --max-concurrent-jobs (else the config's).
  std::unique_ptr<ServerProcess> Start(int max_jobs = 0) {
    std::vector<std::string> args = {"--config",     ProjectFile("configs/server.yaml"),
                                     "--asset-root", ProjectFile("configs"),
                                     "--asset-root", root_.string()};
    if (max_jobs > 0) {
      args.push_back("--max-concurrent-jobs");
      args.push_back(std::to_string(max_jobs));
    }
    return std::make_unique<ServerProcess>(args);
  }

  v1::GenerateDatasetRequest Request(const std::string& out, int grasps = 1, int tasks = 1,
                                     int items = 1) const {
    v1::GenerateDatasetRequest request;
    request.mutable_job()->set_inline_text(CabinetJob(root_ / "default", grasps, tasks, items));
    request.set_output_dir((root_ / out).string());
    return request;
  }

  const ::automoma::testing::TempDir dir_{"automoma_dataset_out_rpc"};
  const fs::path root_ = dir_ / "root";
  const ::automoma::testing::TempDir outside_{"automoma_dataset_outside"};  // not a root
};

TEST_F(DatasetOutputRpcTest, FolderLockedByAnotherJobIsFailedPrecondition) {
  fs::create_directories(root_ / "locked");
  auto server = Start();
  ASSERT_TRUE(server->started()) << server->error();
  Client client(ClientOptions{.address = server->grpc_address(), .deadline_s = 300});
  // Another job's lock (what RunJob takes: flock on the folder), e.g. an
  // `automoma generate` process writing there.
  const int fd = ::open((root_ / "locked").c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  v1::GenerateDatasetRequest request = Request("locked");
  request.set_resume(true);
  const Streamed refused = Generate(client, request);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
      << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr("in use by another job"));
  EXPECT_FALSE(fs::exists(root_ / "locked" / "manifest.json"));
  ::close(fd);
}

TEST_F(DatasetOutputRpcTest, ManifestLinkIsRefusedWithoutEchoingItsTarget) {
  fs::create_directories(root_ / "linked");
  fs::create_symlink(outside_.path() / "secret", root_ / "linked" / "manifest.json");
  auto server = Start();
  ASSERT_TRUE(server->started()) << server->error();
  Client client(ClientOptions{.address = server->grpc_address(), .deadline_s = 300});
  for (const bool resume : {true, false}) {
    v1::GenerateDatasetRequest request = Request("linked");
    request.set_resume(resume);
    const Streamed refused = Generate(client, request);
    EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION)
        << refused.status.error_message();
    EXPECT_THAT(refused.status.error_message(),
                AllOf(HasSubstr("manifest.json"), HasSubstr("symbolic link"),
                      Not(HasSubstr("SECRET")), Not(HasSubstr("'S'"))));
  }
  std::ifstream in(outside_.path() / "secret");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "SECRET");
}

TEST_F(DatasetOutputRpcTest, JobsBeyondTheLimitAreRefusedAndASwappedFolderGetsNothingOutside) {
  fs::create_directories(root_);
  auto server = Start(1);
  ASSERT_TRUE(server->started()) << server->error();
  Client client(ClientOptions{.address = server->grpc_address(), .deadline_s = 300});

  // A long job (6 units): while it runs, a second one is refused at once.
  grpc::ClientContext long_context;
  long_context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  auto long_job = client.stub().GenerateDataset(&long_context, Request("long", 3, 2, 2));
  v1::DatasetProgress first;
  ASSERT_TRUE(long_job->Read(&first)) << long_job->Finish().error_message() << server->Stderr();
  ASSERT_FALSE(first.finished());
  const Streamed refused = Generate(client, Request("other"));
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr("max_concurrent_jobs = 1"));
  EXPECT_FALSE(fs::exists(root_ / "other" / "manifest.json"));

  // The running job's folder swapped for a link out of the roots: the job
  // keeps writing into the folder it opened.
  fs::rename(root_ / "long", root_ / "long_moved");
  fs::create_directory_symlink(outside_.path() / "empty", root_ / "long");
  int messages = 1;
  for (v1::DatasetProgress m; messages < 3 && long_job->Read(&m);) ++messages;
  long_context.TryCancel();
  for (v1::DatasetProgress m; long_job->Read(&m);) {
  }
  long_job->Finish();
  EXPECT_EQ(CountEntries(outside_.path() / "empty"), 0) << "files followed the swapped path";
  EXPECT_TRUE(fs::exists(root_ / "long_moved" / "manifest.json"));

  // The slot is given back when the job ends (it may take a moment to stop).
  grpc::Status status;
  for (int attempt = 0; attempt < 60; ++attempt) {
    status = Generate(client, Request("after")).status;
    if (status.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST(DatasetJobLimitTest, MaxConcurrentJobsOutsideItsRangeIsAConfigError) {
  for (const char* bad : {"0", "65"}) {
    const ::automoma::testing::RunResult run = ::automoma::testing::RunServerToExit(
        {"--listen", "127.0.0.1:0", "--metrics", "off", "--max-concurrent-jobs", bad});
    EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
    EXPECT_THAT(run.stderr_text,
                HasSubstr(std::string("--max-concurrent-jobs: ") + bad + " is out of range [1, 64]"));
  }
  const ::automoma::testing::TempDir dir("automoma_job_limit");
  std::ofstream(dir / "server.yaml") << "max_concurrent_jobs: 100\n";
  const ::automoma::testing::RunResult run = ::automoma::testing::RunServerToExit(
      {"--config", (dir / "server.yaml").string(), "--listen", "127.0.0.1:0", "--metrics", "off"});
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  EXPECT_THAT(run.stderr_text, HasSubstr("max_concurrent_jobs"));
  EXPECT_THAT(run.stderr_text, HasSubstr("100 is out of range [1, 64]"));
}

}  // namespace
}  // namespace automoma
