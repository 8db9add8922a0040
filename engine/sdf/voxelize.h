#pragma once
// Occupancy voxelization of primitives and triangle meshes posed in the
// world frame W (see voxel_grid.h for the grid layout).
//
// Convention (it sets the ESDF's error bound, see esdf.h): a voxel is
// occupied iff its closed cube meets the closed solid, so that
//  (i) every occupied voxel centre lies within h·√3/2 of the solid, and
//  (ii) every point of the solid lies in an occupied voxel.
// How each input meets it:
//  - box: centre inside, else an exact cube-vs-oriented-box separating-axis
//    test (15 axes);
//  - sphere: exact cube-to-centre distance ≤ r;
//  - cylinder: the centre lies within h·√3/2 of the cylinder (exact signed
//    distance); this satisfies (i) and (ii) and is slightly fatter than the
//    cube test;
//  - mesh: every voxel whose cube the surface passes through (triangle–box
//    separating axes), plus, for closed meshes, every voxel whose centre is
//    inside (winding number along +x rays, nonzero rule);
//  - OctoMap cells (octomap_io.h): cube-vs-oriented-cube separating axes.
// Thin features never vanish; gaps narrower than about h·√3 close up.
// All functions OR into the grid (never clear a voxel) and ignore the parts
// of a shape outside it. Cost O(voxels in the shape's bounding box) for
// primitives; O(Σ voxels per triangle box + rows crossed) for meshes.

#include <cstdint>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/mesh.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/sdf/voxel_grid.h"

namespace automoma::sdf {

/// Marks a box, sphere or cylinder with pose X_WG (G as in URDF: centred,
/// cylinder along Gz). Mesh geometries are ignored here (use MarkMesh).
void MarkPrimitive(const Geometry& geometry, const Eigen::Isometry3d& X_WG, OccupancyGrid* grid);

/// How the inside of a mesh is filled.
enum class MeshFill {
  kAuto,           // ray-crossing fill if the mesh is closed, else surface only
  kRayCrossing,    // always ray-crossing fill (trust the mesh to be closed)
  kWindingNumber,  // generalised winding number at each voxel centre in the
                   // mesh's bounding box: robust to holes, O(voxels · M)
  kSurfaceOnly,
};

/// Marks a mesh whose vertices are given in W (transform it first with
/// geometry::TransformMesh).
void MarkMesh(const geometry::TriangleMesh& mesh_W, OccupancyGrid* grid,
              MeshFill fill = MeshFill::kAuto);

/// Whether the box A (centre Ao, half extents half_a, axes of A) and the
/// oriented box B (centre Bo at p_AoBo_A, rotation R_AB, half extents
/// half_b) intersect (closed boxes; Gottschalk's 15-axis test). O(1).
bool BoxBoxOverlap(const Eigen::Vector3d& half_a, const Eigen::Matrix3d& R_AB,
                   const Eigen::Vector3d& p_AoBo_A, const Eigen::Vector3d& half_b);

/// Whether triangle (a, b, c) intersects the closed axis-aligned box with
/// the given centre and half extents (Akenine-Möller's 13-axis separating
/// axis test). O(1).
bool TriangleBoxOverlap(const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half_extents,
                        const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c);

/// Index range [lo, hi] (inclusive, clamped to the grid; empty if lo > hi
/// on an axis) of the voxels whose cubes meet the box [min_W, max_W].
void VoxelRange(const GridSpec& spec, const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                Eigen::Vector3i* lo, Eigen::Vector3i* hi);

}  // namespace automoma::sdf
