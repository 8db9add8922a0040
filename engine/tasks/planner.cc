#include "engine/tasks/planner.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <numbers>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/collision/sphere_cost.h"
#include "engine/common/limits.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/ik/ik_cluster.h"
#include "engine/sdf/esdf_query.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/object_pose_goal.h"
#include "engine/tasks/spline_repair.h"
#include "engine/validate/collision_world.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"

namespace automoma::tasks {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The self-collision mask of the header comment (MovableJointsBetween:
// collision_ik.h).
collision::LinkPairMask PlanningSelfMask(
    const Vkc& vkc, const collision::SphereModel& spheres, const collision::SphereConfig* config,
    int always_colliding_samples, int ignore_joint_distance,
    std::span<const std::pair<std::string, std::string>> robot_pairs) {
  const Model& model = vkc.model;
  const int L = model.num_links;
  std::vector<char> is_object(L, 0);
  for (const VkcObjectLink& l : vkc.object_links) {
    if (l.link >= 0) is_object[l.link] = 1;
  }
  std::vector<int> body(L);
  for (int l = 0; l < L; ++l) {
    body[l] = (model.parent[l] >= 0 && model.joint_type[l] == JointType::kFixed)
                  ? body[model.parent[l]]
                  : l;
  }
  const collision::LinkPairMask adjacent = collision::AdjacentLinkMask(model);
  collision::LinkPairMask mask(L);
  const int hand_body = vkc.end_effector_link >= 0 ? body[vkc.end_effector_link] : -1;
  for (int a = 0; a < L; ++a) {
    for (int b = a + 1; b < L; ++b) {
      if (is_object[a] == is_object[b]) {
        if (adjacent.ignored(a, b)) mask.Ignore(a, b, collision::IgnoreReason::kAdjacent);
        if (!is_object[a] && MovableJointsBetween(model, a, b) <= ignore_joint_distance) {
          mask.Ignore(a, b, collision::IgnoreReason::kUser);
        }
      } else {
        const int robot_link = is_object[a] ? b : a;
        if (body[robot_link] == hand_body)
          mask.Ignore(a, b, collision::IgnoreReason::kUser);  // the grasp
      }
    }
  }
  if (config != nullptr) {
    collision::IgnoreNamedPairs(model, config->self_collision_ignore,
                                collision::IgnoreReason::kConfig, mask);
  }
  collision::IgnoreNamedPairs(model, robot_pairs, collision::IgnoreReason::kConfig, mask);
  if (always_colliding_samples > 0) {
    collision::AlwaysCollidingOptions ao;
    ao.num_samples = always_colliding_samples;
    collision::IgnoreAlwaysColliding(model, spheres, ao, mask);
  }
  return mask;
}

// Which checks a sphere of a spliced model takes part in.
enum class SphereRole : char { kBoth, kSelfOnly, kWorldOnly };

// `base` plus, on the links where add[l], the spheres of `other` (both bound
// to the same Model), sorted by link as SphereModel requires; role[s]: base
// spheres of those links kSelfOnly, the added ones kWorldOnly, the rest
// kBoth.
collision::SphereModel AddLinkSpheres(const collision::SphereModel& base,
                                      const collision::SphereModel& other,
                                      const std::vector<char>& add, std::vector<SphereRole>& role) {
  collision::SphereModel out = base;
  out.link.clear();
  out.center_L.clear();
  out.radius.clear();
  out.link_begin.assign(1, 0);
  role.clear();
  auto copy = [&](const collision::SphereModel& src, int l, SphereRole r) {
    for (int s = src.link_begin[l]; s < src.link_begin[l + 1]; ++s) {
      out.link.push_back(l);
      out.center_L.insert(out.center_L.end(), src.center_L.begin() + 3 * s,
                          src.center_L.begin() + 3 * s + 3);
      out.radius.push_back(src.radius[s]);
      role.push_back(r);
    }
  };
  for (int l = 0; l < base.num_links; ++l) {
    copy(base, l, add[l] ? SphereRole::kSelfOnly : SphereRole::kBoth);
    if (add[l]) copy(other, l, SphereRole::kWorldOnly);
    out.link_begin.push_back(static_cast<int>(out.link.size()));
  }
  out.num_spheres = static_cast<int>(out.link.size());
  out.warnings.insert(out.warnings.end(), other.warnings.begin(), other.warnings.end());
  return out;
}

}  // namespace

std::string_view PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kIkFail:
      return "ik_fail";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case PlanStatus::kTrajoptFail:
      return "trajopt_fail";
    case PlanStatus::kConstraintViolated:
      return "constraint_violated";
    case PlanStatus::kTimedOut:
      return "timed_out";
    case PlanStatus::kCancelled:
      return "cancelled";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

std::string_view PlanSourceName(PlanSource source) {
  switch (source) {
    case PlanSource::kNone:
      return "none";
    case PlanSource::kTrajopt:
      return "trajopt";
    case PlanSource::kTrajoptGeometricSeed:
      return "trajopt_geometric_seed";
    case PlanSource::kGeometricPath:
      return "geometric_path";
  }
  return "unknown";
}

absl::StatusOr<std::optional<double>> FloorHeight(const SceneDescription& scene,
                                                  const std::vector<std::string>& floor_tags) {
  std::optional<double> z_f;
  std::string first;
  for (const SceneElement& e : scene.elements) {
    const bool floor = std::any_of(e.tags.begin(), e.tags.end(), [&](const std::string& t) {
      return std::find(floor_tags.begin(), floor_tags.end(), t) != floor_tags.end();
    });
    if (!floor) continue;
    if (e.type != SceneElement::Type::kBox) {
      return absl::InvalidArgumentError(
          absl::StrFormat("FloorHeight: floor element '%s' of scene '%s' is not a box (only box "
                          "floors are supported)",
                          e.name, scene.name));
    }
    // Top of a box with one axis vertical: c_z + ½ size_i along that axis.
    const Eigen::Matrix3d& R = e.X_WE.linear();
    int vertical = -1;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(R(2, i)) >= 1.0 - 1e-9) vertical = i;
    }
    if (vertical < 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("FloorHeight: floor element '%s' of scene '%s' is tilted (no box axis is "
                          "vertical): unsupported",
                          e.name, scene.name));
    }
    const double top = e.X_WE.translation().z() + 0.5 * e.geometry.box_size[vertical];
    if (z_f && std::abs(top - *z_f) > 1e-3) {
      return absl::InvalidArgumentError(
          absl::StrFormat("FloorHeight: floor elements '%s' (top z = %.4f m) and '%s' (top z = "
                          "%.4f m) of scene '%s' are at "
                          "different heights: unsupported (one floor plane)",
                          first, *z_f, e.name, top, scene.name));
    }
    if (!z_f) first = e.name;
    z_f = z_f ? std::max(*z_f, top) : top;
  }
  return z_f;
}

