#pragma once
// Exact collision checks with FCL 0.7 on the real collision geometry: the
// independent checker that validation uses after the sphere-based optimizer.
//
// Robot side: every <collision> element of every link of the tree a Model
// was compiled from (a robot or a VKC with its object links), posed by
// ForwardKinematics: X_WG = X_WL(q) · X_LG. Boxes, cylinders and spheres
// become FCL primitives (exact); meshes are loaded with geometry::LoadMesh
// (units and scale honoured) and become fcl::BVHModel<fcl::OBBRSSd>.
// World side: a CollisionWorld, a flat list of named shapes/meshes with
// world poses X_WG (scene files are turned into one elsewhere).
//
// Queries at a configuration q:
//  - Check: robot vs world, then robot vs itself (link pairs not ignored by
//    the LinkPairMask of self_collision.h, the same mask the sphere costs
//    use); stops at the first colliding pair and reports its names, FCL's
//    contact point and penetration depth (m; FCL's estimate: exact for
//    primitive pairs, per-triangle for meshes).
//  - WorldDistance: min over robot/world geometry pairs of FCL's distance
//    (m), with the closest pair and points; pairs whose bounding-box
//    distance already exceeds the best so far are skipped (exact result).
// Pairs are prefiltered by world-aligned bounding boxes, O(G·E) box tests
// for G robot and E world geometries, then FCL's narrow phase.
//
// Continuous check between q0 and q1 (linear in joint space,
// q(τ) = q0 + τ (q1 − q0)). Bound on point motion: for a point P on link L
// and τ_a < τ_b,
//   |P(τ_b) − P(τ_a)| ≤ (τ_b − τ_a) · B_L,
//   B_L = Σ_{joints k on L's path} |m_k Δq_{d_k}| · ρ_k(L),
// with ρ_k = 1 for a prismatic joint and, for a revolute one, ρ_k(L) =
// an upper bound on |P − o_k| (o_k its origin) valid for every τ: the
// radius of L's geometry about L's origin plus, for every joint between k
// and L, the length of its origin offset and, if prismatic, the largest
// |joint value| on the segment. (|dP/dτ| = |Σ_k (m_k Δq_k) a_k × (P − o_k)|
// for revolute joints, |Δq_k| for prismatic ones.) With B = max_L B_L, the
// segment is cut into N = ⌈B / resolution⌉ steps and each of the N + 1
// configurations is checked, so no point of the robot moves more than
// `resolution` between two checked poses: an obstacle thicker than the
// resolution cannot be jumped over. With `certify`, the world clearance at
// every sample must also exceed B/(2N): every P(τ) lies within B/(2N) of
// P at one of its neighbouring samples, so the whole motion is then
// provably free of world contact.
//
// Thread safety: the checker is immutable after Create; every const method
// may run concurrently, each thread with its own Data. Queries allocate
// (FCL's narrow phase does); this is the validation path, not the
// optimizer's inner loop.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "engine/collision/self_collision.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/kinematics/model.h"
#include "engine/sdf/esdf.h"

namespace automoma::collision {

/// One static scene element: a box, cylinder, sphere or mesh (Geometry
/// conventions of kinematic_tree.h, in its frame G) at X_WG.
struct WorldElement {
  std::string name;
  Geometry geometry;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  /// Optional mesh in G, used instead of loading geometry.mesh_path.
  std::shared_ptr<const geometry::TriangleMesh> mesh;
};

/// The static geometry the robot is checked against.
struct CollisionWorld {
  std::vector<WorldElement> elements;

