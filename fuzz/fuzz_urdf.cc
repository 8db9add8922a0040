// libFuzzer harness: URDF text → LoadUrdfString (engine/kinematics/urdf_loader.h)
// → CompileModel. Meshes resolve against configs/objects and pass the fixture
// resolver only when they name a fixture (fuzz_common.h); every error status
// is fine, a crash, UB report, leak or timeout is a finding.

#include <cstddef>
#include <cstdint>

#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace automoma;
  UrdfLoadOptions options;
  options.files = &fuzz::Fixtures();
  options.discover_packages = false;  // no walk up the source tree per input
  options.missing_mesh = MissingMeshPolicy::kWarn;
  const auto tree = LoadUrdfString(fuzz::AsText(data, size),
                                   (fuzz::SourceDir() / "configs/objects").string(), options);
  if (tree.ok()) (void)CompileModel(*tree);
  return 0;
}