namespace {

absl::Status CheckContextOptions(const PlanningContextOptions& options) {
  if (options.ik_collision_rows < 1)
    return absl::InvalidArgumentError("BuildPlanningContext: ik_collision_rows must be ≥ 1");
  if (!(options.esdf_resolution > 0.0) || !(options.esdf_margin >= 0.0)) {
    return absl::InvalidArgumentError(
        "BuildPlanningContext: esdf_resolution must be > 0 and esdf_margin ≥ 0");
  }
  if (!(options.moving_object_activation > 0.0)) {
    return absl::InvalidArgumentError("BuildPlanningContext: moving_object_activation must be > 0");
  }
  if (!(options.collision.activation_distance > 0.0) || !(options.collision.weight > 0.0) ||
      options.collision.swept_samples < 1 || !(options.collision.tolerance >= 0.0)) {
    return absl::InvalidArgumentError(
        "BuildPlanningContext: collision options need activation_distance > 0, weight > 0, "
        "swept_samples ≥ 1, "
        "tolerance ≥ 0");
  }
  return absl::OkStatus();
}

// The sphere model (with the moving object refit, see PlanningContextOptions::
// moving_object_spheres), each sphere's role, and the world sphere lists.
absl::Status BuildContextSpheres(PlanningContext& ctx, const PlanningContextOptions& options,
                                 const std::vector<char>& is_object,
                                 std::vector<SphereRole>& role) {
  const Vkc& vkc = *ctx.vkc;
  AUTOMOMA_ASSIGN_OR_RETURN(
      collision::SphereModel spheres,
      collision::BuildSphereModel(vkc.model, &vkc.tree, options.sphere_config.get(),
                                  options.spheres));
  if (options.moving_object_spheres.covering.max_spheres > 0 && !vkc.object_links.empty()) {
    // A second, finer fit of the moving object links only, added for the
    // world terms; their coarse spheres stay for the self pairs.
    std::vector<char> moving(vkc.model.num_links, 0);
    for (const int k : WorldSphereIndices(vkc, spheres))
      moving[spheres.link[k]] = is_object[spheres.link[k]];
    if (std::find(moving.begin(), moving.end(), 1) != moving.end()) {
      collision::SphereModelOptions mo = options.moving_object_spheres;
      for (int l = 0; l < vkc.model.num_links; ++l) {
        if (!moving[l]) mo.exclude_links.push_back(vkc.model.link_names[l]);
      }
      AUTOMOMA_ASSIGN_OR_RETURN(const collision::SphereModel fine,
                                collision::BuildSphereModel(vkc.model, &vkc.tree, nullptr, mo));
      spheres = AddLinkSpheres(spheres, fine, moving, role);
    }
  }
  ctx.spheres = std::make_shared<const collision::SphereModel>(std::move(spheres));
  if (role.empty()) role.assign(ctx.spheres->num_spheres, SphereRole::kBoth);
  for (const int k : WorldSphereIndices(vkc, *ctx.spheres)) {
    if (role[k] != SphereRole::kSelfOnly) ctx.world_spheres.push_back(k);
  }
  for (const int k : ctx.world_spheres) {
    if (vkc.constraint != ChainConstraint::kFixed || !is_object[ctx.spheres->link[k]]) {
      ctx.feasibility_world_spheres.push_back(k);
    }
  }
  return absl::OkStatus();
}

// The robot's own never-checked pairs (SRDF, config) and, unless the robot
// says otherwise, those built into each other in its home pose.
absl::StatusOr<std::vector<std::pair<std::string, std::string>>> RobotIgnoredPairs(
    const RobotDescription& robot) {
  std::vector<std::pair<std::string, std::string>> pairs = robot.self_collision_ignore;
  if (robot.excuse_home_pose_contacts) {
    std::vector<std::pair<std::string, std::string>> home;
    if (robot.home_pose_contacts) {
      home = *robot.home_pose_contacts;  // found at load
    } else {
      AUTOMOMA_ASSIGN_OR_RETURN(home, validate::HomePoseContacts(robot));
    }
    pairs.insert(pairs.end(), home.begin(), home.end());
  }
  return pairs;
}

// The self pairs of the planning mask, without the fine moving-object
// spheres (those are for the world only).
collision::SelfCollisionModel BuildSelfModel(
    const PlanningContext& ctx, const PlanningContextOptions& options,
    const std::vector<std::pair<std::string, std::string>>& robot_pairs,
    const std::vector<SphereRole>& role) {
  collision::SelfCollisionModel self = collision::MakeSelfCollisionModel(
      *ctx.spheres, PlanningSelfMask(*ctx.vkc, *ctx.spheres, options.sphere_config.get(),
                                     options.always_colliding_samples,
                                     options.self_ignore_joint_distance, robot_pairs));
  size_t kept = 0;
  for (size_t p = 0; p < self.pair_a.size(); ++p) {
    if (role[self.pair_a[p]] == SphereRole::kWorldOnly ||
        role[self.pair_b[p]] == SphereRole::kWorldOnly)
      continue;
    self.pair_a[kept] = self.pair_a[p];
    self.pair_b[kept] = self.pair_b[p];
    self.pair_buffer[kept] = self.pair_buffer[p];
    ++kept;
  }
  self.pair_a.resize(kept);
  self.pair_b.resize(kept);
  self.pair_buffer.resize(kept);
  return self;
}

// The scene's parts of the context: the floor height, the ESDF (over the
// object element's box when one is given) and the exact collision world, with
// `object_element` and the ignore-tagged elements left out; floor elements
// are named in the validation options.
absl::StatusOr<std::optional<validate::SceneCollisionWorld>> BuildSceneParts(
    PlanningContext& ctx, const SceneDescription* scene, const std::string& object_element,
    const PlanningContextOptions& options, validate::ValidationContextOptions& validation_options) {
  std::set<std::string> exclude;
  if (!object_element.empty()) {
    if (scene == nullptr)
      return absl::InvalidArgumentError("BuildPlanningContext: object_element without a scene");
    if (scene->FindElement(object_element) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrFormat("BuildPlanningContext: '%s' is not an element of scene '%s'",
                          object_element, scene->name));
    }
    exclude.insert(object_element);
  }
  if (scene == nullptr) return std::nullopt;
  std::set<std::string> floor;  // left out of the ESDF only
  for (const SceneElement& e : scene->elements) {
    for (const std::string& tag : e.tags) {
      if (std::find(options.ignore_tags.begin(), options.ignore_tags.end(), tag) !=
          options.ignore_tags.end()) {
        exclude.insert(e.name);
      }
      if (std::find(options.floor_tags.begin(), options.floor_tags.end(), tag) !=
          options.floor_tags.end()) {
        floor.insert(e.name);
      }
    }
  }
  for (const std::string& name : exclude) floor.erase(name);
  if (!floor.empty()) {
    SceneDescription floors;
    for (const SceneElement& e : scene->elements) {
      if (floor.contains(e.name)) floors.elements.push_back(e);
    }
    floors.name = scene->name;
    AUTOMOMA_ASSIGN_OR_RETURN(ctx.floor_z, FloorHeight(floors, options.floor_tags));
  }
  Eigen::AlignedBox3d box = scene->bounds;
  if (!object_element.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(Eigen::AlignedBox3d object_box,
                              ElementBounds(*scene, object_element));
    object_box.min() -= Eigen::Vector3d::Constant(options.esdf_margin);
    object_box.max() += Eigen::Vector3d::Constant(options.esdf_margin);
    box = object_box.intersection(scene->bounds);
    if (box.isEmpty()) box = scene->bounds;
  }
  std::set<std::string> esdf_exclude = exclude;
  esdf_exclude.insert(floor.begin(), floor.end());
  AUTOMOMA_ASSIGN_OR_RETURN(sdf::Esdf esdf,
                            BuildSceneEsdf(*scene, box, options.esdf_resolution, esdf_exclude));
  ctx.esdf = std::make_shared<const sdf::Esdf>(std::move(esdf));
  AUTOMOMA_ASSIGN_OR_RETURN(validate::SceneCollisionWorld world,
                            validate::BuildCollisionWorld(*scene, exclude));
  for (size_t i = 0; i < world.world.elements.size(); ++i) {
    if (floor.contains(world.scene_element[i]))
      validation_options.floor_elements.push_back(world.world.elements[i].name);
  }
  return world;
}