  void AddBox(std::string name, const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WG);
  void AddCylinder(std::string name, double radius, double length, const Eigen::Isometry3d& X_WG);
  void AddSphere(std::string name, double radius, const Eigen::Isometry3d& X_WG);
  /// The same elements as ESDF input (sdf::BuildEsdf).
  std::vector<sdf::EsdfShape> ToEsdfShapes() const;
};

/// A colliding or closest pair.
struct GeometryPair {
  bool self = false;  // robot–robot (else robot–world)
  int link_a = -1;    // robot link (Model index)
  std::string link_a_name;
  std::string geometry_a;  // its <collision> name ("" when unnamed; then "#i")
  int link_b = -1;         // self: second robot link; world: -1
  std::string name_b;      // self: second link name; world: element name
  std::string geometry_b;  // self: its <collision> name; world: ""
};

struct CheckResult {
  bool in_collision = false;
  GeometryPair pair;                               // the first colliding pair found
  double penetration_depth = 0.0;                  // m, ≥ 0 (FCL contact estimate)
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  // contact point C
  int num_narrow_phase = 0;                        // FCL pair tests run
};

struct DistanceResult {
  /// Min distance (m) between robot and world geometry; ≤ 0 (FCL's signed
  /// estimate) when they touch; +inf with no world geometry.
  double distance = std::numeric_limits<double>::infinity();
  GeometryPair pair;
  /// Closest points on the robot (A) and in the world (B), in W. FCL 0.7
  /// reports mesh–primitive points in local frames (and mesh first); they
  /// are mapped to W here.
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  int num_narrow_phase = 0;
};

struct MotionCheckOptions {
  /// Max displacement (m) of any robot point between checked poses.
  double resolution = 0.01;
  /// Also require world clearance > B/(2N) at every sample (see header).
  bool certify = false;
  /// Upper bound on N (InvalidArgument beyond it is not raised: the result
  /// reports `step_limited` and the check ran with max_steps).
  int max_steps = 100000;
  /// Samples with τ > max_tau are not checked (the sweep ends there, free):
  /// a caller that already knows a contact at τ* needs only τ ≤ τ* of
  /// another checker. 1 = the whole segment.
  double max_tau = 1.0;
};

struct MotionCheckResult {
  bool in_collision = false;
  double tau = 0.0;                 // first colliding sample τ ∈ [0, 1]
  CheckResult contact;              // the check at that sample
  int num_steps = 0;                // N
  int num_checked = 0;              // configurations given to Check (≤ N + 1)
  double displacement_bound = 0.0;  // B (m): bound on any point's travel over the segment
  bool step_limited = false;        // N was capped at max_steps
  /// certify: every sample cleared by more than B/(2N) (and every sample
  /// checked: max_tau = 1).
  bool certified = false;
  double min_clearance =
      std::numeric_limits<double>::infinity();  // certify: min world distance at samples
};

struct ExactCheckerOptions {
  /// Links of the Model whose geometry is not checked (e.g. the
  /// manipulated object's world-fixed body in a VKC).
  std::vector<std::string> exclude_links;
  /// Robot–robot pairs (needs a mask in Create).
  bool check_self = true;
};

class ExactChecker {
 public:
  /// Builds FCL geometry for every collision element of the links of
  /// `model` (found by name in `tree`) and of `world`. `self_mask` (may be
  /// null = no self checks) must have model.num_links links.
  /// Errors: InvalidArgument (mask size, unknown excluded link, bad
  /// primitive sizes), NotFound/InvalidArgument from LoadMesh naming the mesh.
  static absl::StatusOr<ExactChecker> Create(const KinematicTree& tree, const Model& model,
                                             const CollisionWorld& world,
                                             const LinkPairMask* self_mask,
                                             const ExactCheckerOptions& options = {});

  /// World then self check at q (FK into data). Stops at the first contact.
  CheckResult Check(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const;
  CheckResult CheckWorld(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const;
  CheckResult CheckSelf(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const;

  /// Robot–world minimum distance at q.
  DistanceResult WorldDistance(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const;

  /// The continuous check of the header comment (world and self at every
  /// sample, in order of τ; stops at the first contact).
  MotionCheckResult CheckMotion(const Eigen::Ref<const Eigen::VectorXd>& q0,
                                const Eigen::Ref<const Eigen::VectorXd>& q1, Data& data,
                                const MotionCheckOptions& options = {}) const;

  /// B = max_L B_L for the segment q0 → q1 (m). O(links · depth).
  double DisplacementBound(const Eigen::Ref<const Eigen::VectorXd>& q0,
                           const Eigen::Ref<const Eigen::VectorXd>& q1) const;

  const Model& model() const;
  int num_robot_geometries() const;
  int num_world_geometries() const;
  /// Robot geometry pairs the self check tests (after the mask).
  int num_self_pairs() const;
  /// Estimated resident bytes of the checker (the server's cache budget):
  /// FCL primitives at a flat size each, mesh BVHs from their vertex,
  /// triangle and node counts (OBBRSS node + vertices + triangles, ~500 B per
  /// triangle), the model copy and pair tables. An estimate, not a
  /// measurement (allocator overhead is not counted). Shared meshes (one
  /// file used twice) are counted once. O(geometries).
  uint64_t ApproxBytes() const;

 private:
  struct Impl;
  explicit ExactChecker(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace automoma::collision
