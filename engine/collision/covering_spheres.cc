#include "engine/collision/covering_spheres.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"

namespace automoma::collision {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Radii are padded by this (m) so that points exactly on a cell corner stay
// inside after rounding.
constexpr double kRadiusPad = 1e-9;

struct GridChoice {
  Eigen::Vector3i n = Eigen::Vector3i::Ones();
  double overshoot = kInf;
  int count = 0;
};

// Worst overshoot of the cell spheres of a box grid beyond a face: the
// sphere of a face cell reaches ρ − h_i/2 beyond face i.
double GridOvershoot(const Eigen::Vector3d& size, const Eigen::Vector3i& n) {
  const Eigen::Vector3d h = size.cwiseQuotient(n.cast<double>());
  return 0.5 * h.norm() - 0.5 * h.minCoeff();
}

GridChoice ChooseGrid(const Eigen::Vector3d& size, int max_cells, double max_overshoot) {
  GridChoice best_feasible, best_any;
  best_feasible.count = std::numeric_limits<int>::max();
  for (int nx = 1; nx <= max_cells; ++nx) {
    for (int ny = 1; nx * ny <= max_cells; ++ny) {
      for (int nz = 1; nx * ny * nz <= max_cells; ++nz) {
        const Eigen::Vector3i n(nx, ny, nz);
        // A zero extent never needs more than one cell.
        if ((size.x() == 0 && nx > 1) || (size.y() == 0 && ny > 1) || (size.z() == 0 && nz > 1))
          continue;
        const double o = GridOvershoot(size, n);
        const int count = nx * ny * nz;
        if (o <= max_overshoot && (count < best_feasible.count ||
                                   (count == best_feasible.count && o < best_feasible.overshoot))) {
          best_feasible = {n, o, count};
        }
        if (o < best_any.overshoot - 1e-12 ||
            (std::abs(o - best_any.overshoot) <= 1e-12 && count < best_any.count)) {
          best_any = {n, o, count};
        }
      }
    }
  }
  return best_feasible.count != std::numeric_limits<int>::max() ? best_feasible : best_any;
}

// Spheres of the grid cells of the box [-size/2, size/2] (frame B) that
// `keep(lo, hi)` accepts, mapped to L by X_LB.
template <typename Keep>
std::vector<SphereSpec> GridSpheres(const Eigen::Vector3d& size, const Eigen::Vector3i& n,
                                    const Eigen::Isometry3d& X_LB, const Keep& keep) {
  std::vector<SphereSpec> out;
  const Eigen::Vector3d h = size.cwiseQuotient(n.cast<double>());
  const double radius = 0.5 * h.norm() + kRadiusPad;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d lo = -0.5 * size + h.cwiseProduct(Eigen::Vector3d(i, j, k));
        const Eigen::Vector3d hi = lo + h;
        if (!keep(lo, hi)) continue;
        out.push_back({X_LB * (0.5 * (lo + hi)), radius});
      }
    }
  }
  return out;
}

// Akenine-Möller triangle–box overlap (separating axis theorem), box centred
// at c with half-extents e, axis-aligned.
bool TriangleOverlapsBox(const Eigen::Vector3d& c, const Eigen::Vector3d& e,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& d) {
  const Eigen::Vector3d v0 = a - c, v1 = b - c, v2 = d - c;
  const Eigen::Vector3d f[3] = {v1 - v0, v2 - v1, v0 - v2};
  // 9 edge cross-product axes.
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i).cross(f[k]);
      if (axis.squaredNorm() < 1e-30) continue;
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = e.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  // 3 box face normals.
  for (int i = 0; i < 3; ++i) {
    if (std::min({v0[i], v1[i], v2[i]}) > e[i] || std::max({v0[i], v1[i], v2[i]}) < -e[i])
      return false;
  }
  // Triangle normal.
  const Eigen::Vector3d normal = f[0].cross(f[1]);
  const double r = e.dot(normal.cwiseAbs());
  const double s = normal.dot(v0);
  return std::abs(s) <= r;
}