// Trajopt's collision terms and IK's costs: world (ESDF), floor and self.
void AddCollisionTerms(PlanningContext& ctx, const PlanningContextOptions& options,
                       const std::vector<char>& is_object) {
  const Vkc& vkc = *ctx.vkc;
  // Robot spheres with the activation band η; the moving object's spheres
  // with moving_object_activation (see PlanningContextOptions): same
  // violation (penetration > tolerance), less pull on the chain.
  CollisionTermOptions object_options = options.collision;
  object_options.activation_distance =
      std::min(options.collision.activation_distance, options.moving_object_activation);
  auto split = [&](const std::vector<int>& spheres, std::vector<int>& robot,
                   std::vector<int>& object) {
    for (const int k : spheres) (is_object[ctx.spheres->link[k]] ? object : robot).push_back(k);
  };
  if (ctx.esdf != nullptr) {
    std::vector<int> robot_world, object_world;
    split(ctx.world_spheres, robot_world, object_world);
    // Under kFixed the object's spheres move by q_O alone: a cost, not a
    // success condition (see PlanningContext::feasibility_world_spheres).
    CollisionTermOptions world_object_options = object_options;
    if (vkc.constraint == ChainConstraint::kFixed) {
      world_object_options.tolerance = std::numeric_limits<double>::infinity();
    }
    for (const auto& [indices, o] : {std::pair{&robot_world, options.collision},
                                     std::pair{&object_world, world_object_options}}) {
      if (indices->empty()) continue;
      ctx.collision_terms.push_back(
          std::make_shared<WorldCollisionTerm>(ctx.spheres, ctx.esdf, *indices, o));
      ctx.collision_terms.push_back(
          std::make_shared<SweptCollisionTerm>(ctx.spheres, ctx.esdf, *indices, o));
    }
    // IK holds q_O fixed and closes the chain, so the object's spheres are at
    // fixed world positions: rows for them cannot be reduced and only pull
    // the chain open (a door flush with a neighbouring cabinet sits inside
    // the activation band). IK's world cost covers the robot links only; the
    // feasibility check after IK (and trajopt) still sees every world sphere.
    ctx.ik_costs.push_back(
        std::make_shared<IkWorldCollisionCost>(ctx.spheres, ctx.esdf, std::move(robot_world),
                                               options.collision, options.ik_collision_rows));
  }
  if (ctx.floor_z && !ctx.floor_spheres.empty()) {
    // Floor half-space, split the same way; IK's cost: the robot's spheres
    // only (q_O is held, see above).
    std::vector<int> robot_floor, object_floor;
    split(ctx.floor_spheres, robot_floor, object_floor);
    if (!robot_floor.empty()) {
      ctx.collision_terms.push_back(std::make_shared<FloorCollisionTerm>(
          ctx.spheres, *ctx.floor_z, robot_floor, options.collision));
      ctx.ik_costs.push_back(std::make_shared<IkFloorCollisionCost>(
          ctx.spheres, *ctx.floor_z, robot_floor, options.collision, options.ik_collision_rows));
    }
    if (!object_floor.empty()) {
      ctx.collision_terms.push_back(std::make_shared<FloorCollisionTerm>(
          ctx.spheres, *ctx.floor_z, object_floor, object_options));
    }
  }
  if (ctx.self->num_pairs() > 0) {
    ctx.collision_terms.push_back(
        std::make_shared<SelfCollisionTerm>(ctx.spheres, ctx.self, options.collision));
    ctx.ik_costs.push_back(std::make_shared<IkSelfCollisionCost>(
        ctx.spheres, ctx.self, options.collision, options.ik_collision_rows));
  }
}

}  // namespace

absl::StatusOr<std::shared_ptr<const PlanningContext>> BuildPlanningContext(
    std::shared_ptr<const Vkc> vkc, const RobotDescription& robot, const SceneDescription* scene,
    const std::string& object_element, const PlanningContextOptions& options) {
  if (vkc == nullptr) return absl::InvalidArgumentError("BuildPlanningContext: null VKC");
  AUTOMOMA_RETURN_IF_ERROR(CheckContextOptions(options));
  auto ctx = std::make_shared<PlanningContext>();
  ctx->vkc = vkc;
  ctx->robot = std::make_shared<const RobotDescription>(robot);
  ctx->collision_options = options.collision;
  AUTOMOMA_ASSIGN_OR_RETURN(ctx->dof, MakeVkcDofVectors(*vkc, robot, options.object_weight));
  // Which VKC links belong to the object (the rest are the robot's).
  std::vector<char> is_object(vkc->model.num_links, 0);
  for (const VkcObjectLink& l : vkc->object_links) {
    if (l.link >= 0) is_object[l.link] = 1;
  }
  std::vector<SphereRole> role;
  AUTOMOMA_RETURN_IF_ERROR(BuildContextSpheres(*ctx, options, is_object, role));
  AUTOMOMA_ASSIGN_OR_RETURN(const auto robot_pairs, RobotIgnoredPairs(robot));
  ctx->self = std::make_shared<const collision::SelfCollisionModel>(
      BuildSelfModel(*ctx, options, robot_pairs, role));

  validate::ValidationContextOptions validation_options = options.validation;
  validation_options.ignore_pairs.insert(validation_options.ignore_pairs.end(), robot_pairs.begin(),
                                         robot_pairs.end());
  AUTOMOMA_ASSIGN_OR_RETURN(
      const std::optional<validate::SceneCollisionWorld> world,
      BuildSceneParts(*ctx, scene, object_element, options, validation_options));
  if (ctx->floor_z)
    ctx->floor_spheres = FloorSphereIndices(*vkc, *ctx->spheres, ctx->world_spheres);
  AUTOMOMA_ASSIGN_OR_RETURN(validate::ValidationContext vctx,
                            validate::MakeValidationContext(
                                *vkc, &robot, world ? &world->world : nullptr, validation_options));
  vctx.vkc_owner = vkc;
  ctx->validation = std::make_shared<const validate::ValidationContext>(std::move(vctx));
  AddCollisionTerms(*ctx, options, is_object);
  return std::shared_ptr<const PlanningContext>(std::move(ctx));
}

namespace {

// Every sphere contact candidate of the planner's model at x: world spheres
// vs the ESDF (b = −1), the floor half-space (b = −2), self pairs (a, b);
// visit(a, b, depth) with depth = penetration (m; negative = clearance).
// `data` receives the FK.
enum : int { kSceneContact = -1, kFloorContact = -2 };
template <typename Visit>
void VisitSphereContacts(const PlanningContext& ctx, const Eigen::VectorXd& x, Data& data,
                         Visit&& visit) {
  const Vkc& vkc = *ctx.vkc;
  const collision::SphereModel& sp = *ctx.spheres;
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  std::vector<double> c(3 * static_cast<size_t>(sp.num_spheres));
  collision::ComputeSphereCenters(sp, data, c.data());
  if (ctx.esdf != nullptr) {
    const sdf::EsdfView view = ctx.esdf->view();
    for (const int s : ctx.feasibility_world_spheres) {
      visit(s, kSceneContact,
            sp.radius[s] - sdf::EsdfDistance(view, c[3 * s], c[3 * s + 1], c[3 * s + 2], nullptr));
    }
  }
  if (ctx.floor_z) {
    // The floor half-space z ≤ z_f: penetration r_s − (c_z − z_f).
    for (const int s : ctx.floor_spheres)
      visit(s, kFloorContact, sp.radius[s] - (c[3 * s + 2] - *ctx.floor_z));
  }
  const collision::SelfCollisionModel& self = *ctx.self;
  for (int k = 0; k < self.num_pairs(); ++k) {
    const int i = self.pair_a[k], j = self.pair_b[k];
    const double d = std::sqrt((c[3 * i] - c[3 * j]) * (c[3 * i] - c[3 * j]) +
                               (c[3 * i + 1] - c[3 * j + 1]) * (c[3 * i + 1] - c[3 * j + 1]) +
                               (c[3 * i + 2] - c[3 * j + 2]) * (c[3 * i + 2] - c[3 * j + 2]));
    visit(i, j, sp.radius[i] + sp.radius[j] + self.pair_buffer[k] - d);
  }
}

// Worst sphere penetration at x: world (un-inflated spheres vs the ESDF and
// the floor) and self (pair d_p), m.
struct StatePenetration {
  double world = -std::numeric_limits<double>::infinity();
  double self = -std::numeric_limits<double>::infinity();
};
StatePenetration Penetration(const PlanningContext& ctx, const Eigen::VectorXd& x) {
  Data data(ctx.vkc->model);
  StatePenetration p;
  VisitSphereContacts(ctx, x, data, [&](int, int b, double depth) {
    double& worst = b < 0 ? p.world : p.self;
    worst = std::max(worst, depth);
  });
  return p;
}

bool InCollision(const PlanningContext& ctx, const Eigen::VectorXd& x) {
  const StatePenetration p = Penetration(ctx, x);
  return p.world > ctx.collision_options.tolerance || p.self > ctx.collision_options.tolerance;
}

// Seeds for VKC IK at q_O on `vkc` (the context's, or a copy closed at an
// object pose): the base in front of the grasp frame, facing it, the arm at
// its retract pose (a few distances and yaws), plus `extra`.
Eigen::MatrixXd IkSeeds(const PlanningContext& ctx, const Vkc& vkc, const Eigen::VectorXd& q_O,
                        const Eigen::VectorXd& retract, const std::vector<Eigen::VectorXd>& extra) {
  const int n = vkc.num_dofs(), m = vkc.num_object_dofs;
  Eigen::VectorXd x0 = retract;
  x0.tail(m) = q_O;
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x0, vkc.X_W_robot_root);
  // The TCP sits at the grasp: X_WE = X_WH · X_HE, and X_WH does not depend on
  // the robot part once the chain is closed; FK of the object side from O'
  // gives it. Use the grasp link's pose relative to O' at q_O.
  const Eigen::Isometry3d X_WF = FixedLinkPose(vkc, data);
  const Eigen::Isometry3d X_WE_now = data.X_WL[vkc.end_effector_link];
  const Eigen::Isometry3d X_EF = X_WE_now.inverse() * X_WF;  // depends on q_O only (object side)
  const Eigen::Isometry3d X_WE = vkc.X_WF_target * X_EF.inverse();
  Eigen::Vector3d approach = X_WE.linear().col(2);
  approach.z() = 0.0;
  approach = approach.norm() > 1e-3 ? approach.normalized() : Eigen::Vector3d::UnitX();
  std::vector<Eigen::VectorXd> seeds = extra;
  // Free-floor seeds first: each heuristic base pose below, slid back along
  // −approach in 5 cm steps (≤ 1 m) until the spheres of the base links
  // (links moved by base DoFs only) clear the scene ESDF by 2 cm — IK's soft
  // collision cost cannot push a base that starts inside a counter out of it
  // (kitchen_basic: the counter is 0.6 m deep under the wall cabinet).
  std::vector<int> base_spheres;
  if (ctx.esdf != nullptr && vkc.num_base_dofs >= 3) {
    for (const int k : ctx.world_spheres) {
      bool base_only = true;
      for (int l = ctx.spheres->link[k]; l >= 0 && base_only; l = vkc.model.parent[l]) {
        base_only = vkc.model.dof_of_link[l] < vkc.num_base_dofs;
      }
      if (base_only) base_spheres.push_back(k);
    }
  }
  auto base_clear = [&](const Eigen::VectorXd& x) {
    Data d(vkc.model);
    ForwardKinematics(vkc.model, d, x, vkc.X_W_robot_root);
    std::vector<double> c(3 * static_cast<size_t>(ctx.spheres->num_spheres));
    collision::ComputeSphereCenters(*ctx.spheres, d, c.data());
    const sdf::EsdfView view = ctx.esdf->view();
    for (const int k : base_spheres) {
      if (sdf::EsdfDistance(view, c[3 * k], c[3 * k + 1], c[3 * k + 2], nullptr) <
          ctx.spheres->radius[k] + 0.02) {
        return false;
      }
    }
    return true;
  };
  std::vector<Eigen::VectorXd> heuristic;
  const double distances[] = {0.7, 0.85, 0.6, 0.95};
  const double yaws[] = {0.0, 0.35, -0.35, 0.7, -0.7};
  for (const double yaw : yaws) {
    for (const double dist : distances) {
      Eigen::VectorXd x = x0;
      if (vkc.num_base_dofs >= 3) {
        const Eigen::Vector3d base = X_WE.translation() - dist * approach;
        x[0] = base.x();
        x[1] = base.y();
        x[2] = std::atan2(approach.y(), approach.x()) + yaw;
      }
      heuristic.push_back(x);
      if (heuristic.size() >= 8) break;
    }
    if (heuristic.size() >= 8) break;
  }
  if (!base_spheres.empty()) {
    for (const Eigen::VectorXd& h : heuristic) {
      if (base_clear(h)) continue;  // the heuristic seed itself is free
      for (int step = 1; step <= 20; ++step) {
        Eigen::VectorXd x = h;
        x[0] -= 0.05 * step * approach.x();
        x[1] -= 0.05 * step * approach.y();
        if (base_clear(x)) {
          seeds.push_back(x);
          break;
        }
      }
    }
  }
  seeds.insert(seeds.end(), heuristic.begin(), heuristic.end());
  Eigen::MatrixXd S(n, static_cast<int>(seeds.size()));
  for (size_t k = 0; k < seeds.size(); ++k) S.col(static_cast<int>(k)) = seeds[k];
  return S;
}

