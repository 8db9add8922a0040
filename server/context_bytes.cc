#include "server/context_bytes.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/sdf/voxel_grid.h"
#include "server/server_core.h"

namespace automoma::server {
namespace {

// Flat sizes for small heap objects (node + bookkeeping).
constexpr uint64_t kPerString = 48;
constexpr uint64_t kPerCostTerm = 512;
// Allowance for a derived context's sphere model, self pairs, cost terms
// and robot copy before it is built (summit_franka + a cabinet: ~1 MiB).
constexpr uint64_t kContextAllowance = 2 << 20;
constexpr uint64_t kPerWorldElement = 4096;

// Counts each shared sub-object once.
class Counter {
 public:
  template <typename T>
  bool First(const std::shared_ptr<T>& p) {
    return p != nullptr && seen_.insert(p.get()).second;
  }
  uint64_t Checker(const std::shared_ptr<const collision::ExactChecker>& c) {
    return First(c) ? c->ApproxBytes() : 0;
  }
  uint64_t Spheres(const std::shared_ptr<const collision::SphereModel>& s) {
    return First(s) ? ApproxBytes(*s) : 0;
  }
  uint64_t Self(const std::shared_ptr<const collision::SelfCollisionModel>& s) {
    return First(s) ? ApproxBytes(*s) : 0;
  }
  uint64_t Field(const std::shared_ptr<const sdf::Esdf>& e) {
    return First(e) ? ApproxBytes(*e) : 0;
  }
  uint64_t Validation(const std::shared_ptr<const validate::ValidationContext>& v) {
    if (!First(v)) return 0;
    return sizeof(*v) + Checker(v->checker) + Checker(v->self_checker) + Checker(v->floor_checker) +
           MaskBytes(v->self_mask) +
           (v->world_excluded_links.size() + v->grasp_pairs.size() +
            v->always_colliding_pairs.size() + v->floor_excused_links.size()) *
               kPerString +
           (v->velocity_limits.size() + v->acceleration_limits.size()) * sizeof(double);
  }
  static uint64_t MaskBytes(const collision::LinkPairMask& mask) {
    const uint64_t n = mask.num_links();
    return n * n;  // one reason byte per ordered pair (upper bound)
  }

 private:
  std::set<const void*> seen_;
};

}  // namespace

uint64_t ApproxBytes(const sdf::Esdf& esdf) {
  return sizeof(esdf) + esdf.values().size() * sizeof(float);
}

uint64_t ApproxBytes(const collision::SphereModel& s) {
  return sizeof(s) + s.link.size() * sizeof(int) + s.center_L.size() * sizeof(double) +
         s.radius.size() * sizeof(double) + s.link_begin.size() * sizeof(int) +
         s.self_buffer.size() * sizeof(double) + s.source.size() * sizeof(s.source[0]) +
         s.link_names.size() * kPerString + s.fit_report.size() * sizeof(s.fit_report[0]) +
         s.warnings.size() * kPerString;
}

uint64_t ApproxBytes(const collision::SelfCollisionModel& self) {
  return sizeof(self) + Counter::MaskBytes(self.mask) +
         self.pair_a.size() * (2 * sizeof(int) + sizeof(double)) +
         self.warnings.size() * kPerString;
}

uint64_t ApproxBytes(const validate::ValidationContext& context) {
  Counter counter;
  // Not owned: the context itself is counted by value here.
  return sizeof(context) + counter.Checker(context.checker) +
         counter.Checker(context.self_checker) + counter.Checker(context.floor_checker) +
         Counter::MaskBytes(context.self_mask) +
         (context.world_excluded_links.size() + context.grasp_pairs.size() +
          context.always_colliding_pairs.size() + context.floor_excused_links.size()) *
             kPerString;
}

uint64_t ApproxBytes(const tasks::PlanningContext& c) {
  Counter counter;
  uint64_t bytes =
      sizeof(c) + counter.Spheres(c.spheres) + counter.Self(c.self) + counter.Field(c.esdf) +
      counter.Validation(c.validation) +
      (c.world_spheres.size() + c.feasibility_world_spheres.size() + c.floor_spheres.size()) *
          sizeof(int) +
      (c.collision_terms.size() + c.ik_costs.size()) * kPerCostTerm;
  // The context keeps its own copy of the robot description.
  if (counter.First(c.robot)) bytes += EstimateBytes(c.robot->tree) + EstimateBytes(c.robot->model);
  return bytes;
}

uint64_t ApproxBytes(const tasks::IkCollisionModel& m) {
  Counter counter;
  return sizeof(m) + counter.Spheres(m.spheres) + counter.Self(m.self) + counter.Field(m.esdf) +
         m.costs.size() * kPerCostTerm + counter.Checker(m.world_checker) +
         counter.Checker(m.self_checker) + counter.Checker(m.floor_checker);
}

uint64_t ApproxBytes(const tasks::FreeHandContext& f) {
  uint64_t bytes = sizeof(f) + SceneDescriptionBytes(f.scene) + f.gripper_links.size() * kPerString;
  if (f.context) bytes += ApproxBytes(*f.context);
  // The touch rule's validators: their checkers hold the two worlds' BVHs.
  for (const auto& v : {f.gripper_free, f.without_object}) {
    if (v) bytes += ApproxBytes(*v);
  }
  return bytes;
}

std::string EsdfEstimate::Describe() const {
  return absl::StrCat("ESDF ", dims.x(), "×", dims.y(), "×", dims.z(), " at ", resolution, " m");
}

absl::StatusOr<EsdfEstimate> EstimateEsdf(const Eigen::AlignedBox3d& box, double resolution) {
  AUTOMOMA_ASSIGN_OR_RETURN(const sdf::GridSpec spec,
                            sdf::MakeGridSpec(box.min(), box.max(), resolution));
  EsdfEstimate estimate;
  estimate.dims = spec.dims;
  estimate.resolution = resolution;
  estimate.bytes = sizeof(sdf::Esdf) + static_cast<uint64_t>(spec.size()) * sizeof(float);
  return estimate;
}

uint64_t SceneDescriptionBytes(const SceneDescription& scene) {
  return kPerWorldElement * scene.elements.size();
}

uint64_t DerivedContextUpperBound(const EsdfEstimate& scene_esdf, const SceneDescription* scene,
                                  bool with_esdf) {
  uint64_t bytes = kContextAllowance;
  if (scene != nullptr) bytes += kPerWorldElement * scene->elements.size();
  if (scene != nullptr && with_esdf) {
    const uint64_t voxels = static_cast<uint64_t>(scene_esdf.dims.x() + 1) *
                            (scene_esdf.dims.y() + 1) * (scene_esdf.dims.z() + 1);
    bytes += voxels * sizeof(float);
  }
  return bytes;
}

}  // namespace automoma::server
