#pragma once
// Euclidean signed distance fields (ESDF) of static scenes on voxel grids.
//
// Construction. Obstacles are voxelized into an occupancy grid with the
// conservative convention of voxelize.h (a voxel is occupied iff its cube
// meets the solid). Two exact Euclidean distance transforms (edt.h) give, at
// every voxel centre C, D_free(C) = distance to the nearest occupied centre
// and D_occ(C) = distance to the nearest free centre. Then
//   φ(C) = D_free(C)        at free voxels      (≥ h),
//   φ(C) = h − D_occ(C)     at occupied voxels  (≤ 0),
// so the zero level runs through the outermost occupied centres, φ grows by
// h per voxel across the surface, and is negative deeper inside. With no
// occupied voxel at all φ = +L everywhere (L = the grid diagonal), −L with
// no free voxel. Queries interpolate φ trilinearly (esdf_query.h).
//
// Why not the half-voxel convention (occupied iff the centre is inside,
// φ = D_free − h/2 and −(D_occ − h/2)): it is exact to ±h/2 on faces, but at
// a convex edge or corner the nearest occupied centres can sit up to a voxel
// inside along each face normal, so far away φ overestimates the distance
// (the unsafe direction) by up to (√2 − ½)h at edges and (√3 − ½)h at
// corners; tests measured 0.87 h on a rotated box, above the h·√3/2 bound.
// Thin obstacles (< h) can also fall between centres and vanish.
//
// Accuracy. Let d be the exact signed distance and δ = h·√3/2 (half a voxel
// diagonal). Every occupied centre lies within δ of the solid and every
// point of the solid lies in an occupied voxel, hence at free centres
//   |φ − d| ≤ δ,
// and φ ≤ d + δ at every centre (never more than δ optimistic). Measured
// with trilinear interpolation at random points outside random-posed boxes,
// spheres and cylinders (tests/sdf/esdf_test.cc, h = 2 cm): max |φ − d| =
// 0.85–0.86 h, max overestimate 0.12–0.50 h; φ < 0 at every sampled point
// deeper than δ inside. Gaps narrower than about h·√3 between obstacles
// close up (conservatively). ∇φ deviates from the exact unit gradient by at
// most ≈ 2·sqrt(δ/d) outside convex obstacles (measured ≤ 1.0·sqrt(h/d)).
// Only obstacles inside the grid's box are seen.
//
// Cost: O(N) time for N voxels (two EDTs of three separable passes, parallel
// over lines) and 2·4·N bytes of float besides the occupancy.

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/common/stop.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/sdf/esdf_query.h"
#include "engine/sdf/voxel_grid.h"
#include "engine/sdf/voxelize.h"

namespace automoma::sdf {

/// A signed distance field, immutable once built; share it as
/// std::shared_ptr<const Esdf>. All members are const and thread-safe.
class Esdf {
 public:
  explicit Esdf(DistanceGrid grid) : grid_(std::move(grid)) {}

  const GridSpec& spec() const { return grid_.spec; }
  /// φ at voxel centres (m), x fastest.
  std::span<const float> values() const { return grid_.data; }
  float at(int i, int j, int k) const { return grid_.at(i, j, k); }

  /// Raw view for kernels (valid while this Esdf lives).
  EsdfView view() const;

  /// φ(Q) (m) at p_WoQ_W and, if `grad_W` is not null, ∇φ(Q) in W. O(1).
  double Distance(const Eigen::Vector3d& p_WoQ_W, Eigen::Vector3d* grad_W = nullptr) const;

  /// Batched φ and ∇φ: points holds n positions p_WoQ_W as x,y,z triples
  /// (3n doubles), distance receives n values, gradient 3n values or is empty
  /// (not computed). InvalidArgument if the sizes disagree. O(n), no
  /// allocation; parallelise by splitting the span.
  absl::Status DistanceBatch(std::span<const double> points, std::span<double> distance,
                             std::span<double> gradient = {}) const;

 private:
  DistanceGrid grid_;
};

/// One static obstacle: a box, sphere, cylinder or mesh (kinematic_tree.h's
/// Geometry, in its frame G) at pose X_WG.
struct EsdfShape {
  Geometry geometry;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  /// Optional mesh in G that replaces loading geometry.mesh_path (for
  /// callers that cache meshes); only read when geometry.kind is kMesh.
  std::shared_ptr<const geometry::TriangleMesh> mesh;
};

struct EsdfOptions {
  int num_threads = 0;  // 0 = all cores
  MeshFill mesh_fill = MeshFill::kAuto;
};

/// Marks one shape into `grid` (voxelize.h conventions). Loads meshes from
/// disk when EsdfShape::mesh is null. Errors as geometry::LoadMesh, and
/// InvalidArgument for non-positive primitive sizes.
absl::Status MarkShape(const EsdfShape& shape, OccupancyGrid* grid,
                       const EsdfOptions& options = {});

/// ResourceExhausted when a grid of `spec` is larger than an ESDF build may
/// be (limits::kMaxEsdfVoxels: about 9 bytes per voxel while building),
/// naming the dims and the limit. Call before allocating the occupancy.
absl::Status CheckEsdfSize(const GridSpec& spec);

/// DeadlineExceeded / Cancelled for a stop that fired, saying `what` was
/// being built; OK for kNone.
absl::Status StoppedStatus(StopReason reason, const char* what);

/// The ESDF of an occupancy grid (the conventions above).
/// InvalidArgument for an empty or malformed grid, CheckEsdfSize's error.
/// `stop` is polled per line of each distance transform pass (the O(N)
/// bulk): DeadlineExceeded / Cancelled when it fires. O(N).
absl::StatusOr<Esdf> ComputeEsdf(const OccupancyGrid& occupancy, int num_threads = 0,
                                 const StopCondition& stop = {});

/// The ESDF of `shapes` over the box [box_min_W, box_max_W] at `resolution`
/// (m): MakeGridSpec + CheckEsdfSize (before allocating) + MarkShape for
/// each + ComputeEsdf. Errors from those; `stop` is polled between shapes
/// and inside ComputeEsdf.
absl::StatusOr<Esdf> BuildEsdf(std::span<const EsdfShape> shapes, const Eigen::Vector3d& box_min_W,
                               const Eigen::Vector3d& box_max_W, double resolution,
                               const EsdfOptions& options = {}, const StopCondition& stop = {});

}  // namespace automoma::sdf
