// engine/common/file_access: ReadFile's one wording, the allow-all default and
// RootedFileResolver's containment rules (canonical paths, "../" and symlink
// escapes, missing files, roots that are symlinks).

#include "engine/common/file_access.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class FileAccessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("automoma_file_access_test_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "root/sub");
    fs::create_directories(base_ / "outside");
    Write("root/sub/robot.yaml", "name: r\n");
    Write("outside/secret.urdf", "<robot/>");
  }
  void TearDown() override { fs::remove_all(base_); }
  void Write(const std::string& relative, const std::string& text) const {
    std::ofstream(base_ / relative) << text;
  }
  fs::path Path(const std::string& relative) const { return base_ / relative; }

  fs::path base_;
};

TEST_F(FileAccessTest, ReadFileReadsAndNamesWhatIsMissing) {
  ASSERT_OK_AND_ASSIGN(const std::string text,
                       ReadFile(Path("root/sub/robot.yaml"), "robot config"));
  EXPECT_EQ(text, "name: r\n");
  EXPECT_THAT(ReadFile(Path("root/none.yaml"), "robot config"),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("cannot read robot config '" + Path("root/none.yaml").string() +
                                 "': No such file or directory")));
  EXPECT_THAT(ReadFile(Path("root/sub"), "scene file"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("': Is a directory")));
}

TEST_F(FileAccessTest, DefaultResolverAllowsEverythingUnchanged) {
  ASSERT_OK_AND_ASSIGN(const fs::path p,
                       DefaultFileResolver().Resolve("some/../relative.txt", "mesh"));
  EXPECT_EQ(p, fs::path("some/../relative.txt"));
  ASSERT_OK_AND_ASSIGN(const fs::path same, ResolveFile(nullptr, "x/y", "mesh"));
  EXPECT_EQ(same, fs::path("x/y"));
  EXPECT_THAT(DefaultFileResolver().Resolve("", "mesh"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("empty")));
}

TEST_F(FileAccessTest, RootedInsideIsCanonical) {
  const RootedFileResolver files({Path("root").string()});
  ASSERT_OK_AND_ASSIGN(const fs::path p,
                       files.Resolve(Path("root/sub/../sub/robot.yaml"), "robot config"));
  EXPECT_EQ(p, fs::canonical(Path("root/sub/robot.yaml")));
  ASSERT_OK_AND_ASSIGN(const std::string text,
                       ReadFile(Path("root/sub/robot.yaml"), "robot config", &files));
  EXPECT_EQ(text, "name: r\n");
}

TEST_F(FileAccessTest, RootedDotDotEscapeIsDenied) {
  const RootedFileResolver files({Path("root").string()});
  const fs::path escape = Path("root/sub/../../outside/secret.urdf");
  EXPECT_THAT(files.Resolve(escape, "URDF"),
              StatusIs(absl::StatusCode::kPermissionDenied,
                       AllOf(HasSubstr("URDF '" + escape.string() + "'"),
                             HasSubstr("outside the allowed asset roots"))));
  EXPECT_THAT(ReadFile(escape, "URDF", &files),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("secret.urdf")));
  // A sibling whose name extends the root's is not inside it.
  fs::create_directories(Path("rootx"));
  Write("rootx/a.yaml", "a: 1\n");
  EXPECT_THAT(files.Resolve(Path("rootx/a.yaml"), "scene file"),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("scene file")));
}

TEST_F(FileAccessTest, RootedSymlinkEscapeIsDenied) {
  const RootedFileResolver files({Path("root").string()});
  fs::create_symlink(Path("outside/secret.urdf"), Path("root/link.urdf"));
  fs::create_directory_symlink(Path("outside"), Path("root/linked_dir"));
  // Refused, and the link's target (a server path outside the roots) is not named.
  const absl::Status escaped = files.Resolve(Path("root/link.urdf"), "URDF").status();
  EXPECT_THAT(escaped, StatusIs(absl::StatusCode::kPermissionDenied,
                                HasSubstr("outside the allowed asset roots")));
  EXPECT_THAT(std::string(escaped.message()), Not(HasSubstr("outside/secret.urdf")));
  EXPECT_THAT(files.Resolve(Path("root/linked_dir/secret.urdf"), "mesh"),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("mesh '")));
  // A symlink that stays inside is fine.
  fs::create_symlink(Path("root/sub/robot.yaml"), Path("root/alias.yaml"));
  ASSERT_OK_AND_ASSIGN(const fs::path p, files.Resolve(Path("root/alias.yaml"), "robot config"));
  EXPECT_EQ(p, fs::canonical(Path("root/sub/robot.yaml")));
}