struct IkOutcomeStates {
  std::vector<Eigen::VectorXd> states;
  IkOutcome outcome = IkOutcome::kIkFail;
  std::string message;
  /// When every IK answer collided: the least penetrating one, and how many
  /// were rejected (for DescribeCollision in the failure message).
  std::optional<Eigen::VectorXd> closest;
  int rejected = 0;
};

// What collides at x, for a failure message: the deepest sphere contact of
// the planner's model (link vs the scene field, the floor, or a self pair)
// and the exact checkers' first contact (naming the scene element).
std::string DescribeCollision(const PlanningContext& ctx, const Eigen::VectorXd& x) {
  const Model& model = ctx.vkc->model;
  const collision::SphereModel& sp = *ctx.spheres;
  Data data(model);
  double worst = -std::numeric_limits<double>::infinity();
  std::string what;
  VisitSphereContacts(ctx, x, data, [&](int a, int b, double depth) {
    if (depth <= worst) return;
    worst = depth;
    const std::string& link = model.link_names[sp.link[a]];
    what = b == kSceneContact   ? absl::StrCat(link, " vs the scene")
           : b == kFloorContact ? absl::StrCat(link, " vs the floor")
                                : absl::StrCat(link, " vs ", model.link_names[sp.link[b]]);
  });
  std::string out = absl::StrFormat("spheres: %s by %.3g m", what, worst);
  const validate::ValidationContext& v = *ctx.validation;
  for (const auto* checker : {v.checker.get(), v.floor_checker.get(), v.self_checker.get()}) {
    if (checker == nullptr) continue;
    const collision::CheckResult r = checker == v.self_checker.get() ? checker->CheckSelf(x, data)
                                                                     : checker->CheckWorld(x, data);
    if (r.in_collision) {
      return absl::StrFormat("%s; exact: %s vs %s by %.3g m", out, r.pair.link_a_name,
                             r.pair.name_b, r.penetration_depth);
    }
  }
  return out + "; exact geometry clear (the spheres' overshoot)";
}

IkOutcomeStates RunIk(const PlanningContext& ctx, const Vkc& vkc, const Eigen::VectorXd& q_O,
                      const std::vector<std::pair<int, double>>& extra_fixed,
                      const Eigen::MatrixXd& seeds, const PlanOptions& o, uint64_t seed,
                      const StopCondition& stop, double budget_s, const Eigen::VectorXd& retract) {
  IkOutcomeStates out;
  auto goal = MakeVkcGoal(vkc, q_O);
  if (!goal.ok()) {
    out.outcome = IkOutcome::kInvalid;
    out.message = std::string(goal.status().message());
    return out;
  }
  goal->fixed_dofs.insert(goal->fixed_dofs.end(), extra_fixed.begin(), extra_fixed.end());
  goal->seeds = seeds;
  for (const auto& [d, v] : extra_fixed) goal->seeds.row(d).setConstant(v);
  IkOptions io;
  io.tolerance = IkTolerance::Strict();
  io.num_seeds = std::max(o.ik_seeds, static_cast<int>(seeds.cols()));
  io.seeds_per_wave = 8;
  io.enough_solutions = 4 * o.ik_clusters;
  io.max_iterations = o.ik_iterations;
  io.random_seed = seed;
  io.cluster_seed = MixSeed(seed, 17);
  io.perturbations_per_seed = 3;
  io.seed_perturbation = 0.15;
  io.joint_weights = ctx.dof.joint_weights;
  io.costs = ctx.ik_costs;
  io.max_clusters = 0;  // filtered for collision below, then clustered
  io.num_threads = 1;
  io.time_budget_s = std::max(budget_s, 1e-6);
  io.retract_config = retract;
  io.retract_gain = 0.0;
  // Round 1 stops at enough_solutions unique solutions; when none of them is
  // collision-free and seeds were left, round 2 runs every seed (another
  // stream): in a confined kitchen most converged solutions collide. With
  // ik_filter_first a plain round (no costs, same seeds) comes first.
  std::vector<Eigen::VectorXd> feasible;
  double closest_depth = std::numeric_limits<double>::infinity();
  ChainWorkspace chain_ws(vkc);
  std::vector<int> held = ObjectAndPinnedDofs(vkc);  // and the DoFs this goal also fixes
  for (const auto& [d, v] : extra_fixed) held.push_back(d);
  const int first_round = o.ik_filter_first ? -1 : 0;
  for (int round = first_round; round < 2 && feasible.empty(); ++round) {
    io.costs = round < 0 ? std::vector<std::shared_ptr<const IkCostTerm>>{} : ctx.ik_costs;
    if (round == 1) {
      io.enough_solutions = 0;
      io.random_seed = MixSeed(seed, 23);
    }
    auto r = SolveVkcIk(vkc, {&*goal, 1}, io, stop);
    if (!r.ok()) {
      out.outcome = IkOutcome::kInvalid;
      out.message = std::string(r.status().message());
      return out;
    }
    const IkResult& res = (*r)[0];
    out.outcome = res.outcome;
    out.message = res.message;
    for (const IkSolution& s : res.solutions) {
      Eigen::VectorXd q = s.q;
      const StatePenetration p = Penetration(ctx, q);
      const double depth = std::max(p.world, p.self);
      if (depth <= ctx.collision_options.tolerance) {
        feasible.push_back(std::move(q));
      } else {
        ++out.rejected;
        if (closest_depth > depth) {
          closest_depth = depth;
          out.closest = std::move(q);
        }
      }
    }
    if (res.interrupted || res.outcome == IkOutcome::kInvalid) break;
    if (round >= 0 && res.seeds_tried >= io.num_seeds) break;  // every seed ran with the costs
  }
  if (feasible.empty()) {
    if (out.outcome == IkOutcome::kSuccess) out.outcome = IkOutcome::kIkFail;
    return out;
  }
  std::vector<Eigen::VectorXd> chosen;
  if (static_cast<int>(feasible.size()) <= o.ik_clusters) {
    chosen = std::move(feasible);
  } else {
    Eigen::MatrixXd Q(vkc.num_dofs(), static_cast<int>(feasible.size()));
    for (size_t k = 0; k < feasible.size(); ++k) Q.col(static_cast<int>(k)) = feasible[k];
    const Clustering c = KMeansPlusPlus(JointMetric::ForModel(vkc.model, ctx.dof.joint_weights), Q,
                                        o.ik_clusters, MixSeed(seed, 17));
    for (const int k : c.representatives) chosen.push_back(feasible[k]);
  }
  // IK stops at 1 mm / 0.01 rad at the object's root, which a handle 0.5 m
  // away sees as up to 5 mm: polish each chosen answer's closure to ~1e-9
  // (steps of ~1e-3 rad; best effort: a DoF on its limit may stop it short,
  // and the validator judges the drift that is left). Done after the
  // clustering so that the choice of answers is the IK's own.
  for (Eigen::VectorXd& q : chosen) {
    CloseChain(vkc, chain_ws, q, held, ctx.dof.joint_weights);
    if (!InCollision(ctx, q)) out.states.push_back(std::move(q));
  }
  if (out.states.empty() && out.outcome == IkOutcome::kSuccess) out.outcome = IkOutcome::kIkFail;
  return out;
}

double WrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

absl::Status ValidatePlanOptions(const PlanOptions& o) {
  if (o.num_waypoints < 3)
    return absl::InvalidArgumentError("PlanOptions.num_waypoints must be ≥ 3");
  if (!(o.dt > 0.0) || !std::isfinite(o.dt))
    return absl::InvalidArgumentError("PlanOptions.dt must be > 0");
  if (o.ik_seeds < 1 || o.ik_clusters < 1 || o.ik_iterations < 1) {
    return absl::InvalidArgumentError(
        "PlanOptions.ik_seeds, ik_clusters, ik_iterations must be ≥ 1");
  }
  if (o.trajopt_seeds < 1 || o.trajopt_iterations < 1 || o.max_pairs < 1) {
    return absl::InvalidArgumentError(
        "PlanOptions.trajopt_seeds, trajopt_iterations, max_pairs must be ≥ 1");
  }
  if (!(o.max_pair_yaw > 0.0))
    return absl::InvalidArgumentError("PlanOptions.max_pair_yaw must be > 0");
  if (!(o.interpolation_dt >= 0.0) || !std::isfinite(o.interpolation_dt))
    return absl::InvalidArgumentError("PlanOptions.interpolation_dt must be ≥ 0 and finite");
  // duration / interpolation_dt samples per trajectory: a tiny spacing asks
  // for gigabytes (the resampling checks the count too, knowing the duration).
  if (o.interpolation_dt > 0.0 && o.interpolation_dt < limits::kMinInterpolationDt) {
    return absl::InvalidArgumentError(absl::StrCat(
        "PlanOptions.interpolation_dt = ", o.interpolation_dt, " s is below the limit of ",
        limits::kMinInterpolationDt, " s (kMinInterpolationDt; 0 = the default 0.02 s)"));
  }
  if (o.ik_seeds > limits::kMaxPlanIkSeeds) {
    return absl::InvalidArgumentError(absl::StrCat("PlanOptions.ik_seeds = ", o.ik_seeds,
                                                   " exceeds the limit of ",
                                                   limits::kMaxPlanIkSeeds, " (kMaxPlanIkSeeds)"));
  }
  if (!(o.time_budget_s > 0.0))
    return absl::InvalidArgumentError("PlanOptions.time_budget_s must be > 0");
  if (o.num_threads < 0) return absl::InvalidArgumentError("PlanOptions.num_threads must be ≥ 0");
  return absl::OkStatus();
}

// A copy of the VKC whose base DoFs are pinned at q_B (fixed-base planning).
std::shared_ptr<const Vkc> PinnedBase(const Vkc& vkc, const Eigen::VectorXd& x) {
  auto pinned = std::make_shared<Vkc>(vkc);
  for (int i = 0; i < vkc.num_base_dofs; ++i) {
    pinned->model.lower[i] = x[i];
    pinned->model.upper[i] = x[i];
  }
  return pinned;
}

}  // namespace

absl::Status CheckPlanOptions(const PlanOptions& options) { return ValidatePlanOptions(options); }

double SpherePenetration(const PlanningContext& context, const Eigen::VectorXd& x) {
  const StatePenetration p = Penetration(context, x);
  return std::max(p.world, p.self);
}

std::shared_ptr<const Vkc> PinnedBaseVkc(const Vkc& vkc, const Eigen::VectorXd& x) {
  return PinnedBase(vkc, x);
}

namespace {

std::string CheckState(const Vkc& vkc, const Eigen::VectorXd& x, const char* what) {
  if (x.size() != vkc.num_dofs()) {
    return absl::StrFormat("%s has size %d, the VKC has %d DoFs", what, x.size(), vkc.num_dofs());
  }
  if (!x.allFinite()) return absl::StrFormat("%s is not finite", what);
  for (int i = 0; i < vkc.num_dofs(); ++i) {
    if (x[i] < vkc.model.lower[i] - 1e-9 || x[i] > vkc.model.upper[i] + 1e-9) {
      return absl::StrFormat("%s: DoF %s = %g outside [%g, %g]", what, vkc.model.dof_names[i], x[i],
                             vkc.model.lower[i], vkc.model.upper[i]);
    }
  }
  const ChainDrift e = ComputeChainDrift(vkc, x);
  if (std::max(e.position, e.grasp_position) > 1e-3 || e.rotation > 1e-2) {
    return absl::StrFormat(
        "%s does not close the chain (%.3g m at the grasp, %.3g m at the object, %.3g rad)", what,
        e.grasp_position, e.position, e.rotation);
  }
  return "";
}

std::string CheckObject(const Vkc& vkc, const Eigen::VectorXd& q_O, const char* what) {
  const int m = vkc.num_object_dofs, o0 = vkc.num_dofs() - m;
  if (q_O.size() != m)
    return absl::StrFormat("%s has size %d, the VKC has %d object DoFs", what, q_O.size(), m);
  if (!q_O.allFinite()) return absl::StrFormat("%s is not finite", what);
  for (int k = 0; k < m; ++k) {
    if (q_O[k] < vkc.model.lower[o0 + k] - 1e-9 || q_O[k] > vkc.model.upper[o0 + k] + 1e-9) {
      return absl::StrFormat("%s: %s = %g outside its range [%g, %g]", what,
                             vkc.model.dof_names[o0 + k], q_O[k], vkc.model.lower[o0 + k],
                             vkc.model.upper[o0 + k]);
    }
  }
  return "";
}

// Plans one item through its stages (the header's 1.–4.): check the inputs,
// find starts, find goals, then optimize start/goal pairs in order and
// validate each trajectory until one is valid. Every stage returns false once
// it has finished the result (a failure, a stop, or the success of the last).
class ItemPlanner {
 public:
  ItemPlanner(const PlanningContext& ctx, const PlanItem& item, int index,
              const PlanOptions& options, const StopCondition& stop)
      : ctx_(ctx),
        vkc_(*ctx.vkc),
        item_(item),
        o_(options),
        stop_(stop.WithBudget(options.time_budget_s)),
        n_(vkc_.num_dofs()),
        m_(vkc_.num_object_dofs),
        pose_goal_(item.goal_object_pose.has_value()),
        // The item's stream index, when set, replaces its position: a server
        // that batches several calls together keeps each item's randomness.
        item_seed_(
            MixSeed(options.random_seed,
                    static_cast<uint64_t>(item.stream_index >= 0 ? item.stream_index : index))),
        retract_(ClampedRetract(ctx)) {
    res_.dt = options.dt;
  }

