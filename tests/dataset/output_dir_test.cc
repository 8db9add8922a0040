// The output folder held as a directory descriptor (issue #14, defects 4
// and 11): links planted in the folder are never followed for writes or
// reads, errors never quote file contents, and the job lock is exclusive
// across descriptors.

#include "engine/dataset/output_dir.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "engine/dataset/episode_file.h"
#include "engine/dataset/job.h"
#include "engine/dataset/manifest.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma {
namespace {

using ::automoma::testing::FileText;

namespace fs = std::filesystem;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class OutputDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(out_);
    fs::create_directories(outside_);
    std::ofstream(victim_) << "keep";
  }

  const ::automoma::testing::TempDir dir_{"automoma_output_dir"};
  const fs::path out_ = dir_ / "out";
  const fs::path outside_ = dir_ / "outside";
  const fs::path victim_ = outside_ / "victim.txt";
};

TEST_F(OutputDirTest, WriteProbeNeverFollowsAPlantedLink) {
  // The old probe was "<out>/.write-probe-<pid>", opened by path.
  fs::create_symlink(victim_, out_ / absl::StrCat(".write-probe-", ::getpid()));
  ASSERT_OK(PrepareOutputDirectory(out_.string()));
  EXPECT_EQ(FileText(victim_), "keep");
  EXPECT_TRUE(fs::is_symlink(out_ / absl::StrCat(".write-probe-", ::getpid())));
}

TEST_F(OutputDirTest, DanglingTemporaryLinksCreateNothingOutside) {
  // The old temporaries were "<name>.tmp-<pid>", opened O_CREAT by path.
  const std::string pid = absl::StrCat(::getpid());
  fs::create_symlink(outside_ / "from_manifest", out_ / ("manifest.json.tmp-" + pid));
  fs::create_symlink(outside_ / "from_unit", out_ / ("unit.hdf5.tmp-" + pid));
  Manifest manifest;
  manifest.job = "j";
  ASSERT_OK(WriteManifest((out_ / "manifest.json").string(), manifest));
  ASSERT_OK(WriteEpisodeFile((out_ / "unit.hdf5").string(), DatasetFileInfo{}, {}));
  EXPECT_FALSE(fs::exists(fs::symlink_status(outside_ / "from_manifest")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(outside_ / "from_unit")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out_ / "manifest.json")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out_ / "unit.hdf5")));
  ASSERT_OK_AND_ASSIGN(const Manifest back, ReadManifest((out_ / "manifest.json").string()));
  EXPECT_EQ(back.job, "j");
  ASSERT_OK_AND_ASSIGN(const auto episodes, ReadEpisodeFile((out_ / "unit.hdf5").string()));
  EXPECT_TRUE(episodes.empty());
}

TEST_F(OutputDirTest, WriteReplacesALinkAtTheTargetNameInsteadOfFollowingIt) {
  fs::create_symlink(victim_, out_ / "manifest.json");
  ASSERT_OK_AND_ASSIGN(const OutputDir dir, OutputDir::Open(out_.string(), false));
  ASSERT_OK(dir.WriteAtomically("manifest.json", "new"));
  EXPECT_EQ(FileText(victim_), "keep");
  EXPECT_FALSE(fs::is_symlink(out_ / "manifest.json"));
  EXPECT_EQ(FileText(out_ / "manifest.json"), "new");
  for (const char* bad : {"../escape", "a/b", "..", "."}) {
    EXPECT_THAT(dir.WriteAtomically(bad, "x"),
                StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_))
        << bad;
  }
  EXPECT_FALSE(fs::exists(dir_ / "escape"));
}

TEST_F(OutputDirTest, RefusesAnOutputFolderThatIsALink) {
  fs::create_directory_symlink(outside_, dir_ / "linked");
  EXPECT_THAT(OutputDir::Open((dir_ / "linked").string(), true),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("symbolic link")));
  EXPECT_THAT(PrepareOutputDirectory((dir_ / "linked").string()),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("symbolic link")));
  // A dangling link where a missing folder would be created.
  fs::create_directory_symlink(outside_ / "new", dir_ / "dangling");
  EXPECT_THAT(OutputDir::Open((dir_ / "dangling" / "deeper").string(), true),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("symbolic link")));
  EXPECT_FALSE(fs::exists(outside_ / "new"));
  EXPECT_EQ(std::distance(fs::directory_iterator(outside_), fs::directory_iterator()), 1);
  // Missing without create.
  EXPECT_THAT(OutputDir::Open((dir_ / "missing").string(), false),
              StatusIs(absl::StatusCode::kNotFound, ::testing::_));
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
}