// No existence oracle: outside the roots, an existing file, a missing one, a
// file in an unreadable folder and a dangling link inside the root that
// points out all get the same code and the same message shape.
TEST_F(FileAccessTest, OutsideTheRootsExistenceIsNotDisclosed) {
  const RootedFileResolver files({Path("root").string()});
  fs::create_directories(Path("outside/locked"));
  Write("outside/locked/secret.stl", "solid x\nendsolid x\n");
  fs::create_symlink(Path("outside/secret.urdf"), Path("root/to_existing.urdf"));
  fs::create_symlink(Path("outside/missing.urdf"), Path("root/to_missing.urdf"));
  fs::create_symlink("../outside/missing_too.urdf", Path("root/relative_missing.urdf"));
  fs::permissions(Path("outside/locked"), fs::perms::none);
  const auto message_for = [&](const fs::path& p) {
    const absl::Status s = files.Resolve(p, "mesh").status();
    EXPECT_EQ(s.code(), absl::StatusCode::kPermissionDenied) << p << ": " << s;
    // The shape: "mesh '<requested>' is outside the allowed asset roots".
    std::string m(s.message());
    const std::string requested = "'" + p.string() + "'";
    EXPECT_NE(m.find(requested), std::string::npos) << m;
    if (m.find(requested) != std::string::npos) m.replace(m.find(requested), requested.size(), "*");
    return m;
  };
  const std::string expected = message_for(Path("outside/secret.urdf"));
  EXPECT_EQ(message_for(Path("outside/missing.urdf")), expected);
  EXPECT_EQ(message_for(Path("outside/locked/secret.stl")), expected);
  EXPECT_EQ(message_for(Path("outside/locked/missing.stl")), expected);
  EXPECT_EQ(message_for(Path("root/to_existing.urdf")), expected);
  EXPECT_EQ(message_for(Path("root/to_missing.urdf")), expected);
  EXPECT_EQ(message_for(Path("root/relative_missing.urdf")), expected);
  fs::permissions(Path("outside/locked"), fs::perms::owner_all);
  // A dangling link that points inside is an ordinary missing file.
  fs::create_symlink(Path("root/none.urdf"), Path("root/to_inside_missing.urdf"));
  EXPECT_THAT(files.Resolve(Path("root/to_inside_missing.urdf"), "mesh"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("does not exist")));
}

TEST_F(FileAccessTest, RootedMissingInsideIsNotFoundAndNoRootsIsDenied) {
  const RootedFileResolver files({Path("root").string(), Path("does_not_exist").string()});
  ASSERT_EQ(files.roots().size(), 1u);  // the missing root is dropped
  EXPECT_THAT(files.Resolve(Path("root/none.urdf"), "URDF"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("none.urdf")));
  EXPECT_THAT(files.Resolve(Path("outside/none.urdf"), "URDF"),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  const RootedFileResolver none({});
  EXPECT_THAT(none.Resolve(Path("root/sub/robot.yaml"), "robot config"),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("robot config")));
  EXPECT_THAT(files.Resolve("", "URDF"),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

TEST_F(FileAccessTest, RootThatIsASymlinkCountsAsItsTarget) {
  fs::create_directory_symlink(Path("root"), Path("root_link"));
  const RootedFileResolver files({Path("root_link").string()});
  ASSERT_EQ(files.roots().size(), 1u);
  EXPECT_EQ(files.roots()[0], fs::canonical(Path("root")));
  // Reachable through the link and through the real folder alike.
  ASSERT_OK_AND_ASSIGN(const fs::path via_link,
                       files.Resolve(Path("root_link/sub/robot.yaml"), "robot config"));
  ASSERT_OK_AND_ASSIGN(const fs::path direct,
                       files.Resolve(Path("root/sub/robot.yaml"), "robot config"));
  EXPECT_EQ(via_link, direct);
  EXPECT_THAT(files.Resolve(Path("root_link/../outside/secret.urdf"), "URDF"),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
}

TEST_F(FileAccessTest, RelativePathsResolveAgainstTheWorkingDirectory) {
  const fs::path cwd = fs::current_path();
  fs::current_path(Path("root"));
  const RootedFileResolver files({"."});
  ASSERT_OK_AND_ASSIGN(const fs::path p, files.Resolve("sub/robot.yaml", "robot config"));
  EXPECT_EQ(p, fs::canonical(Path("root/sub/robot.yaml")));
  EXPECT_THAT(files.Resolve("../outside/secret.urdf", "URDF"),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  fs::current_path(cwd);
}

}  // namespace
}  // namespace automoma
