#include "engine/sdf/voxelize.h"

#include <algorithm>
#include <cmath>

namespace automoma::sdf {

void VoxelRange(const GridSpec& spec, const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((min_W[a] - spec.origin_W[a]) / spec.resolution);
    const double h = std::floor((max_W[a] - spec.origin_W[a]) / spec.resolution);
    (*lo)[a] = static_cast<int>(std::clamp(l, 0.0, static_cast<double>(spec.dims[a])));
    (*hi)[a] = static_cast<int>(std::clamp(h, -1.0, static_cast<double>(spec.dims[a] - 1)));
  }
}

namespace {

Eigen::AlignedBox3d WorldBox(const Eigen::Vector3d& half_G, const Eigen::Isometry3d& X_WG) {
  const Eigen::Vector3d half_W = X_WG.linear().cwiseAbs() * half_G;
  return {X_WG.translation() - half_W, X_WG.translation() + half_W};
}

// Calls inside(p_GoC_G) for the centre C of every voxel within `pad` of
// box_W and marks the voxel when it returns true.
template <typename Inside>
void MarkCentres(const Eigen::AlignedBox3d& box_W, const Eigen::Isometry3d& X_WG, Inside inside,
                 OccupancyGrid* grid, double pad = 0.0) {
  const GridSpec& spec = grid->spec;
  Eigen::Vector3i lo, hi;
  const Eigen::Vector3d padding = Eigen::Vector3d::Constant(pad);
  VoxelRange(spec, box_W.min() - padding, box_W.max() + padding, &lo, &hi);
  const Eigen::Isometry3d X_GW = X_WG.inverse();
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        std::uint8_t& v = grid->at(i, j, k);
        if (v == 0 && inside(X_GW * spec.VoxelCentre(i, j, k))) v = 1;
      }
    }
  }
}

void MarkSurface(const geometry::TriangleMesh& mesh_W, OccupancyGrid* grid) {
  const GridSpec& spec = grid->spec;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * spec.resolution);
  for (int t = 0; t < mesh_W.num_triangles(); ++t) {
    const Eigen::Vector3d a = mesh_W.vertices.row(mesh_W.triangles(t, 0)).transpose();
    const Eigen::Vector3d b = mesh_W.vertices.row(mesh_W.triangles(t, 1)).transpose();
    const Eigen::Vector3d c = mesh_W.vertices.row(mesh_W.triangles(t, 2)).transpose();
    Eigen::Vector3i lo, hi;
    VoxelRange(spec, a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), &lo, &hi);
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int i = lo.x(); i <= hi.x(); ++i) {
          std::uint8_t& v = grid->at(i, j, k);
          if (v == 0 && TriangleBoxOverlap(spec.VoxelCentre(i, j, k), half, a, b, c)) v = 1;
        }
      }
    }
  }
}

}  // namespace

void MarkPrimitive(const Geometry& geometry, const Eigen::Isometry3d& X_WG, OccupancyGrid* grid) {
  const double h = grid->spec.resolution;
  const Eigen::Vector3d voxel_half = Eigen::Vector3d::Constant(0.5 * h);
  switch (geometry.kind) {
    case Geometry::Kind::kBox: {
      const Eigen::Vector3d half = 0.5 * geometry.box_size;
      const Eigen::Matrix3d R_WG = X_WG.linear();
      const Eigen::Vector3d p_WoGo_W = X_WG.translation();
      MarkCentres(
          WorldBox(half, X_WG), X_WG,
          [&](const Eigen::Vector3d& p_GoC_G) {
            if ((p_GoC_G.cwiseAbs() - half).maxCoeff() <= 0.0) return true;
            // Voxel cube (axis-aligned in W, centre C) against the box.
            const Eigen::Vector3d p_CGo_W = p_WoGo_W - X_WG * p_GoC_G;
            return BoxBoxOverlap(voxel_half, R_WG, p_CGo_W, half);
          },
          grid, h);
      break;
    }
    case Geometry::Kind::kSphere: {
      const double r = geometry.radius;
      const Eigen::Matrix3d R_WG = X_WG.linear();
      MarkCentres(
          WorldBox(Eigen::Vector3d::Constant(r), X_WG), X_WG,
          [&](const Eigen::Vector3d& p_GoC_G) {
            // Closest point of the voxel cube to the sphere centre.
            const Eigen::Vector3d p_CGo_W = -(R_WG * p_GoC_G);
            const Eigen::Vector3d gap = (p_CGo_W.cwiseAbs() - voxel_half).cwiseMax(0.0);
            return gap.squaredNorm() <= r * r;
          },
          grid, h);
      break;
    }
    case Geometry::Kind::kCylinder: {
      const double r = geometry.radius, hz = 0.5 * geometry.length;
      const double reach = 0.5 * std::sqrt(3.0) * h;
      MarkCentres(
          WorldBox(Eigen::Vector3d(r, r, hz), X_WG), X_WG,
          [&](const Eigen::Vector3d& p) {
            const double radial = std::hypot(p.x(), p.y()) - r;
            const double axial = std::abs(p.z()) - hz;
            const double sdf = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) +
                               std::min(std::max(radial, axial), 0.0);
            return sdf <= reach;
          },
          grid, h);
      break;
    }
    case Geometry::Kind::kMesh:
      return;
  }
}

