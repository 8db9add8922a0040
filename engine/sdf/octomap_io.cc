#include "engine/sdf/octomap_io.h"

#include <filesystem>
#include <memory>

#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "engine/sdf/voxelize.h"

namespace automoma::sdf {
namespace {

template <typename Tree>
void CollectOccupied(const Tree& tree, OctomapCells* out) {
  out->resolution = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    out->cells.push_back({Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize()});
  }
}

}  // namespace

absl::StatusOr<OctomapCells> LoadOctomap(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    return absl::NotFoundError(absl::StrCat("octomap file not found: ", path));
  if (!fs::is_regular_file(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat("octomap path is not a regular file: ", path));
  }
  const std::string ext = absl::AsciiStrToLower(fs::path(path).extension().string());
  OctomapCells out;
  if (ext == ".bt") {
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(path)) {
      return absl::InvalidArgumentError(absl::StrCat("cannot read binary octomap ", path));
    }
    out.tree_type = "OcTree";
    CollectOccupied(tree, &out);
    return out;
  }
  if (ext != ".ot") {
    return absl::InvalidArgumentError(absl::StrCat("octomap file must end in .bt or .ot: ", path));
  }
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(path));
  if (tree == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("cannot read octomap ", path));
  }
  out.tree_type = tree->getTreeType();
  if (const auto* t = dynamic_cast<const octomap::OcTree*>(tree.get())) {
    CollectOccupied(*t, &out);
  } else if (const auto* c = dynamic_cast<const octomap::ColorOcTree*>(tree.get())) {
    CollectOccupied(*c, &out);
  } else if (const auto* s = dynamic_cast<const octomap::OcTreeStamped*>(tree.get())) {
    CollectOccupied(*s, &out);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("octomap ", path, " holds an unsupported tree type ", out.tree_type));
  }
  return out;
}

void MarkOctomapCells(const OctomapCells& cells, const Eigen::Isometry3d& X_WM,
                      OccupancyGrid* grid) {
  const GridSpec& spec = grid->spec;
  const Eigen::Matrix3d R_WM = X_WM.linear();
  const Eigen::Matrix3d abs_R = R_WM.cwiseAbs();
  const Eigen::Vector3d voxel_half = Eigen::Vector3d::Constant(0.5 * spec.resolution);
  for (const OccupiedCell& cell : cells.cells) {
    const Eigen::Vector3d p_WoCo_W = X_WM * cell.p_MoC_M;
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * cell.size);
    const Eigen::Vector3d half_W = abs_R * half;
    Eigen::Vector3i lo, hi;
    VoxelRange(spec, p_WoCo_W - half_W, p_WoCo_W + half_W, &lo, &hi);
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int i = lo.x(); i <= hi.x(); ++i) {
          std::uint8_t& v = grid->at(i, j, k);
          if (v == 0 &&
              BoxBoxOverlap(voxel_half, R_WM, p_WoCo_W - spec.VoxelCentre(i, j, k), half)) {
            v = 1;
          }
        }
      }
    }
  }
}

}  // namespace automoma::sdf
