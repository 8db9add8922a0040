// libFuzzer harness: mesh bytes → geometry::LoadMesh (engine/geometry/mesh.h)
// → the mesh utilities (bounds, area, volume, closedness).
//
// LoadMesh takes a path (assimp picks the importer by extension and reads
// the COLLADA unit from the file), so each input is written to one scratch
// file in a private folder under /dev/shm (or the temp folder), removed at
// exit. Input byte 0 picks the extension, the rest is the file.

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/geometry/mesh.h"
#include "fuzz/fuzz_common.h"

namespace {

constexpr const char* kExtensions[] = {"obj", "stl", "ply", "off", "dae", "gltf", "glb"};

const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path* const dir = [] {
    std::string base = std::filesystem::is_directory("/dev/shm")
                           ? std::string("/dev/shm")
                           : std::filesystem::temp_directory_path().string();
    std::string pattern = base + "/automoma_fuzz_mesh_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) abort();  // harness setup, not the code under test
    auto* path = new std::filesystem::path(pattern);
    atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(), ec);
    });
    return path;
  }();
  return *dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace automoma::geometry;
  if (size < 1) return 0;
  const char* ext = kExtensions[data[0] % (sizeof(kExtensions) / sizeof(kExtensions[0]))];
  const std::filesystem::path path = ScratchDir() / (std::string("input.") + ext);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  const auto mesh = LoadMesh(path.string());
  if (!mesh.ok() || mesh->empty()) return 0;
  (void)BoundingBox(*mesh);
  (void)SurfaceArea(*mesh);
  (void)ComputeVolumeProperties(*mesh);
  (void)IsClosed(*mesh);
  return 0;
}