  PlanResult Run() {
    if (CheckInputs() && FindStarts() && FindGoals()) OptimizePairs();
    return std::move(res_);
  }

 private:
  using FixedDofs = std::vector<std::pair<int, double>>;

  static Eigen::VectorXd ClampedRetract(const PlanningContext& ctx) {
    const Vkc& vkc = *ctx.vkc;
    Eigen::VectorXd retract = Eigen::VectorXd::Zero(vkc.num_dofs());
    if (auto r = RobotVectorToVkc(vkc, ctx.robot->model, ctx.robot->retract_config, 0.0); r.ok())
      retract = *r;
    retract = retract.cwiseMax(vkc.model.lower).cwiseMin(vkc.model.upper);
    for (int i = 0; i < vkc.num_dofs(); ++i) {
      if (!std::isfinite(retract[i])) retract[i] = 0.0;
    }
    return retract;
  }

  bool Finish(PlanStatus status, std::string message) {
    res_.status = status;
    res_.message = std::move(message);
    res_.timings.total_s = Seconds(t0_, Clock::now());
    return false;
  }
  bool FinishStopped(std::string_view when_timed_out) {
    return stop_.Cancelled() ? Finish(PlanStatus::kCancelled, "cancelled")
                             : Finish(PlanStatus::kTimedOut, std::string(when_timed_out));
  }
  bool FinishIk(const IkOutcomeStates& r, const char* what) {
    if (r.outcome == IkOutcome::kTimedOut)
      return Finish(PlanStatus::kTimedOut, absl::StrFormat("%s IK timed out", what));
    if (r.outcome == IkOutcome::kCancelled) return Finish(PlanStatus::kCancelled, "cancelled");
    if (r.outcome == IkOutcome::kInvalid) {
      return Finish(PlanStatus::kInvalidInput, absl::StrFormat("%s IK: %s", what, r.message));
    }
    if (r.closest) {
      return Finish(
          PlanStatus::kIkFail,
          absl::StrFormat(
              "no collision-free %s configuration (%d IK answers collide; the closest: %s)", what,
              r.rejected, DescribeCollision(ctx_, *r.closest)));
    }
    return Finish(PlanStatus::kIkFail,
                  absl::StrFormat("no collision-free %s configuration (no IK answer)", what));
  }
  // False (finished) when cancelled or out of time.
  bool NotStopped() {
    return !stop_.ShouldStop() || FinishStopped("time budget or deadline reached");
  }

  // ---- Stage 0: inputs. Object-pose items (header, 5.): the goal pose is
  // projected exactly onto the plane (kPlanar) once it passed the plane check.
  bool CheckInputs() {
    const PlanItem& item = item_;
    if (pose_goal_) {
      if (item.goal_state)
        return Finish(PlanStatus::kInvalidInput, "give goal_state or goal_object_pose, not both");
      if (absl::Status s = CheckObjectPoseGoal(vkc_, *item.goal_object_pose, "goal_object_pose");
          !s.ok()) {
        return Finish(PlanStatus::kInvalidInput, std::string(s.message()));
      }
      if (item.start_object_pose) {
        if (absl::Status s =
                CheckObjectPoseGoal(vkc_, *item.start_object_pose, "start_object_pose");
            !s.ok()) {
          return Finish(PlanStatus::kInvalidInput, std::string(s.message()));
        }
      }
      goal_pose_ = ProjectOntoPlane(vkc_, *item.goal_object_pose);
    } else {
      if (item.start_object_pose)
        return Finish(PlanStatus::kInvalidInput, "start_object_pose needs goal_object_pose");
      if (m_ == 0) return Finish(PlanStatus::kInvalidInput, "the VKC has no object DoFs");
      if (!item.start_state && !item.start_object)
        return Finish(PlanStatus::kInvalidInput, "no start state or object");
      if (!item.goal_state && !item.goal_object)
        return Finish(PlanStatus::kInvalidInput, "no goal state or object");
    }
    if (!CheckEnd(item.start_state, item.start_object, "start_state", "start_object",
                  PlanStatus::kStartInCollision) ||
        !CheckEnd(item.goal_state, item.goal_object, "goal_state", "goal_object",
                  PlanStatus::kGoalInCollision)) {
      return false;
    }
    if (item.initial_trajectory.size() != 0 &&
        (item.initial_trajectory.rows() != n_ ||
         item.initial_trajectory.cols() != o_.num_waypoints)) {
      return Finish(PlanStatus::kInvalidInput,
                    absl::StrFormat("initial_trajectory must be %d × %d", n_, o_.num_waypoints));
    }
    return true;
  }
  bool CheckEnd(const std::optional<Eigen::VectorXd>& state,
                const std::optional<Eigen::VectorXd>& object, const char* state_name,
                const char* object_name, PlanStatus in_collision) {
    if (state) {
      if (std::string e = CheckState(vkc_, *state, state_name); !e.empty()) {
        return Finish(PlanStatus::kInvalidInput, e);
      }
      if (InCollision(ctx_, *state))
        return Finish(in_collision, absl::StrCat(state_name, " collides"));
    } else if (object) {
      if (std::string e = CheckObject(vkc_, *object, object_name); !e.empty()) {
        return Finish(PlanStatus::kInvalidInput, e);
      }
    }
    return true;
  }

  // IK on `chain` (the VKC or a copy closed at a pose), timed into ik_s.
  IkOutcomeStates TimedIk(const Vkc& chain, const Eigen::VectorXd& q_O, const FixedDofs& fixed,
                          const Eigen::MatrixXd& seeds, uint64_t seed) {
    const Clock::time_point a = Clock::now();
    IkOutcomeStates r =
        RunIk(ctx_, chain, q_O, fixed, seeds, o_, seed, stop_, stop_.RemainingSeconds(), retract_);
    res_.timings.ik_s += Seconds(a, Clock::now());
    return r;
  }

  // ---- Stage 1: starts (the given state, or IK at the start object values
  // or, for pose items, with the chain closed at the start pose).
  bool FindStarts() {
    if (!NotStopped()) return false;
    if (item_.start_state) {
      starts_.push_back(*item_.start_state);
    } else {
      IkOutcomeStates r;
      if (pose_goal_) {
        // q_O = start_object, else the build-time values.
        Eigen::VectorXd q_O = Eigen::VectorXd::Zero(m_);
        if (item_.start_object) {
          q_O = *item_.start_object;
        } else if (auto v = ObjectValuesToVkc(vkc_, vkc_.object_joint_values); v.ok()) {
          q_O = *v;
        }
        const std::shared_ptr<const Vkc> closed = ClosedAtPose(
            vkc_, ProjectOntoPlane(vkc_, item_.start_object_pose.value_or(vkc_.X_WF_target)));
        r = TimedIk(*closed, q_O, {}, IkSeeds(ctx_, *closed, q_O, retract_, {}),
                    MixSeed(item_seed_, 1));
      } else {
        r = TimedIk(vkc_, *item_.start_object, {},
                    IkSeeds(ctx_, vkc_, *item_.start_object, retract_, {}), MixSeed(item_seed_, 1));
      }
      if (r.states.empty()) return FinishIk(r, "start");
      starts_ = std::move(r.states);
    }
    res_.num_starts = static_cast<int>(starts_.size());
    goal_q_O_ = item_.goal_object ? *item_.goal_object : Eigen::VectorXd(starts_[0].tail(m_));
    return true;
  }

