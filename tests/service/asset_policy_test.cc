#include "server/asset_policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/common/status_matchers.h"
#include "tests/common/temp_dir.h"

namespace automoma::server {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

class AssetPolicyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(base_ / "root" / "robots");
    fs::create_directories(base_ / "outside");
    std::ofstream(base_ / "root" / "robots" / "r.urdf") << "<robot/>";
    std::ofstream(base_ / "outside" / "secret.urdf") << "<robot/>";
    fs::create_symlink(base_ / "outside" / "secret.urdf", base_ / "root" / "link_out.urdf");
    fs::create_directory_symlink(base_ / "outside", base_ / "root" / "dir_out");
    fs::create_symlink(base_ / "root" / "robots" / "r.urdf", base_ / "outside" / "link_in.urdf");
  }
  const ::automoma::testing::TempDir dir_{"automoma_policy"};
  const fs::path& base_ = dir_.path();
};

TEST_F(AssetPolicyTest, InsideRootResolves) {
  AssetPolicy policy({(base_ / "root").string()});
  ASSERT_OK_AND_ASSIGN(fs::path p, policy.Resolve((base_ / "root/robots/r.urdf").string()));
  EXPECT_EQ(p, fs::canonical(base_ / "root/robots/r.urdf"));
  // ".." that stays inside is fine.
  EXPECT_OK(policy.Resolve((base_ / "root/robots/../robots/r.urdf").string()).status());
}

TEST_F(AssetPolicyTest, DotDotEscapeIsDenied) {
  AssetPolicy policy({(base_ / "root").string()});
  EXPECT_THAT(
      policy.Resolve((base_ / "root/../outside/secret.urdf").string()),
      StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("outside the allowed asset roots")));
  EXPECT_THAT(policy.Resolve((base_ / "root/robots/../../outside/secret.urdf").string()),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
}

TEST_F(AssetPolicyTest, SymlinkEscapesAreDenied) {
  AssetPolicy policy({(base_ / "root").string()});
  EXPECT_THAT(policy.Resolve((base_ / "root/link_out.urdf").string()),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("link_out.urdf")));
  EXPECT_THAT(policy.Resolve((base_ / "root/dir_out/secret.urdf").string()),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
  // A link from outside pointing inside is judged by its target: allowed.
  EXPECT_OK(policy.Resolve((base_ / "outside/link_in.urdf").string()).status());
}

TEST_F(AssetPolicyTest, PrefixOfRootNameIsNotInside) {
  fs::create_directories(base_ / "rootkit");
  std::ofstream(base_ / "rootkit" / "x.urdf") << "<robot/>";
  AssetPolicy policy({(base_ / "root").string()});
  EXPECT_THAT(policy.Resolve((base_ / "rootkit/x.urdf").string()),
              StatusIs(absl::StatusCode::kPermissionDenied, ::testing::_));
}

TEST_F(AssetPolicyTest, MissingInsideIsNotFoundAndNoRootsIsDenied) {
  AssetPolicy policy({(base_ / "root").string()});
  EXPECT_THAT(policy.Resolve((base_ / "root/robots/none.urdf").string()),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("none.urdf")));
  AssetPolicy none({});
  EXPECT_THAT(none.Resolve((base_ / "root/robots/r.urdf").string()),
              StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("no asset roots")));
  EXPECT_THAT(policy.Resolve(""), StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

}  // namespace
}  // namespace automoma::server
