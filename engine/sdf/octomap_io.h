#pragma once
// OctoMap trees (sensor maps from a real robot) as ESDF input.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "engine/sdf/voxel_grid.h"

namespace automoma::sdf {

/// One occupied octree leaf: a cube of edge `size` (m) centred at p_MoC_M,
/// in the map frame M. Pruned leaves are coarser cubes (size = 2^k · res).
struct OccupiedCell {
  Eigen::Vector3d p_MoC_M = Eigen::Vector3d::Zero();
  double size = 0.0;
};

struct OctomapCells {
  std::string tree_type;    // "OcTree", "ColorOcTree", "OcTreeStamped"
  double resolution = 0.0;  // finest leaf edge (m)
  std::vector<OccupiedCell> cells;
};

/// Reads an OctoMap file with the octomap library: `.bt` (binary OcTree) or
/// `.ot` (full tree of type OcTree, ColorOcTree or OcTreeStamped), and
/// returns its occupied leaves (the tree's own occupancy threshold).
/// NotFound (naming the path) if the file does not exist; InvalidArgument if
/// it cannot be read, has another extension, or holds another tree type.
/// O(leaves).
absl::StatusOr<OctomapCells> LoadOctomap(const std::string& path);

/// Marks the cells, with the map at pose X_WM, into `grid`: a voxel is
/// occupied if its cube meets a cell's cube (voxelize.h's convention, so
/// cells finer than the grid are not lost). O(Σ voxels per cell).
void MarkOctomapCells(const OctomapCells& cells, const Eigen::Isometry3d& X_WM,
                      OccupancyGrid* grid);

}  // namespace automoma::sdf
