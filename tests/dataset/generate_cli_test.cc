// `automoma generate --local` as a child process: an uninterrupted run, a run
// killed with SIGKILL mid-job and resumed, compared file by file (C++ reader
// and an independent h5py + hashlib check).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/common/sha256.h"
#include "engine/dataset/episode_file.h"
#include "engine/dataset/manifest.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::ProjectFile;
using ::testing::HasSubstr;

const std::string kCli = std::string(AUTOMOMA_BINARY_DIR) + "/bin/automoma";

// 12 units (6 grasps × 2 tasks) × 4 items.
std::string JobText(const std::string& goal = "1.2") {
  return absl::StrCat(
      "name: cli_test\nrobot: ", ProjectFile("configs/robots/summit_franka.yaml"), "\nscenes: [",
      ProjectFile("configs/scenes/kitchen_basic.yaml"),
      "]\nobjects:\n  - element: wall_cabinet\n    tasks:\n"
      "      - {name: open, start: {door_joint: 0.0}, goal: {door_joint: ",
      goal,
      "}}\n      - {name: close, start: {door_joint: 1.0}, goal: {door_joint: 0.1}}\n"
      "trajectories_per_unit: 4\nvalidation: {max_position_drift: 100, max_rotation_drift: 4}\n"
      "seed: 3\noutput: {dir: unused}\n");
}

using Result = ::automoma::testing::CommandResult;
inline Result RunShell(const std::string& command) {
  return ::automoma::testing::RunCommand(command);
}

class GenerateCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_ / "job.yaml") << JobText();
    ASSERT_TRUE(fs::exists(kCli)) << kCli;
  }

  std::string Generate(const std::string& out, const std::string& extra = "") const {
    return absl::StrCat(kCli, " generate ", (dir_ / "job.yaml").string(),
                        " --local --planner synthetic --out ", (dir_ / out).string(), " ", extra);
  }

  static int ManifestFiles(const fs::path& dir) {
    std::ifstream in(dir / "manifest.json");
    if (!in) return 0;
    std::stringstream text;
    text << in.rdbuf();
    auto m = ManifestFromJson(text.str());
    return m.ok() ? static_cast<int>(m->files.size()) : -1;  // -1: a torn manifest
  }

  const ::automoma::testing::TempDir dir_{"automoma_generate"};
};

TEST_F(GenerateCliTest, KilledJobResumesToTheUninterruptedResult) {
  const Result reference = RunShell(Generate("reference", "--threads 2"));
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  EXPECT_THAT(reference.output, HasSubstr("kitchen_basic"));
  EXPECT_THAT(reference.output, HasSubstr("valid/h"));
  EXPECT_THAT(reference.output, HasSubstr("[12/12 units]"));
  EXPECT_EQ(ManifestFiles(dir_ / "reference"), 12);

  // The same job, slowed down (30 ms per item), killed after 3 units.
  const std::string out = (dir_ / "killed").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    const std::string job = (dir_ / "job.yaml").string();
    execl(kCli.c_str(), kCli.c_str(), "generate", job.c_str(), "--local", "--planner", "synthetic",
          "--synthetic-delay-ms", "30", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int seen = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (seen < 3 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    seen = ManifestFiles(out);
    ASSERT_GE(seen, 0) << "the manifest must never be torn";
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the job finished before it could be killed";
  const int listed = ManifestFiles(out);
  ASSERT_GE(listed, 3);
  ASSERT_LT(listed, 12) << "killed too late to test resume";

  // Whatever the kill left: every finished file is whole (a torn write would
  // only be a *.tmp-* file), and the manifest's checksums hold.
  ASSERT_OK_AND_ASSIGN(const Manifest partial, ReadManifest(out + "/manifest.json"));
  for (const auto& e : partial.files) {
    ASSERT_OK_AND_ASSIGN(const std::string digest, Sha256File(out + "/" + e.file));
    EXPECT_EQ(digest, e.sha256) << e.file;
  }
  for (const auto& f : fs::directory_iterator(out)) {
    if (f.path().extension() == ".hdf5") {
      EXPECT_OK(ReadEpisodeFile(f.path().string()).status()) << f.path();
    }
  }

  // Without --resume the directory is refused; with it the job completes.
  const Result refused = RunShell(Generate("killed"));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.output, HasSubstr("--resume"));
  const Result resumed = RunShell(Generate("killed", "--resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr(absl::StrCat("skipped ", listed)));
  EXPECT_EQ(ManifestFiles(out), 12);

  // Same trajectories, no duplicates, nothing torn: C++ reader ...
  ASSERT_OK_AND_ASSIGN(const Manifest ref_manifest,
                       ReadManifest((dir_ / "reference" / "manifest.json").string()));
  ASSERT_OK_AND_ASSIGN(const Manifest res_manifest, ReadManifest(out + "/manifest.json"));
  ASSERT_EQ(ref_manifest.files.size(), res_manifest.files.size());
  int compared = 0;
  for (size_t i = 0; i < ref_manifest.files.size(); ++i) {
    ASSERT_EQ(ref_manifest.files[i].unit, res_manifest.files[i].unit);
    ASSERT_OK_AND_ASSIGN(
        const auto a, ReadEpisodeFile((dir_ / "reference" / ref_manifest.files[i].file).string()));
    ASSERT_OK_AND_ASSIGN(const auto b, ReadEpisodeFile(out + "/" + res_manifest.files[i].file));
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].seed, b[k].seed);
      EXPECT_EQ(a[k].joint_pos, b[k].joint_pos);
      ++compared;
    }
  }
  EXPECT_GT(compared, 20);
  // ... and an independent one (h5py, hashlib).
  const Result python =
      RunShell(absl::StrCat("/usr/bin/python3 ", ProjectFile("tests/dataset/check_dataset.py"), " ",
                            (dir_ / "reference").string(), " ", out));
  EXPECT_EQ(python.exit_code, 0) << python.output;
  EXPECT_THAT(python.output, HasSubstr("ok: 12 units"));
}

