// `automoma scene generate` as a real process: its file equals the library's
// output for the same (level, seed, directories) and loads from where it was
// written; bad levels fail with the library's message.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/scene/scene.h"
#include "engine/scenegen/kitchen_generator.h"
#include "tests/common/assets.h"
#include "tests/common/run_command.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::testing::HasSubstr;

using ::automoma::testing::RunCli;

TEST(SceneCli, GenerateWritesTheLibrarysYaml) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "automoma_scene_cli_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "kitchen.yaml").string();
  const auto result = RunCli("scene generate --level 6 --seed 11 --out " + file + " --objects " +
                             ProjectFile("configs/objects"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("kitchen_level6_seed11: "));
  EXPECT_THAT(result.output, HasSubstr("galley"));
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  KitchenOptions o;
  o.level = 6;
  o.seed = 11;
  o.object_config_dir = ProjectFile("configs/objects");
  o.scene_dir = dir.string();
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(o));
  EXPECT_EQ(text.str(), k.yaml);
  ASSERT_OK_AND_ASSIGN(const SceneDescription scene, LoadScene(file));
  EXPECT_NE(scene.FindElement(kTaskWallCabinet), nullptr);
  std::filesystem::remove_all(dir);
}

TEST(SceneCli, RejectsABadLevel) {
  const auto result = RunCli("scene generate --level 9");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("INVALID_ARGUMENT: kitchen level must be in [1, 6], got 9"));
}

}  // namespace
}  // namespace automoma
