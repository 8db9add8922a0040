// libFuzzer harness: object-config YAML → ParseObjectConfig
// (engine/objects/object_config.h). `urdf:` resolves against configs/objects,
// so the committed object URDFs load (fixtures) and the links, joints and
// grasps of the YAML are checked against a real tree; other files are refused.

#include <cstddef>
#include <cstdint>

#include "engine/objects/object_config.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace automoma;
  UrdfLoadOptions options;
  options.files = &fuzz::Fixtures();
  options.discover_packages = false;
  (void)ParseObjectConfig(fuzz::AsText(data, size),
                          (fuzz::SourceDir() / "configs/objects").string(), "<fuzz>", options);
  return 0;
}
