#pragma once
// Covering spheres: a conservative sphere fit for collision geometry that has
// no sphere model (SphereFitter::kCovering of BuildSphereModel,
// sphere_model.h; the default there is engine/geometry's tighter greedy
// cover, whose union covers the surface only up to a buffer).
//
// Guarantee. For a primitive, every point of the solid lies inside at least
// one returned sphere (the union of spheres contains the geometry). For a
// mesh, the union contains every grid cell that the surface crosses or whose
// centre is inside, hence the whole enclosed solid and the whole surface.
// Conservative covering is what makes "spheres clear of the ESDF by the
// buffer ⇒ collision-free for the exact checker" hold (tests/collision/
// esdf_fcl_agreement_test.cc); the price is overshoot (sphere surface up to
// about one cell half-diagonal outside the geometry).
//
// Method (frames: L link, G geometry; results in L):
//   sphere   → itself;
//   box      → a regular n_x × n_y × n_z grid of cells over the box, one
//              sphere per cell at its centre with the cell's half-diagonal as
//              radius; (n_x, n_y, n_z) is the fewest cells that meet the
//              overshoot target (see CoveringSphereOptions), n_x·n_y·n_z ≤
//              max_spheres;
//   cylinder → the better (smaller worst overshoot) of (a) n axial slabs,
//              spheres on the axis of radius √(R² + (t/2)²), t = length/n,
//              and (b) the box grid over its bounding box, keeping only cells
//              that meet the cylinder;
//   mesh     → the box grid over the mesh's principal-axis bounding box
//              (PCA of the vertices), keeping cells that a triangle overlaps
//              (separating-axis test) or whose centre is inside the mesh.
// Cost: O(max_spheres³) for the grid choice; meshes add O(M·c) for M
// triangles overlapping c cells each, plus one winding-number test per
// remaining cell (O(M)).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma::collision {

/// One sphere in a link frame L: centre p_LoS_L (m) and radius (m).
struct SphereSpec {
  Eigen::Vector3d p_LoS_L = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct CoveringSphereOptions {
  /// Upper bound on the spheres for one geometry (≥ 1).
  int max_spheres = 32;
  /// Target overshoot (m): the fewest cells whose worst face overshoot
  /// (cell half-diagonal − half the smallest cell edge) is at most this;
  /// when no grid within max_spheres reaches it, the grid of least overshoot.
  double max_overshoot = 0.02;
};

/// Spheres (in L) covering `geometry` placed at X_LG. For kMesh, `mesh`
/// (in G) is used when given, else geometry.mesh_path is loaded.
/// Errors: InvalidArgument for non-positive primitive sizes or
/// max_spheres < 1; NotFound/InvalidArgument from LoadMesh.
absl::StatusOr<std::vector<SphereSpec>> FitCoveringSpheres(
    const Geometry& geometry, const Eigen::Isometry3d& X_LG,
    const CoveringSphereOptions& options = {}, const geometry::TriangleMesh* mesh = nullptr);

/// The grid chosen for a box of full extents `size` (m): cell counts per axis
/// by the rule of CoveringSphereOptions, product ≤ max_cells. O(max_cells³).
Eigen::Vector3i ChooseCoveringGrid(const Eigen::Vector3d& size, int max_cells,
                                   double max_overshoot);

}  // namespace automoma::collision
