#pragma once
// The lowest world z of a VKC link's collision geometry at an FK state, from
// the tree's geometry and FK alone — independent of FCL and of the sphere
// model (floor tests of the planner and the validator).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/kinematics/model.h"
#include "engine/vkc/vkc.h"

namespace automoma::testing {

/// What LowestPointZ does with a mesh geometry (it has no closed form here).
enum class MeshGeometry {
  kIgnore,  // skip it
  kFail,    // ADD_FAILURE naming the link, and skip it
};

/// Lowest world z of link l's collision geometry at `data`: boxes: the
/// lowest corner, c_z − Σ_k |R_zk| h_k; cylinders: c_z − |a_z| L/2 −
/// r √(1 − a_z²); spheres: c_z − r. +inf for a link without geometry.
inline double LowestPointZ(const Vkc& vkc, const Data& data, int l,
                           MeshGeometry mesh = MeshGeometry::kIgnore) {
  const LinkDescription* link = vkc.tree.FindLink(vkc.model.link_names[l]);
  double z = std::numeric_limits<double>::infinity();
  if (link == nullptr) return z;
  for (const GeometryInstance& g : link->collisions) {
    const Eigen::Isometry3d X_WG = data.X_WL[l] * g.X_LG;
    const double c = X_WG.translation().z();
    const Eigen::Matrix3d& R = X_WG.linear();
    switch (g.geometry.kind) {
      case Geometry::Kind::kBox: {
        const Eigen::Vector3d h = 0.5 * g.geometry.box_size;
        z = std::min(z, c - (std::abs(R(2, 0)) * h.x() + std::abs(R(2, 1)) * h.y() +
                             std::abs(R(2, 2)) * h.z()));
        break;
      }
      case Geometry::Kind::kCylinder: {
        const double az = std::abs(R(2, 2));
        z = std::min(z, c - az * 0.5 * g.geometry.length -
                            g.geometry.radius * std::sqrt(std::max(0.0, 1 - az * az)));
        break;
      }
      case Geometry::Kind::kSphere:
        z = std::min(z, c - g.geometry.radius);
        break;
      case Geometry::Kind::kMesh:
        if (mesh == MeshGeometry::kFail) ADD_FAILURE() << "mesh geometry on " << link->name;
        break;
    }
  }
  return z;
}

}  // namespace automoma::testing
