// libFuzzer harness: robot-config YAML → ParseRobotConfig → AssembleRobot
// (engine/kinematics/robot.h). Relative paths are against configs/robots, so
// "urdf: summit_franka.urdf" loads the committed robot (a fixture) and the
// fuzzed maps (locked joints, weights, limits, retract, virtual base) are
// applied to a real tree; every other file is refused (fuzz_common.h).

#include <cstddef>
#include <cstdint>

#include "engine/kinematics/robot.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace automoma;
  auto config = ParseRobotConfig(fuzz::AsText(data, size),
                                 (fuzz::SourceDir() / "configs/robots").string(), "<fuzz>");
  if (!config.ok()) return 0;
  config->urdf_options.files = &fuzz::Fixtures();
  config->urdf_options.discover_packages = false;
  (void)AssembleRobot(*config);
  return 0;
}