  // Goal IK at `pose` (pose items: a VKC copy closed there), seeded by `from`
  // with the base moved along with the object; `heuristic` adds IkSeeds.
  IkOutcomeStates PoseIk(const Eigen::Isometry3d& pose, const std::vector<Eigen::VectorXd>& from,
                         bool heuristic, const FixedDofs& fixed, uint64_t seed) {
    const std::shared_ptr<const Vkc> closed = ClosedAtPose(vkc_, pose);
    std::vector<Eigen::VectorXd> extra;
    for (const Eigen::VectorXd& s : from) {
      Eigen::VectorXd x = MoveBaseWithObject(vkc_, s, ObjectPoseAt(vkc_, s), pose);
      x.tail(m_) = goal_q_O_;
      extra.push_back(x);
    }
    Eigen::MatrixXd S;
    if (heuristic) {
      S = IkSeeds(ctx_, *closed, goal_q_O_, retract_, extra);
    } else {
      S.resize(n_, static_cast<int>(extra.size()));
      for (size_t c = 0; c < extra.size(); ++c) S.col(static_cast<int>(c)) = extra[c];
    }
    return TimedIk(*closed, goal_q_O_, fixed, S, seed);
  }
  IkOutcomeStates GoalIk(const std::vector<Eigen::VectorXd>& from, const FixedDofs& fixed,
                         uint64_t seed) {
    if (pose_goal_) return PoseIk(goal_pose_, from, true, fixed, seed);
    std::vector<Eigen::VectorXd> extra;
    for (const Eigen::VectorXd& s : from) {
      Eigen::VectorXd x = s;
      x.tail(m_) = *item_.goal_object;
      extra.push_back(x);
    }
    return TimedIk(vkc_, *item_.goal_object, fixed,
                   IkSeeds(ctx_, vkc_, *item_.goal_object, retract_, extra), seed);
  }
  // Continuation when the goal IK alone finds nothing (wide door swings):
  // IK at φ_k = φ_0 + (k/N)(φ_T − φ_0), each stage seeded by the previous
  // stage's solutions, N = ⌈|Δφ|_∞ / 0.3⌉. Pose items: along the geodesic
  // from the first start's object pose, N = ⌈max(|Δp| / 0.25 m, |ΔR| / 0.3 rad)⌉.
  IkOutcomeStates GoalByContinuation(const FixedDofs& fixed, uint64_t seed) {
    IkOutcomeStates r;
    std::vector<Eigen::VectorXd> from = starts_;
    if (pose_goal_) {
      const Eigen::Isometry3d P0 = ObjectPoseAt(vkc_, starts_[0]);
      const double dp = (goal_pose_.translation() - P0.translation()).norm();
      const double dR = so3::Log(P0.linear().transpose() * goal_pose_.linear()).norm();
      const int N = std::max(1, static_cast<int>(std::ceil(std::max(dp / 0.25, dR / 0.3))));
      for (int k = 1; k <= N && !from.empty(); ++k) {
        const Eigen::Isometry3d pose =
            k == N ? goal_pose_ : InterpolatePose(P0, goal_pose_, static_cast<double>(k) / N);
        r = PoseIk(pose, from, false, fixed, MixSeed(seed, k));
        from = r.states;
      }
      return r;
    }
    const Eigen::VectorXd q0 = starts_[0].tail(m_), q1 = *item_.goal_object;
    const int N = std::max(1, static_cast<int>(std::ceil((q1 - q0).cwiseAbs().maxCoeff() / 0.3)));
    for (int k = 1; k <= N && !from.empty(); ++k) {
      const Eigen::VectorXd q = q0 + (q1 - q0) * (static_cast<double>(k) / N);
      Eigen::MatrixXd S(n_, static_cast<int>(from.size()));
      for (size_t c = 0; c < from.size(); ++c) {
        S.col(static_cast<int>(c)) = from[c];
        S.col(static_cast<int>(c)).tail(m_) = q;
      }
      r = TimedIk(vkc_, q, fixed, S, MixSeed(seed, k));
      from = r.states;
    }
    return r;
  }

  // ---- Stage 2: goals (the given goal, or goal IK shared by every start;
  // fixed base: per start, with q_B held).
  bool FindGoals() {
    if (!NotStopped()) return false;
    goals_for_start_.resize(starts_.size());
    if (item_.goal_state) {
      for (auto& g : goals_for_start_) g = {*item_.goal_state};
    } else if (!o_.fixed_base) {
      IkOutcomeStates r = GoalIk(starts_, {}, MixSeed(item_seed_, 2));
      if (r.states.empty() && r.outcome == IkOutcome::kIkFail)
        r = GoalByContinuation({}, MixSeed(item_seed_, 3));
      if (r.states.empty()) return FinishIk(r, "goal");
      for (auto& g : goals_for_start_) g = r.states;
    } else {
      bool any = false;
      IkOutcomeStates last;
      for (size_t i = 0; i < starts_.size(); ++i) {
        FixedDofs fixed;
        for (int d = 0; d < vkc_.num_base_dofs; ++d) fixed.emplace_back(d, starts_[i][d]);
        last = GoalIk({starts_[i]}, fixed, MixSeed(item_seed_, 100 + i));
        goals_for_start_[i] = last.states;
        any |= !last.states.empty();
        if (last.outcome == IkOutcome::kTimedOut || last.outcome == IkOutcome::kCancelled) break;
      }
      if (!any) return FinishIk(last, "goal");
    }
    for (const auto& g : goals_for_start_)
      res_.num_goals = std::max(res_.num_goals, static_cast<int>(g.size()));
    if (stop_.Cancelled()) return Finish(PlanStatus::kCancelled, "cancelled");
    return true;
  }

  // Pair order (see the header): rounds over the starts; in round r each
  // start takes its r-th nearest goal (weighted joint distance), so one bad
  // start (an arm joint on its limit, ...) cannot use up max_pairs. Also
  // returns the number of rounds (the pair key's stride).
  std::pair<std::vector<std::pair<int, int>>, size_t> PairOrder() const {
    const JointMetric metric = JointMetric::ForModel(vkc_.model, ctx_.dof.joint_weights);
    std::vector<std::vector<int>> goal_order(starts_.size());
    size_t rounds = 0;
    for (size_t i = 0; i < starts_.size(); ++i) {
      std::vector<std::pair<double, int>> d;
      for (size_t j = 0; j < goals_for_start_[i].size(); ++j) {
        d.emplace_back(metric.Distance(starts_[i], goals_for_start_[i][j]), static_cast<int>(j));
      }
      std::stable_sort(d.begin(), d.end());
      for (const auto& [dist, j] : d) goal_order[i].push_back(j);
      rounds = std::max(rounds, d.size());
    }
    std::vector<std::pair<int, int>> pairs;
    for (size_t round = 0; round < rounds; ++round) {
      for (size_t i = 0; i < starts_.size(); ++i) {
        if (round < goal_order[i].size())
          pairs.emplace_back(static_cast<int>(i), goal_order[i][round]);
      }
    }
    return {pairs, rounds};
  }

  trajopt::TrajoptOptions PairTrajoptOptions() const {
    trajopt::TrajoptOptions to;
    to.num_waypoints = o_.num_waypoints;
    to.dt = o_.dt;
    trajopt::SetDofVectors(ctx_.dof, to);
    to.num_seeds = o_.trajopt_seeds;
    to.lm.max_iterations = o_.trajopt_iterations;
    to.lbfgs.max_iterations = o_.trajopt_iterations;
    to.num_threads = 1;
    to.terms = ctx_.collision_terms;
    to.time_scale = true;
    if (o_.interpolation_dt > 0.0) to.time_scaling.sample_dt = o_.interpolation_dt;
    return to;
  }

  // ---- Stage 3: optimize the pairs in order; stage 4 validates each
  // trajectory. Always finishes the result.
  void OptimizePairs() {
    trajopt::TrajoptOptions to = PairTrajoptOptions();
    const auto [pairs, rounds] = PairOrder();
    for (const auto& [i, j] : pairs) {
      if (res_.pairs_tried >= o_.max_pairs) break;
      const Eigen::VectorXd& start = starts_[i];
      const Eigen::VectorXd& goal = goals_for_start_[i][j];
      if (vkc_.num_base_dofs >= 3 && std::abs(WrapAngle(goal[2] - start[2])) > o_.max_pair_yaw)
        continue;
      if (stop_.ShouldStop()) {
        FinishStopped("time budget spent");
        return;
      }
      ++res_.pairs_tried;
      to.random_seed =
          MixSeed(item_seed_, 1000 + i * static_cast<int>(std::max<size_t>(rounds, 1)) + j);
      if (!OptimizePair(start, goal, to)) return;
    }
    if (any_trajectory_) {
      Finish(PlanStatus::kConstraintViolated, "no trajectory validated: " + res_.message);
    } else if (res_.pairs_tried == 0) {
      Finish(PlanStatus::kTrajoptFail, "every start/goal pair exceeds max_pair_yaw");
    } else {
      Finish(PlanStatus::kTrajoptFail, "no pair gave a trajectory: " + res_.message);
    }
  }