void MarkMesh(const geometry::TriangleMesh& mesh_W, OccupancyGrid* grid, MeshFill fill) {
  if (mesh_W.empty()) return;
  MarkSurface(mesh_W, grid);
  const GridSpec& spec = grid->spec;
  if (fill == MeshFill::kAuto) {
    fill = geometry::IsClosed(mesh_W) ? MeshFill::kRayCrossing : MeshFill::kSurfaceOnly;
  }
  if (fill == MeshFill::kRayCrossing) {
    geometry::Lattice lattice;
    lattice.origin = spec.origin_W + Eigen::Vector3d::Constant(0.5 * spec.resolution);
    lattice.spacing = spec.resolution;
    lattice.dims = spec.dims;
    geometry::MarkInsideLattice(mesh_W, lattice, grid->data);
  } else if (fill == MeshFill::kWindingNumber) {
    const Eigen::AlignedBox3d box = geometry::BoundingBox(mesh_W);
    MarkCentres(
        box, Eigen::Isometry3d::Identity(),
        [&](const Eigen::Vector3d& p) { return geometry::IsInside(mesh_W, p); }, grid);
  }
}

bool BoxBoxOverlap(const Eigen::Vector3d& half_a, const Eigen::Matrix3d& R_AB,
                   const Eigen::Vector3d& p_AoBo_A, const Eigen::Vector3d& half_b) {
  const Eigen::Matrix3d abs_R = R_AB.cwiseAbs().array() + 1e-12;
  const Eigen::Vector3d& t = p_AoBo_A;
  for (int i = 0; i < 3; ++i) {  // A's axes
    if (std::abs(t[i]) > half_a[i] + abs_R.row(i).dot(half_b)) return false;
  }
  for (int j = 0; j < 3; ++j) {  // B's axes
    if (std::abs(R_AB.col(j).dot(t)) > abs_R.col(j).dot(half_a) + half_b[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {  // A_i × B_j
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = half_a[i1] * abs_R(i2, j) + half_a[i2] * abs_R(i1, j);
      const double rb = half_b[j1] * abs_R(i, j2) + half_b[j2] * abs_R(i, j1);
      const double proj = std::abs(t[i2] * R_AB(i1, j) - t[i1] * R_AB(i2, j));
      if (proj > ra + rb) return false;
    }
  }
  return true;
}

bool TriangleBoxOverlap(const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half_extents,
                        const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = a - box_centre, v1 = b - box_centre, v2 = c - box_centre;
  const Eigen::Vector3d& h = half_extents;
  // Box face normals: the triangle's box against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > h[k] || std::max({v0[k], v1[k], v2[k]}) < -h[k]) {
      return false;
    }
  }
  // Triangle normal: the plane against the box.
  const Eigen::Vector3d e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  const Eigen::Vector3d n = e0.cross(e1);
  const double plane_r = h.dot(n.cwiseAbs());
  if (std::abs(n.dot(v0)) > plane_r) return false;
  // The nine edge × axis cross products.
  const Eigen::Vector3d edges[3] = {e0, e1, e2};
  for (const Eigen::Vector3d& e : edges) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k).cross(e);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = h.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

}  // namespace automoma::sdf
