#pragma once
// Triangle meshes: loading (assimp), primitive tessellation and mesh utilities.
//
// Frames and units (see engine/kinematics/kinematic_tree.h for the notation):
// a TriangleMesh stores vertex positions p_MoV_M in its own frame M, in
// metres. Functions that take a pose say which frame the result is in.
// Triangles are index triples into `vertices`, counter-clockwise when seen
// from outside (outward normal n = (v1 − v0) × (v2 − v0) / |·|).

#include <cstdint>
#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma::geometry {

/// N×3 vertex positions (row i = p_MoVi_M, metres), row-major so that
/// `data()` is a flat x,y,z,x,y,z,... array for kernels.
using MeshVertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// M×3 vertex indices, row-major (flat i0,i1,i2,i0,... array).
using MeshTriangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriangleMesh {
  MeshVertices vertices;
  MeshTriangles triangles;

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_triangles() const { return static_cast<int>(triangles.rows()); }
  bool empty() const { return triangles.rows() == 0; }
};

// ---------------------------------------------------------------------------
// Loading.

/// Loads every triangle of a mesh file (OBJ, STL, DAE, GLB/glTF, and anything
/// else assimp reads), merging all meshes of the file into one, each vertex
/// mapped through its node's accumulated transform (so the result is in the
/// file's root frame), then multiplied component-wise by `scale` (URDF
/// <mesh scale>). Points and lines are dropped; polygons are triangulated;
/// identical vertices are joined (so STL soups become indexed meshes).
///
/// Units and axes:
///  - COLLADA: the file's <asset><unit meter="s"/> is honoured: the result is
///    in metres. Whether the installed assimp applies the unit itself is
///    probed once per process (on an in-memory file), and the scale is applied
///    here exactly when assimp does not. The COLLADA <up_axis> is ignored (no
///    Z_UP → Y_UP rotation), as ROS (RViz, MoveIt geometric_shapes) does, so
///    that URDF meshes come out in the frame their authors saw.
///  - glTF/GLB: node transforms as assimp returns them, no axis change (glTF
///    is Y-up; a URDF that uses it carries the rotation in its <origin>).
///  - OBJ/STL have no unit: coordinates are taken as metres.
/// A negative scale product (mirroring) or node transform flips triangle
/// order so normals stay outward.
///
/// With `files` (file_access.h; null = every path) the path is resolved
/// first and the file the resolver returns is read.
///
/// Errors: NotFound (naming the path) when the file does not exist;
/// InvalidArgument when it exists but cannot be parsed, holds no triangles,
/// or `scale` has a zero or non-finite component; the resolver's
/// PermissionDenied.
/// Cost: O(file size).
absl::StatusOr<TriangleMesh> LoadMesh(const std::string& path,
                                      const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                                      const FileResolver* files = nullptr);

// ---------------------------------------------------------------------------
// Primitives, in their geometry frame G (URDF conventions: box and sphere
// centred at Go, cylinder centred at Go with its axis along Gz).

struct TessellationOptions {
  /// Cylinder: vertices per rim (≥ 3). The rims are inscribed polygons.
  int cylinder_segments = 32;
  /// Sphere: icosahedron subdivision levels (0..6); 20·4^k triangles with
  /// vertices on the sphere (the mesh is inscribed, so it lies inside it).
  int sphere_subdivisions = 3;
};

/// 12-triangle box of full extents `size` (m), 8 vertices.
TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size);
/// Closed cylinder, radius and length in m, `segments` ≥ 3 per rim.
TriangleMesh MakeCylinderMesh(double radius, double length, int segments = 32);
/// Icosphere of radius `radius` (m), subdivision level 0..6.
TriangleMesh MakeSphereMesh(double radius, int subdivisions = 3);