TEST_F(GenerateCliTest, SigtermStopsAfterTheCurrentUnitWithAConsistentManifest) {
  const std::string out = (dir_ / "stopped").string();
  const std::string log = (dir_ / "stopped.log").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    const std::string job = (dir_ / "job.yaml").string();
    execl(kCli.c_str(), kCli.c_str(), "generate", job.c_str(), "--local", "--planner", "synthetic",
          "--synthetic-delay-ms", "30", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ManifestFiles(out) < 1 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(child, SIGTERM), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGTERM must be handled, not kill the process";
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("rerun with --resume"));
  ASSERT_OK_AND_ASSIGN(const Manifest manifest, ReadManifest(out + "/manifest.json"));
  EXPECT_GE(manifest.files.size(), 1u);
  EXPECT_LT(manifest.files.size(), 12u);
  for (const auto& e : manifest.files) {
    ASSERT_OK_AND_ASSIGN(const std::string digest, Sha256File(out + "/" + e.file));
    EXPECT_EQ(digest, e.sha256) << e.file;
  }
  for (const auto& f : fs::directory_iterator(out)) {
    EXPECT_EQ(f.path().string().find(".tmp-"), std::string::npos)
        << "a clean stop leaves no temporary";
  }
}

TEST_F(GenerateCliTest, InvalidJobFailsBeforeAnyWork) {
  std::ofstream(dir_ / "job.yaml") << JobText("3.0");  // door_joint range is [0, 1.9]
  const Result r = RunShell(Generate("never"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("goal door_joint = 3 is outside [0, 1.9]"));
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  std::ofstream(dir_ / "job.yaml") << JobText();
  const Result planner =
      RunShell(absl::StrCat(kCli, " generate ", (dir_ / "job.yaml").string(),
                            " --local --planner magic --out ", (dir_ / "never2").string()));
  EXPECT_EQ(planner.exit_code, 1);
  EXPECT_THAT(planner.output, HasSubstr("unknown --planner 'magic'"));
  // Without --local the job goes to --server; with nothing listening there the
  // CLI says so (UNAVAILABLE) and writes nothing.
  const Result remote =
      RunShell(absl::StrCat(kCli, " --server 127.0.0.1:1 generate ", (dir_ / "job.yaml").string(),
                            " --out ", (dir_ / "never3").string()));
  EXPECT_EQ(remote.exit_code, 1);
  EXPECT_THAT(remote.output, HasSubstr("UNAVAILABLE"));
  EXPECT_FALSE(fs::exists(dir_ / "never3"));
}

}  // namespace
}  // namespace automoma
