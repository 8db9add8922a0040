#include "engine/sdf/voxel_grid.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace automoma::sdf {

absl::StatusOr<GridSpec> MakeGridSpec(const Eigen::Vector3d& box_min_W,
                                      const Eigen::Vector3d& box_max_W, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    return absl::InvalidArgumentError(
        absl::StrCat("grid resolution must be positive and finite, got ", resolution));
  }
  if (!box_min_W.allFinite() || !box_max_W.allFinite() ||
      !(box_max_W.array() > box_min_W.array()).all()) {
    return absl::InvalidArgumentError(
        absl::StrCat("grid box must be finite with max > min on every axis, got min (",
                     box_min_W.x(), ", ", box_min_W.y(), ", ", box_min_W.z(), ") max (",
                     box_max_W.x(), ", ", box_max_W.y(), ", ", box_max_W.z(), ")"));
  }
  GridSpec spec;
  spec.origin_W = box_min_W;
  spec.resolution = resolution;
  std::int64_t total = 1;
  for (int a = 0; a < 3; ++a) {
    // A tiny tolerance so that an exact multiple of h does not get one more voxel.
    const double cells = std::ceil((box_max_W[a] - box_min_W[a]) / resolution - 1e-9);
    if (!(cells < static_cast<double>(kMaxGridVoxels))) {
      return absl::InvalidArgumentError("grid has too many voxels");
    }
    spec.dims[a] = std::max(2, static_cast<int>(cells));
    total *= spec.dims[a];
    if (total > kMaxGridVoxels) {
      return absl::InvalidArgumentError(absl::StrCat("grid of ", spec.dims.x(), "×", spec.dims.y(),
                                                     "×... voxels exceeds the limit of ",
                                                     kMaxGridVoxels));
    }
  }
  return spec;
}

}  // namespace automoma::sdf
