#pragma once
// Regular voxel grids over an axis-aligned box of the world frame W.
//
// Layout (the same on CPU and GPU): voxel (i, j, k), 0 ≤ i < nx etc., is the
// cube [o + (i, j, k)·h, o + (i+1, j+1, k+1)·h] with centre
// p_WoC_W = o + (i + ½, j + ½, k + ½)·h, where o = p_WoG_W is the grid's min
// corner and h its resolution (m). Values are stored in one flat array, x
// fastest: index = i + nx·(j + ny·k).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace automoma::sdf {

#if defined(__CUDACC__)
#define AUTOMOMA_HOST_DEVICE __host__ __device__
#else
#define AUTOMOMA_HOST_DEVICE
#endif

/// Flat index of voxel (i, j, k) in a grid of nx × ny × nz voxels.
AUTOMOMA_HOST_DEVICE inline std::int64_t VoxelIndex(int i, int j, int k, int nx, int ny) {
  return static_cast<std::int64_t>(i) +
         static_cast<std::int64_t>(nx) *
             (static_cast<std::int64_t>(j) + static_cast<std::int64_t>(ny) * k);
}

/// Geometry of a grid: where it is, how fine, how many voxels.
struct GridSpec {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // p_WoG_W, min corner (m)
  double resolution = 0.0;                             // voxel edge h (m)
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();      // nx, ny, nz

  std::int64_t size() const { return std::int64_t{dims.x()} * dims.y() * dims.z(); }
  std::int64_t Index(int i, int j, int k) const { return VoxelIndex(i, j, k, dims.x(), dims.y()); }
  Eigen::Vector3d VoxelCentre(int i, int j, int k) const {
    return origin_W + resolution * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  /// Max corner o + dims·h (≥ the box_max the spec was made for).
  Eigen::Vector3d max_corner_W() const { return origin_W + resolution * dims.cast<double>(); }
};

/// Largest grid accepted (voxels): 2^31, 8 GiB of float per field.
inline constexpr std::int64_t kMaxGridVoxels = std::int64_t{1} << 31;

/// The grid that covers the box [box_min, box_max] (W, m) at `resolution`:
/// origin = box_min, dims = max(2, ⌈(box_max − box_min)/h⌉) per axis (two
/// voxels at least, so trilinear interpolation is defined).
/// InvalidArgument for a non-positive or non-finite resolution, an empty or
/// non-finite box, or more than kMaxGridVoxels voxels. O(1).
absl::StatusOr<GridSpec> MakeGridSpec(const Eigen::Vector3d& box_min_W,
                                      const Eigen::Vector3d& box_max_W, double resolution);

/// A grid with one value of type T per voxel.
template <typename T>
struct VoxelGrid {
  GridSpec spec;
  std::vector<T> data;  // spec.size() values, x fastest

  VoxelGrid() = default;
  explicit VoxelGrid(const GridSpec& s, T fill = T{})
      : spec(s), data(static_cast<size_t>(s.size()), fill) {}

  T& at(int i, int j, int k) { return data[static_cast<size_t>(spec.Index(i, j, k))]; }
  const T& at(int i, int j, int k) const { return data[static_cast<size_t>(spec.Index(i, j, k))]; }
};

/// 1 = occupied (inside an obstacle), 0 = free.
using OccupancyGrid = VoxelGrid<std::uint8_t>;
/// Signed distances (m) at voxel centres.
using DistanceGrid = VoxelGrid<float>;

}  // namespace automoma::sdf