  // One pair; false once the result is finished (success, stop, bad input).
  bool OptimizePair(const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                    const trajopt::TrajoptOptions& to) {
    const std::shared_ptr<const Vkc> pinned = o_.fixed_base ? PinnedBase(vkc_, start) : nullptr;
    trajopt::TrajoptProblem p =
        item_.goal_state || pose_goal_
            ? trajopt::TrajoptProblem::ToConfiguration(start, goal)
            : trajopt::TrajoptProblem::ToObjectJoints(start, *item_.goal_object, goal);
    if (item_.initial_trajectory.size() != 0 && res_.pairs_tried == 1)
      p.initial_trajectory = item_.initial_trajectory;
    const Clock::time_point a = Clock::now();
    auto rs = trajopt::OptimizeTrajectories(pinned ? *pinned : vkc_, {&p, 1}, to, stop_);
    res_.timings.trajopt_s += Seconds(a, Clock::now());
    if (!rs.ok()) return Finish(PlanStatus::kInvalidInput, std::string(rs.status().message()));
    trajopt::TrajoptResult& r = (*rs)[0];
    switch (r.outcome) {
      case trajopt::TrajoptOutcome::kCancelled:
        return Finish(PlanStatus::kCancelled, "cancelled");
      case trajopt::TrajoptOutcome::kTimedOut:
        return Finish(PlanStatus::kTimedOut, "time budget spent in trajopt");
      case trajopt::TrajoptOutcome::kInvalid:
        res_.message = r.message;
        return true;
      case trajopt::TrajoptOutcome::kSuccess:
        break;
      default:
        if (!any_trajectory_) RecordFailedTrajectory(r);
        return true;
    }
    any_trajectory_ = true;
    res_.waypoints = std::move(r.waypoints);
    res_.cost = r.evaluation.cost;
    res_.timed = std::move(r.timed);
    if (res_.timed) {
      // The cubic spline through waypoints that sit on a joint bound can
      // overshoot it between them (measured: 6e-6 rad); clamp the samples.
      Eigen::MatrixXd& S = res_.timed->samples;
      for (int row = 0; row < S.rows(); ++row) {
        S.row(row) = S.row(row).cwiseMax(vkc_.model.lower[row]).cwiseMin(vkc_.model.upper[row]);
      }
    }
    if (!o_.validate) {
      RecordPoseError(res_.timed && res_.timed->samples.cols() >= 1 ? res_.timed->samples
                                                                    : res_.waypoints);
      res_.source = PlanSource::kTrajopt;
      return Finish(PlanStatus::kSuccess, "");
    }
    if (Validate() || RepairSpline()) {
      res_.source = PlanSource::kTrajopt;
      return Finish(PlanStatus::kSuccess, "");
    }
    res_.message = res_.validation.message;
    return true;
  }

  // A spline that collides between waypoints whose polyline is free is
  // repaired (spline_repair.h), when the VKC has no chain to drift off
  // (kFree: robot-only, a carried object): true when the repaired samples
  // validate (Validate() checks them again, with the pose goal).
  bool RepairSpline() {
    const validate::ViolationKind kind = res_.validation.kind;
    if (vkc_.constraint != ChainConstraint::kFree || !res_.timed ||
        (kind != validate::ViolationKind::kWorldCollision &&
         kind != validate::ViolationKind::kSelfCollision)) {
      return false;
    }
    SplineRepairOptions ro;
    ro.sample_dt = res_.timed->sample_dt > 0.0 ? res_.timed->sample_dt
                                               : trajopt::TimeScalingOptions{}.sample_dt;
    const Clock::time_point v = Clock::now();
    auto rep = TimeScaleAndValidate(*ctx_.validation, ctx_.dof, res_.waypoints, o_.dt, ro,
                                    o_.validation, stop_);
    res_.timings.validate_s += Seconds(v, Clock::now());
    if (!rep.ok() || !rep->valid) return false;
    res_.timed = std::move(rep->timed);
    res_.spline_repairs = rep->repairs + (rep->straight_segments ? 1 : 0);
    return Validate();
  }

  // The first failed trajectory is returned when nothing succeeds; a
  // collision failure names what collides at the deepest waypoint.
  void RecordFailedTrajectory(const trajopt::TrajoptResult& r) {
    res_.waypoints = r.waypoints;
    res_.cost = r.evaluation.cost;
    res_.message = r.message;
    if (r.message.find("collision") == std::string::npos || r.waypoints.cols() == 0) return;
    int worst = 0;
    double depth = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < r.waypoints.cols(); ++t) {
      const StatePenetration pen = Penetration(ctx_, r.waypoints.col(t));
      if (std::max(pen.world, pen.self) > depth) {
        depth = std::max(pen.world, pen.self);
        worst = t;
      }
    }
    res_.message += absl::StrFormat(" (waypoint %d: %s)", worst,
                                    DescribeCollision(ctx_, r.waypoints.col(worst)));
  }

  // Pose items: where the object ends (the last column of X).
  void RecordPoseError(const Eigen::MatrixXd& X) {
    if (!pose_goal_ || X.cols() == 0) return;
    const PoseError e = ObjectPoseError(vkc_, X.col(X.cols() - 1), goal_pose_);
    res_.goal_pose_position_error = e.position;
    res_.goal_pose_rotation_error = e.rotation;
  }

  // ---- Stage 4: the validator on what is returned (the time-scaled
  // samples, else the waypoints); pose items must also reach the pose.
  bool Validate() {
    const Clock::time_point v = Clock::now();
    const bool samples = res_.timed && res_.timed->samples.cols() >= 2;
    const Eigen::MatrixXd& X = samples      ? res_.timed->samples
                               : res_.timed ? res_.timed->waypoints
                                            : res_.waypoints;
    const double dt = samples ? res_.timed->sample_dt : res_.timed ? res_.timed->dt : o_.dt;
    res_.validation = validate::ValidateTrajectory(*ctx_.validation, X, dt, o_.validation);
    RecordPoseError(X);
    if (pose_goal_ && res_.validation.valid &&
        (res_.goal_pose_position_error > o_.validation.max_position_drift ||
         res_.goal_pose_rotation_error > o_.validation.max_rotation_drift)) {
      res_.validation.valid = false;
      res_.validation.message = absl::StrFormat(
          "final object pose misses goal_object_pose by %.3g m / %.3g rad (thresholds %g m / %g "
          "rad)",
          res_.goal_pose_position_error, res_.goal_pose_rotation_error,
          o_.validation.max_position_drift, o_.validation.max_rotation_drift);
    }
    res_.timings.validate_s += Seconds(v, Clock::now());
    return res_.validation.valid;
  }

  const PlanningContext& ctx_;
  const Vkc& vkc_;
  const PlanItem& item_;
  const PlanOptions& o_;
  const StopCondition stop_;  // the caller's, tightened by the per-item budget
  const Clock::time_point t0_ = Clock::now();
  const int n_, m_;
  const bool pose_goal_;
  const uint64_t item_seed_;
  const Eigen::VectorXd retract_;
  Eigen::Isometry3d goal_pose_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd goal_q_O_;
  std::vector<Eigen::VectorXd> starts_;
  std::vector<std::vector<Eigen::VectorXd>> goals_for_start_;
  bool any_trajectory_ = false;
  PlanResult res_;
};

}  // namespace

absl::StatusOr<std::vector<PlanResult>> PlanTasks(const PlanningContext& context,
                                                  std::span<const PlanItem> items,
                                                  const PlanOptions& options,
                                                  const StopCondition& stop) {
  if (context.vkc == nullptr || context.spheres == nullptr || context.self == nullptr ||
      context.validation == nullptr || context.robot == nullptr) {
    return absl::InvalidArgumentError(
        "PlanTasks: incomplete PlanningContext (use BuildPlanningContext)");
  }
  AUTOMOMA_RETURN_IF_ERROR(ValidatePlanOptions(options));
  std::vector<PlanResult> results(items.size());
  ForEachItem(static_cast<int>(items.size()), options.num_threads,
              [&](int k) { results[k] = ItemPlanner(context, items[k], k, options, stop).Run(); });
  return results;
}

void ForEachItem(int num_items, int num_threads, const std::function<void(int)>& plan_item) {
  int threads =
      num_threads == 0 ? static_cast<int>(std::thread::hardware_concurrency()) : num_threads;
  threads = std::max(1, std::min(threads, num_items));
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k = next.fetch_add(1); k < num_items; k = next.fetch_add(1)) plan_item(k);
  };
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }
}

}  // namespace automoma::tasks