/// Mesh of a kinematic-tree geometry in its own frame G: primitives are
/// tessellated, meshes are loaded from `mesh_path` with `mesh_scale`.
/// Errors: InvalidArgument for non-positive primitive sizes; as LoadMesh.
absl::StatusOr<TriangleMesh> MeshFromGeometry(const Geometry& geometry,
                                              const TessellationOptions& options = {});

// ---------------------------------------------------------------------------
// Utilities.

/// Returns the mesh with every vertex mapped p_AoV_A = X_AM · p_MoV_M. O(N).
TriangleMesh TransformMesh(const TriangleMesh& mesh_M, const Eigen::Isometry3d& X_AM);

/// Appends `src` (same frame as `dst`) to `dst`, reindexing its triangles. O(N+M).
void AppendMesh(const TriangleMesh& src, TriangleMesh* dst);

/// Axis-aligned bounding box of the vertices (empty box for no vertices). O(N).
Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh);

/// Σ triangle areas (m²). O(M).
double SurfaceArea(const TriangleMesh& mesh);

struct VolumeProperties {
  /// Signed enclosed volume (m³) by the divergence theorem: positive for an
  /// outward-oriented closed mesh. Meaningless if the mesh is not closed.
  double volume = 0.0;
  /// Centroid of the enclosed solid, p_MoC_M; the area-weighted surface
  /// centroid when |volume| is negligible (open or flat meshes).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
/// Volume and centroid of the enclosed solid. O(M).
VolumeProperties ComputeVolumeProperties(const TriangleMesh& mesh);

/// Points drawn uniformly over the surface area (area-weighted triangle
/// choice, uniform barycentric point), with the unit outward normal of the
/// triangle each lies on. Deterministic for a given seed. O(M + n log M).
struct SurfaceSamples {
  MeshVertices points;   // n×3, p_MoS_M
  MeshVertices normals;  // n×3, unit, in M
};
SurfaceSamples SampleSurface(const TriangleMesh& mesh, int count, std::uint64_t seed);

/// True iff the mesh is closed (watertight and consistently oriented): after
/// welding vertices at identical positions, every directed edge (a→b) is
/// matched by as many reverse edges (b→a). Unions of closed meshes, also
/// overlapping ones, are closed. O((N + M) log(N + M)).
bool IsClosed(const TriangleMesh& mesh);

/// Generalised winding number of the mesh around point Q (p_MoQ_M):
/// w = Σ Ω_t / 4π over triangles, Ω_t the signed solid angle
/// (Van Oosterom–Strackee). w ≈ 1 inside and 0 outside a closed
/// outward-oriented mesh (k inside k overlapping closed parts); degrades
/// gracefully for small holes. O(M).
double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p_MoQ_M);

/// Inside test: |WindingNumber| ≥ 0.5 (insensitive to a globally flipped
/// orientation). O(M).
bool IsInside(const TriangleMesh& mesh, const Eigen::Vector3d& p_MoQ_M);

/// A regular lattice of points p_i,j,k = origin + (i, j, k)·spacing (metres,
/// in the lattice frame), i < dims.x() etc., flat index i + nx·(j + ny·k).
struct Lattice {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double spacing = 1.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::int64_t size() const { return std::int64_t{dims.x()} * dims.y() * dims.z(); }
};

/// For every lattice point, whether it is inside the mesh (given in the
/// lattice frame), by casting a ray along +x through each lattice row and
/// summing the signed crossings of the triangles it passes (the winding
/// number along the ray; nonzero = inside, so overlapping closed parts and a
/// flipped orientation are fine). Rays through shared edges and vertices are
/// counted once (canonical edge functions with a top-left rule). Sets
/// out[idx] = 1 for inside points and leaves the others untouched, so several
/// meshes can be OR-ed into one mask. Only meaningful for closed meshes.
/// Requires out.size() == lattice.size(). Cost O(M·r + C log C) for r rows per
/// triangle footprint and C crossings.
void MarkInsideLattice(const TriangleMesh& mesh, const Lattice& lattice,
                       std::span<std::uint8_t> out);

}  // namespace automoma::geometry
