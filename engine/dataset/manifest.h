#pragma once
// The dataset manifest: <output dir>/manifest.json, one entry per finished
// unit, rewritten atomically (tmp + fsync + rename) after every unit, so it
// always describes files that are completely on disk. Resume trusts a unit
// only when its entry is complete and the file's SHA-256 matches.
//
//   {"format": "automoma-manifest/1", "job": "default", "job_hash": "<hex>",
//    "planner": "tasks", "seed": 1, "software_version": "0.1.0", "units_total": 12,
//    "files": [{"unit": "kitchen_basic__wall_cabinet__front_center__open_door",
//               "file": "kitchen_basic__wall_cabinet__front_center__open_door.hdf5",
//               "scene": ..., "object": ..., "grasp": ..., "task": ..., "unit_seed": 123,
//               "attempted": 4, "valid": 3, "planner_valid": 3, "bytes": 81234, "sha256": "<hex>", "complete": true,
//               "compute_s": 1.9, "planning_s": 1.7,
//               "base_travel_m": [..per valid episode..], "arm_rotation_rad": [...],
//               "failures": {"ik_fail": 1}, "top_failure": "ik_fail: no collision-free start ..."}, ...]}
// failures counts the items that gave no episode by planner status, plus
// "recheck" for items the planner called valid that the re-check refused;
// top_failure is the most frequent full message among them ("" when none).
// unit_seed is written as a decimal string (JSON numbers lose 64-bit precision
// in most readers).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/dataset/output_dir.h"

namespace automoma {

struct ManifestEntry {
  std::string unit;
  std::string file;  // relative to the output directory
  std::string scene, object, grasp, task;
  uint64_t unit_seed = 0;
  int attempted = 0;
  int valid = 0;
  int planner_valid =
      0;  // items the planner called valid (valid = those that also passed the re-check)
  uint64_t bytes = 0;
  std::string sha256;
  bool complete = false;
  double compute_s = 0;                  // wall time of the unit on its worker thread
  double planning_s = 0;                 // sum of the planner's per-item times
  std::vector<double> base_travel_m;     // per valid episode: Σ_t ‖Δ(x, y)‖
  std::vector<double> arm_rotation_rad;  // per valid episode: Σ_t Σ_arm |Δq|
  std::map<std::string, int> failures;   // status → items (see the header comment)
  std::string top_failure;               // the most frequent failure message
};

struct Manifest {
  std::string job;
  std::string job_hash;
  std::string planner;
  uint64_t seed = 0;
  std::string software_version;
  int units_total = 0;
  std::vector<ManifestEntry> files;

  const ManifestEntry* Find(const std::string& unit) const;
};

inline constexpr char kManifestName[] = "manifest.json";
/// Largest manifest read back (about 400 bytes per unit plus 40 per episode).
inline constexpr uint64_t kMaxManifestBytes = 512ull << 20;

std::string ManifestToJson(const Manifest& manifest);
/// InvalidArgument for malformed JSON ("not valid JSON (at byte N)": the
/// offending text is never echoed) or missing fields.
absl::StatusOr<Manifest> ManifestFromJson(const std::string& text);
/// The manifest.json of an output folder: NotFound when there is none,
/// FailedPrecondition when it is a link or not a regular file (output_dir.h).
absl::StatusOr<Manifest> ReadManifest(const OutputDir& dir);
/// The same by path (the folder is `path`'s parent; the file name is kept).
absl::StatusOr<Manifest> ReadManifest(const std::string& path);
/// Atomic (OutputDir::WriteAtomically: a fresh O_EXCL temporary, fsync,
/// renameat over manifest.json, fsync of the folder). Internal on
/// filesystem errors.
absl::Status WriteManifest(const OutputDir& dir, const Manifest& manifest);
absl::Status WriteManifest(const std::string& path, const Manifest& manifest);

/// Writes `contents` to path atomically (as above, in path's parent folder,
/// which must exist and not be a link).
absl::Status WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace automoma
