#pragma once
// Trilinear ESDF lookups over a raw float array: the kernel that CPU threads
// and (later) CUDA run unchanged. No Eigen, no allocation, no branches on
// status.
//
// Field model. Nodes sit at voxel centres c_ijk = o + (i+½, j+½, k+½)·h
// holding signed distances φ_ijk (m, negative inside). For a point Q inside
// the node box [c_000, c_(n−1)], φ(Q) is the trilinear interpolant of the 8
// surrounding nodes and ∇φ(Q) its exact derivative (piecewise bilinear,
// discontinuous across cell faces). Outside the node box, with C the
// closest point of the node box to Q and e = |Q − C|:
//   φ(Q) = sqrt(e² + φ(C)²)  if φ(C) ≥ 0,   φ(Q) = φ(C) + e  otherwise.
// The first is a lower bound on the distance to obstacles inside the box
// (projection onto a convex set), so an optimizer never sees the field
// vanish at the box edge; both are continuous in Q and have gradients.

#include <cmath>
#include <cstdint>

#include "engine/sdf/voxel_grid.h"

namespace automoma::sdf {

/// A read-only view of a signed distance grid (see voxel_grid.h for layout).
struct EsdfView {
  const float* data = nullptr;   // nx·ny·nz values (m), x fastest
  double origin[3] = {0, 0, 0};  // p_WoG_W, the grid's min corner (m)
  double resolution = 0.0;       // h (m)
  int dims[3] = {0, 0, 0};       // nx, ny, nz, each ≥ 2
};

/// φ(Q) and ∇φ(Q) (in W, unit-free) for p_WoQ_W = (x, y, z). `grad` may be
/// null. NaN coordinates give NaN. O(1): 8 loads.
AUTOMOMA_HOST_DEVICE inline double EsdfDistance(const EsdfView& v, double x, double y, double z,
                                                double* grad) {
  if (x != x || y != y || z != z) {  // NaN in, NaN out
    if (grad != nullptr) grad[0] = grad[1] = grad[2] = NAN;
    return NAN;
  }
  const double inv_h = 1.0 / v.resolution;
  const double p[3] = {x, y, z};
  int i0[3];
  double t[3];
  double c[3];  // the clamped point C (m)
  bool clamped[3];
  for (int a = 0; a < 3; ++a) {
    const double hi = v.dims[a] - 1.0;
    double u = (p[a] - v.origin[a]) * inv_h - 0.5;  // node coordinate
    clamped[a] = !(u >= 0.0 && u <= hi);
    u = u < 0.0 ? 0.0 : (u > hi ? hi : u);
    int i = static_cast<int>(u);
    if (i > v.dims[a] - 2) i = v.dims[a] - 2;
    i0[a] = i;
    t[a] = u - i;
    c[a] = v.origin[a] + (u + 0.5) * v.resolution;
  }
  const int nx = v.dims[0], ny = v.dims[1];
  const float* d = v.data + VoxelIndex(i0[0], i0[1], i0[2], nx, ny);
  const std::int64_t sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  const double d000 = d[0], d100 = d[1], d010 = d[sy], d110 = d[sy + 1];
  const double d001 = d[sz], d101 = d[sz + 1], d011 = d[sz + sy], d111 = d[sz + sy + 1];
  const double tx = t[0], ty = t[1], tz = t[2];
  // Interpolate along x, then y, then z.
  const double d00 = d000 + tx * (d100 - d000), d10 = d010 + tx * (d110 - d010);
  const double d01 = d001 + tx * (d101 - d001), d11 = d011 + tx * (d111 - d011);
  const double d0 = d00 + ty * (d10 - d00), d1 = d01 + ty * (d11 - d01);
  const double phi_c = d0 + tz * (d1 - d0);
  double g[3] = {0, 0, 0};
  if (grad != nullptr || clamped[0] || clamped[1] || clamped[2]) {
    const double gx0 = (1 - ty) * (d100 - d000) + ty * (d110 - d010);
    const double gx1 = (1 - ty) * (d101 - d001) + ty * (d111 - d011);
    g[0] = ((1 - tz) * gx0 + tz * gx1) * inv_h;
    g[1] = ((1 - tz) * (d10 - d00) + tz * (d11 - d01)) * inv_h;
    g[2] = (d1 - d0) * inv_h;
  }
  if (!(clamped[0] || clamped[1] || clamped[2])) {
    if (grad != nullptr) {
      grad[0] = g[0];
      grad[1] = g[1];
      grad[2] = g[2];
    }
    return phi_c;
  }
  // Outside the node box: C moves only along the unclamped axes.
  double r[3];
  double e2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    r[a] = clamped[a] ? p[a] - c[a] : 0.0;
    e2 += r[a] * r[a];
    if (clamped[a]) g[a] = 0.0;
  }
  const double e = std::sqrt(e2);
  double phi;
  if (phi_c >= 0.0) {
    phi = std::sqrt(e2 + phi_c * phi_c);
    if (grad != nullptr) {
      const double inv = phi > 0.0 ? 1.0 / phi : 0.0;
      for (int a = 0; a < 3; ++a) grad[a] = (r[a] + phi_c * g[a]) * inv;
    }
  } else {
    phi = phi_c + e;
    if (grad != nullptr) {
      const double inv = e > 0.0 ? 1.0 / e : 0.0;
      for (int a = 0; a < 3; ++a) grad[a] = g[a] + r[a] * inv;
    }
  }
  return phi;
}

/// Batched lookups: for q < n, distance[q] = φ(Q_q) and, when `gradient` is
/// not null, gradient[3q..3q+2] = ∇φ(Q_q), where p_WoQq_W = points[3q..3q+2].
/// O(n), no allocation.
inline void EsdfDistanceBatch(const EsdfView& v, const double* points, std::int64_t n,
                              double* distance, double* gradient) {
  for (std::int64_t q = 0; q < n; ++q) {
    distance[q] = EsdfDistance(v, points[3 * q], points[3 * q + 1], points[3 * q + 2],
                               gradient != nullptr ? gradient + 3 * q : nullptr);
  }
}

}  // namespace automoma::sdf
