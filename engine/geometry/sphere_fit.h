#pragma once
// Collision spheres fitted to a link's (or object's) collision geometry.
//
// Model. A link L is approximated by spheres (centre p_LoC_L, radius r, m).
// The planner inflates every sphere by the collision buffer b when it checks
// collisions, so the inflated spheres should cover the surface while the
// spheres themselves stick out of it as little as possible. For a sample P
// of the surface (area-uniform), P is *covered* when
//   min_i (|P − C_i| − r_i) ≤ b,
// coverage is the covered fraction of samples, and overshoot is
//   max_i (r_i + φ(C_i)),
// φ the signed distance to the solid (negative inside): by the 1-Lipschitz
// property no point of sphere i is farther than r_i + φ(C_i) outside the
// solid (tight for convex regions).
//
// Method (greedy set cover; k-means is offered for comparison and needs
// 2–5× more spheres for the same coverage, see bench/RESULTS.md):
//  1. Merge the geometries into one mesh in L; split it into connected
//     components (after welding coincident vertices).
//  2. Candidate centres: interior lattice points (spacing clamp(longest
//     extent / lattice_divisions, b/4, b)) and medial-axis points from the
//     shrinking-ball construction at fitting samples (the largest inscribed
//     ball touching the surface there). A candidate's radius is its
//     depth + a (a = `overshoot`; a < 0 shrinks), depth = max over the
//     components containing it of the distance to that component's surface
//     (so overlapping convex pieces are handled).
//  3. Lazy greedy set cover of the fitting samples (16 per b² of area, at
//     most max_samples) by the candidates' balls of radius r + b, until
//     `fit_coverage` of them are covered or `max_spheres` are chosen
//     (ln(n)-approximate).
//  4. Align (paper §IV-B): translate all centres so that the centroid of the
//     spheres' union volume moves onto the solid's centroid, by at most
//     max_centroid_shift; then top up the cover from the candidates.
//  5. Report coverage on an independent set of 2× as many samples.
//
// Defaults (b = 1 cm, a = 5 mm) give coverage ≥ 0.997 on every Franka
// collision mesh with 3–32 spheres per link (155 for the arm and hand), and
// ≥ 0.995 on the Sektion door, drawer, handle and knob meshes (measured,
// tests/geometry/sphere_fit_test.cc). Large thin panels need many spheres
// (the Sektion door: ~260); static links belong in the scene ESDF instead.
//
// Cost: O(K·log M) distance queries for K candidates on an M-triangle mesh,
// plus ball queries over a uniform grid of the samples; ~0.1–0.5 s of CPU
// per robot link, a few seconds for a large thin object.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma::geometry {

struct Sphere {
  Eigen::Vector3d p_LoC_L = Eigen::Vector3d::Zero();  // centre in the link frame (m)
  double radius = 0.0;                                // m
};

enum class SphereFitMethod {
  kGreedyCover,  // the default (see above)
  kKMeans,       // k-means of the interior lattice points, k grown until the
                 // target is met; radius = depth of each centroid − s
};

struct SphereFitOptions {
  /// b: the buffer the planner inflates spheres by; coverage counts surface
  /// points within b of a sphere.
  double collision_buffer = 0.01;
  /// a: each candidate sphere's radius is its depth + a, so spheres stick
  /// out of the geometry by at most a (before alignment). a < 0 shrinks
  /// (the paper's "shrink slightly" for object links that rest against
  /// other surfaces): spheres are then inscribed in the geometry offset
  /// inward by −a. Requires −b < a.
  double overshoot = 0.005;
  /// Stop adding spheres once this fraction of fitting samples is covered.
  double fit_coverage = 0.998;
  int max_spheres = 1024;
  /// Smallest sphere kept (m).
  double min_radius = 0.002;
  /// Interior candidate lattice: clamp(longest extent / divisions, b/4, b).
  int lattice_divisions = 40;
  /// Fitting samples: clamp(16·area/b², min, max); evaluation: 2× as many.
  int min_samples = 2000;
  int max_samples = 200000;
  bool align_centroid = true;
  /// The alignment translation is clamped to this length (m): on thin or
  /// hollow parts the sphere union's centroid is biased by the overshoot and
  /// a full shift would push spheres out of the geometry.
  double max_centroid_shift = 0.002;
  SphereFitMethod method = SphereFitMethod::kGreedyCover;
  std::uint64_t seed = 1;
};

struct SphereFitReport {
  int num_spheres = 0;
  /// Fraction of evaluation samples within collision_buffer of a sphere.
  double coverage = 0.0;
  /// Largest min_i(|P − C_i| − r_i) over evaluation samples (m).
  double max_gap = 0.0;
  /// max_i (r_i + φ(C_i)) (m); ≤ overshoot + centroid_shift.
  double overshoot = 0.0;
  /// |solid centroid − sphere-union centroid| before alignment (m).
  double centroid_error = 0.0;
  /// |translation| applied by the centroid alignment (m).
  double centroid_shift = 0.0;
  int num_candidates = 0;
  int num_fit_samples = 0;
  int num_eval_samples = 0;
};

struct SphereFit {
  std::vector<Sphere> spheres;
  SphereFitReport report;
};

/// Fits spheres to a mesh given in the link frame L (see the header comment).
/// InvalidArgument for an empty mesh, a non-positive buffer, overshoot ≤ −b,
/// max_spheres < 1, min_radius ≤ 0, fit_coverage outside (0, 1], or a
/// geometry too thin to hold a sphere of min_radius. Deterministic for given
/// options.
absl::StatusOr<SphereFit> FitSpheres(const TriangleMesh& mesh_L,
                                     const SphereFitOptions& options = {});

/// Fits spheres to all collision geometries of a link: each is turned into
/// a mesh (MeshFromGeometry), posed by its X_LG, and merged.
/// Errors as MeshFromGeometry and FitSpheres; InvalidArgument if the link
/// has no collision geometry.
absl::StatusOr<SphereFit> FitLinkSpheres(const LinkDescription& link,
                                         const SphereFitOptions& options = {});

/// Coverage, gap and overshoot of given spheres against a mesh in L, on
/// about `num_samples` area-uniform samples of its outer surface (see the
/// header comment); a default report for an empty mesh. O(N + S·M).
SphereFitReport EvaluateSpheres(const TriangleMesh& mesh_L, std::span<const Sphere> spheres,
                                double collision_buffer, int num_samples, std::uint64_t seed);

}  // namespace automoma::geometry