std::vector<SphereSpec> BoxSpheres(const Eigen::Vector3d& size, const Eigen::Isometry3d& X_LG,
                                   const CoveringSphereOptions& options) {
  const GridChoice g = ChooseGrid(size, options.max_spheres, options.max_overshoot);
  return GridSpheres(size, g.n, X_LG,
                     [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; });
}

std::vector<SphereSpec> CylinderSpheres(double R, double L, const Eigen::Isometry3d& X_LG,
                                        const CoveringSphereOptions& options) {
  // (a) axial slabs.
  int best_n = 1;
  double best_o = kInf;
  bool best_feasible = false;
  for (int n = 1; n <= options.max_spheres; ++n) {
    const double t = L / n;
    const double rs = std::sqrt(R * R + 0.25 * t * t);
    const double o = std::max(rs - R, rs - 0.5 * t);
    const bool feasible = o <= options.max_overshoot;
    if (feasible && !best_feasible) {
      best_n = n, best_o = o, best_feasible = true;
      break;  // the smallest feasible n
    }
    if (o < best_o) best_n = n, best_o = o;
  }
  std::vector<SphereSpec> slabs;
  {
    const double t = L / best_n;
    const double rs = std::sqrt(R * R + 0.25 * t * t) + kRadiusPad;
    for (int i = 0; i < best_n; ++i) {
      slabs.push_back({X_LG * Eigen::Vector3d(0, 0, -0.5 * L + (i + 0.5) * t), rs});
    }
  }
  // (b) bounding-box grid, cells that meet the cylinder.
  const Eigen::Vector3d size(2 * R, 2 * R, L);
  const GridChoice g = ChooseGrid(size, options.max_spheres, options.max_overshoot);
  double radial_reach = 0.0;
  const Eigen::Vector3d h = size.cwiseQuotient(g.n.cast<double>());
  const double rho = 0.5 * h.norm();
  std::vector<SphereSpec> grid =
      GridSpheres(size, g.n, X_LG, [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
        // Closest point of the cell's xy rectangle to the axis.
        const double cx = std::clamp(0.0, lo.x(), hi.x()), cy = std::clamp(0.0, lo.y(), hi.y());
        if (cx * cx + cy * cy > R * R) return false;
        const Eigen::Vector3d mid = 0.5 * (lo + hi);
        radial_reach = std::max(radial_reach, std::hypot(mid.x(), mid.y()) + rho);
        return true;
      });
  const double grid_o = std::max(radial_reach - R, rho - 0.5 * h.z());
  const bool grid_feasible = grid_o <= options.max_overshoot;
  if (best_feasible && grid_feasible) return slabs.size() <= grid.size() ? slabs : grid;
  if (best_feasible) return slabs;
  if (grid_feasible) return grid;
  return best_o <= grid_o ? slabs : grid;
}