TEST_F(OutputDirTest, ResolverChecksTheFolderActuallyOpened) {
  // A parent inside the root that is a link out of it: the opened folder is
  // outside, so nothing is created there.
  fs::create_directories(dir_ / "root");
  fs::create_directory_symlink(outside_, dir_ / "root" / "parent");
  const RootedFileResolver root({(dir_ / "root").string()});
  EXPECT_THAT(OutputDir::Open((dir_ / "root" / "parent" / "out").string(), true, &root),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("outside the allowed asset roots"),
                             Not(HasSubstr(outside_.string())))));
  EXPECT_FALSE(fs::exists(outside_ / "out"));
  ASSERT_OK_AND_ASSIGN(const OutputDir inside,
                       OutputDir::Open((dir_ / "root" / "a" / "b").string(), true, &root));
  EXPECT_TRUE(fs::is_directory(dir_ / "root" / "a" / "b"));
}

TEST_F(OutputDirTest, ReadsRefuseLinksAndNeverEchoContents) {
  std::ofstream(outside_ / "secret.txt") << "SECRET-CONTENT";
  fs::create_symlink(outside_ / "secret.txt", out_ / "manifest.json");
  ASSERT_OK_AND_ASSIGN(const OutputDir dir, OutputDir::Open(out_.string(), false));
  const absl::StatusOr<Manifest> linked = ReadManifest(dir);
  EXPECT_THAT(linked.status(),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       AllOf(HasSubstr("manifest.json"), HasSubstr("symbolic link"),
                             Not(HasSubstr("SECRET")), Not(HasSubstr("'S'")))));
  EXPECT_THAT(dir.HasRegularFile("manifest.json"),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("symbolic link")));
  EXPECT_THAT(dir.HashFile("manifest.json"),
              StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));

  // A regular file that is not JSON: the position, never the bytes.
  fs::remove(out_ / "manifest.json");
  std::ofstream(out_ / "manifest.json") << "SECRET-CONTENT";
  EXPECT_THAT(ReadManifest(dir).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr("manifest.json"), HasSubstr("not valid JSON (at byte"),
                             Not(HasSubstr("SECRET")), Not(HasSubstr("'S'")))));
  EXPECT_THAT(ManifestFromJson("{\"format\": SECRET}").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, Not(HasSubstr("SECRET"))));

  // A FIFO must not block the reader (a planted one would hang the job).
  fs::remove(out_ / "manifest.json");
  ASSERT_EQ(::mkfifo((out_ / "manifest.json").c_str(), 0600), 0);
  EXPECT_THAT(ReadManifest(dir).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("not a regular file")));
  EXPECT_THAT(ReadManifest((out_ / "missing.json").string()).status(),
              StatusIs(absl::StatusCode::kNotFound, ::testing::_));
}

TEST_F(OutputDirTest, LockIsExclusiveAcrossDescriptors) {
  ASSERT_OK_AND_ASSIGN(OutputDir first, OutputDir::Open(out_.string(), false));
  ASSERT_OK_AND_ASSIGN(OutputDir second, first.Reopen());
  ASSERT_OK(first.LockExclusive());
  EXPECT_THAT(second.LockExclusive(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("in use by another job")));
  ASSERT_OK_AND_ASSIGN(OutputDir third, OutputDir::Open(out_.string(), false));
  EXPECT_THAT(third.LockExclusive(), StatusIs(absl::StatusCode::kFailedPrecondition, ::testing::_));
  { const OutputDir released = std::move(first); }
  EXPECT_OK(second.LockExclusive());
}

TEST_F(OutputDirTest, StrayTemporariesRemovedOnlyWhenRegularFiles) {
  std::ofstream(out_ / "unit.hdf5.tmp-1-2-3") << "torn";
  std::ofstream(out_ / ".write-probe-77") << "probe";
  std::ofstream(out_ / "keep.hdf5") << "data";
  fs::create_symlink(victim_, out_ / "linked.hdf5.tmp-9");
  fs::create_directory(out_ / "folder.tmp-4");
  ASSERT_OK_AND_ASSIGN(const OutputDir dir, OutputDir::Open(out_.string(), false));
  EXPECT_EQ(dir.RemoveStrayTemporaries(), 2);
  EXPECT_FALSE(fs::exists(out_ / "unit.hdf5.tmp-1-2-3"));
  EXPECT_FALSE(fs::exists(out_ / ".write-probe-77"));
  EXPECT_TRUE(fs::exists(out_ / "keep.hdf5"));
  EXPECT_TRUE(fs::is_symlink(out_ / "linked.hdf5.tmp-9"));
  EXPECT_TRUE(fs::is_directory(out_ / "folder.tmp-4"));
  EXPECT_EQ(FileText(victim_), "keep");
}

TEST_F(OutputDirTest, ConcurrentWritersUseDistinctTemporaries) {
  ASSERT_OK_AND_ASSIGN(const OutputDir dir, OutputDir::Open(out_.string(), false));
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        if (!dir.WriteAtomically("shared.json", absl::StrCat(t, ":", i)).ok()) ++failures;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  ASSERT_OK_AND_ASSIGN(const std::vector<std::string> names, dir.List());
  for (const std::string& name : names) EXPECT_FALSE(OutputDir::IsTemporaryName(name)) << name;
}

}  // namespace
}  // namespace automoma
