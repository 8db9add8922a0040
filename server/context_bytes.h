#pragma once
// Byte estimates of what the server caches, for its one cache budget
// (memory_budget.h): the resident size of a built value, and of an ESDF
// before it is built (so an oversize scene is refused before it allocates).
// These are ESTIMATES from element counts (voxels × sizeof(float), spheres,
// pair tables, FCL BVH nodes and triangles; ExactChecker::ApproxBytes), not
// measurements: allocator overhead and small members are approximated by
// flat per-item sizes. Sub-objects a value shares internally (a planning
// context's ESDF used by its cost terms) are counted once per value; values
// shared between two cache entries are counted in both (the safe side).

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/scene/scene.h"
#include "engine/sdf/esdf.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"

namespace automoma::server {

uint64_t ApproxBytes(const sdf::Esdf& esdf);
uint64_t ApproxBytes(const collision::SphereModel& spheres);
uint64_t ApproxBytes(const collision::SelfCollisionModel& self);
uint64_t ApproxBytes(const validate::ValidationContext& context);
uint64_t ApproxBytes(const tasks::PlanningContext& context);
uint64_t ApproxBytes(const tasks::IkCollisionModel& model);
/// The free-hand world: its planning context, the touch rule's two
/// validators and their worlds, shared parts counted once.
uint64_t ApproxBytes(const tasks::FreeHandContext& context);

/// The ESDF a grid over `box` at `resolution` would be: its dimensions and
/// bytes (voxels × sizeof(float)), from sdf::MakeGridSpec without
/// allocating. Errors: MakeGridSpec's (bad box or resolution, too many
/// voxels).
struct EsdfEstimate {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  double resolution = 0;
  uint64_t bytes = 0;
  /// "ESDF 250×250×100 at 0.02 m".
  std::string Describe() const;
};
absl::StatusOr<EsdfEstimate> EstimateEsdf(const Eigen::AlignedBox3d& box, double resolution);

/// Bytes of a scene entry besides its ESDF (descriptions, meshes named by
/// path; a flat size per element).
uint64_t SceneDescriptionBytes(const SceneDescription& scene);

/// Upper bound on a context derived from a scene (IK collision model,
/// validation or planning context) before it is built: an ESDF over the
/// whole scene bounds at its resolution (the planner's task box is clipped
/// to them; one extra voxel per axis for the rounding), the exact checker's
/// world (per element) and a flat allowance for spheres and pair tables.
/// `with_esdf` false: a validation context, which has no field.
uint64_t DerivedContextUpperBound(const EsdfEstimate& scene_esdf, const SceneDescription* scene,
                                  bool with_esdf);

}  // namespace automoma::server
