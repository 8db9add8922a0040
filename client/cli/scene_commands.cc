#include "client/cli/scene_commands.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/scenegen/kitchen_generator.h"

namespace automoma::cli {

namespace fs = std::filesystem;

absl::Status SceneGenerate(const SceneGenerateArgs& args, std::ostream& out, std::ostream& log) {
  KitchenOptions options;
  options.level = args.level;
  options.seed = args.seed;
  if (!args.objects_dir.empty()) {
    options.object_config_dir = args.objects_dir;
  } else if (fs::is_directory("configs/objects")) {
    options.object_config_dir = "configs/objects";
  } else {
    options.object_config_dir = AUTOMOMA_DEFAULT_OBJECTS_DIR;
  }
  options.scene_dir = args.out.empty() ? fs::current_path().string()
                                       : fs::absolute(fs::path(args.out)).parent_path().string();
  AUTOMOMA_ASSIGN_OR_RETURN(const GeneratedKitchen kitchen, GenerateKitchen(options));
  if (args.out.empty()) {
    out << kitchen.yaml;
  } else {
    std::ofstream file(args.out, std::ios::binary | std::ios::trunc);
    file << kitchen.yaml;
    file.close();
    if (!file) return absl::InternalError(absl::StrCat("cannot write '", args.out, "'"));
  }
  log << absl::StrFormat(
      "%s: %d elements, %d targets (task: %s), free floor %.2f m^2%s, layout attempt %d%s\n",
      kitchen.scene.name, kitchen.scene.elements.size(), kitchen.targets.size(), kTaskWallCabinet,
      kitchen.free_floor_area,
      args.level == 6 ? absl::StrFormat(", galley %.2f m", kitchen.galley_width) : "",
      kitchen.attempts, args.out.empty() ? "" : " -> " + args.out);
  return absl::OkStatus();
}

}  // namespace automoma::cli
