// libFuzzer harness: scene YAML → ParseScene (engine/scene/scene.h), then the
// static shapes and every element's bounds. Paths resolve against
// configs/scenes: "../objects/*.yaml" object configs and fuzz/fixtures meshes
// load (fixtures), everything else is refused (fuzz_common.h). No ESDF is
// built (its cost is the voxel count, not the parser's).

#include <cstddef>
#include <cstdint>

#include "engine/scene/scene.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace automoma;
  UrdfLoadOptions options;
  options.files = &fuzz::Fixtures();
  options.discover_packages = false;
  const auto scene = ParseScene(fuzz::AsText(data, size),
                                (fuzz::SourceDir() / "configs/scenes").string(), "<fuzz>", options);
  if (!scene.ok()) return 0;
  (void)StaticShapes(*scene);
  for (const auto& element : scene->elements) (void)ElementBounds(*scene, element.name);
  return 0;
}