absl::StatusOr<std::vector<SphereSpec>> MeshSpheres(const geometry::TriangleMesh& mesh,
                                                    const Eigen::Isometry3d& X_LG,
                                                    const CoveringSphereOptions& options) {
  if (mesh.num_vertices() == 0) return absl::InvalidArgumentError("FitCoveringSpheres: empty mesh");
  // Principal axes of the vertices.
  const Eigen::Vector3d mean = mesh.vertices.colwise().mean().transpose();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Eigen::Vector3d d = mesh.vertices.row(i).transpose() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d R_GB = eig.eigenvectors();
  if (R_GB.determinant() < 0) R_GB.col(0) = -R_GB.col(0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Eigen::Vector3d p = R_GB.transpose() * (mesh.vertices.row(i).transpose() - mean);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Isometry3d X_GB = Eigen::Isometry3d::Identity();
  X_GB.linear() = R_GB;
  X_GB.translation() = mean + R_GB * (0.5 * (lo + hi));
  const Eigen::Vector3d size = (hi - lo).cwiseMax(0.0);
  const GridChoice g = ChooseGrid(size, options.max_spheres, options.max_overshoot);
  const Eigen::Vector3i n = g.n;
  const Eigen::Vector3d h = size.cwiseQuotient(n.cast<double>());
  // Cells crossed by a triangle (B frame, box centred at the origin).
  std::vector<char> keep(static_cast<size_t>(n.prod()), 0);
  auto cell_index = [&](int i, int j, int k) { return i + n.x() * (j + n.y() * k); };
  const Eigen::Isometry3d X_BG = X_GB.inverse();
  const Eigen::Vector3d half = 0.5 * size;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    Eigen::Vector3d v[3];
    for (int c = 0; c < 3; ++c) v[c] = X_BG * mesh.vertices.row(mesh.triangles(t, c)).transpose();
    const Eigen::Vector3d tlo = v[0].cwiseMin(v[1]).cwiseMin(v[2]),
                          thi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
    Eigen::Vector3i i0, i1;
    for (int a = 0; a < 3; ++a) {
      if (h[a] <= 0) {
        i0[a] = i1[a] = 0;
        continue;
      }
      i0[a] = std::clamp(static_cast<int>(std::floor((tlo[a] + half[a]) / h[a])), 0, n[a] - 1);
      i1[a] = std::clamp(static_cast<int>(std::floor((thi[a] + half[a]) / h[a])), 0, n[a] - 1);
    }
    for (int k = i0.z(); k <= i1.z(); ++k) {
      for (int j = i0.y(); j <= i1.y(); ++j) {
        for (int i = i0.x(); i <= i1.x(); ++i) {
          char& kc = keep[cell_index(i, j, k)];
          if (kc) continue;
          const Eigen::Vector3d c =
              -half + h.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
          // Pad the box slightly so triangles on a shared face count for both cells.
          const Eigen::Vector3d e = 0.5 * h + Eigen::Vector3d::Constant(1e-9);
          if (TriangleOverlapsBox(c, e, v[0], v[1], v[2])) kc = 1;
        }
      }
    }
  }
  std::vector<SphereSpec> out;
  const double radius = 0.5 * h.norm() + kRadiusPad;
  const Eigen::Isometry3d X_LB = X_LG * X_GB;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d c_B =
            -half + h.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
        if (!keep[cell_index(i, j, k)] && !geometry::IsInside(mesh, X_GB * c_B)) continue;
        out.push_back({X_LB * c_B, radius});
      }
    }
  }
  return out;
}

}  // namespace

Eigen::Vector3i ChooseCoveringGrid(const Eigen::Vector3d& size, int max_cells,
                                   double max_overshoot) {
  return ChooseGrid(size, std::max(1, max_cells), max_overshoot).n;
}

absl::StatusOr<std::vector<SphereSpec>> FitCoveringSpheres(const Geometry& geometry,
                                                           const Eigen::Isometry3d& X_LG,
                                                           const CoveringSphereOptions& options,
                                                           const geometry::TriangleMesh* mesh) {
  if (options.max_spheres < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("FitCoveringSpheres: max_spheres must be >= 1, got ", options.max_spheres));
  }
  switch (geometry.kind) {
    case Geometry::Kind::kSphere:
      if (!(geometry.radius > 0))
        return absl::InvalidArgumentError("FitCoveringSpheres: sphere radius must be > 0");
      return std::vector<SphereSpec>{{X_LG.translation(), geometry.radius}};
    case Geometry::Kind::kBox:
      if (!(geometry.box_size.minCoeff() > 0) || !geometry.box_size.allFinite()) {
        return absl::InvalidArgumentError("FitCoveringSpheres: box sizes must be > 0");
      }
      return BoxSpheres(geometry.box_size, X_LG, options);
    case Geometry::Kind::kCylinder:
      if (!(geometry.radius > 0) || !(geometry.length > 0) || !std::isfinite(geometry.radius) ||
          !std::isfinite(geometry.length)) {
        return absl::InvalidArgumentError(
            "FitCoveringSpheres: cylinder radius and length must be > 0");
      }
      return CylinderSpheres(geometry.radius, geometry.length, X_LG, options);
    case Geometry::Kind::kMesh: {
      if (mesh != nullptr) return MeshSpheres(*mesh, X_LG, options);
      AUTOMOMA_ASSIGN_OR_RETURN(const geometry::TriangleMesh loaded,
                                geometry::LoadMesh(geometry.mesh_path, geometry.mesh_scale));
      return MeshSpheres(loaded, X_LG, options);
    }
  }
  return absl::InvalidArgumentError("FitCoveringSpheres: unknown geometry kind");
}

}  // namespace automoma::collision
