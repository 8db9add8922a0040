#pragma once
// `automoma scene ...`: scene tools that run in-process (no server).

#include <cstdint>
#include <ostream>
#include <string>

#include "absl/status/status.h"

namespace automoma::cli {

struct SceneGenerateArgs {
  int level = 1;  // 1..6 (engine/scenegen/kitchen_generator.h)
  uint64_t seed = 0;
  std::string out;  // output YAML file; "" = stdout
  /// Object configs (wall_cabinet.yaml, ...); "" = ./configs/objects when it
  /// exists, else the source tree's configs/objects.
  std::string objects_dir;
};

/// `automoma scene generate --level N --seed S [--out FILE] [--objects DIR]`:
/// writes the kitchen's scene YAML to FILE (object paths relative to FILE's
/// directory) or to `out` (paths relative to the working directory), and a
/// one-line summary to `log`. Errors: those of GenerateKitchen; Internal when
/// FILE cannot be written.
absl::Status SceneGenerate(const SceneGenerateArgs& args, std::ostream& out, std::ostream& log);

}  // namespace automoma::cli
