#include "engine/validate/validator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "engine/common/limits.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/vkc/chain_constraint.h"

namespace automoma::validate {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rigid bodies of a Model: links joined by fixed joints share an id (the
// index of the body's topmost link). parent[i] < i, so one forward pass.
std::vector<int> RigidBodies(const Model& model) {
  std::vector<int> body(model.num_links);
  for (int i = 0; i < model.num_links; ++i) {
    const int p = model.parent[i];
    body[i] = (p >= 0 && model.joint_type[i] == JointType::kFixed) ? body[p] : i;
  }
  return body;
}

// a − b, wrapped into (−π, π] for continuous DoFs.
double Difference(const Model& model, int dof, double a, double b) {
  const double d = a - b;
  if (model.dof_type[dof] != JointType::kContinuous) return d;
  const double w = std::remainder(d, 2.0 * std::numbers::pi);  // [−π, π]
  return w == -std::numbers::pi ? std::numbers::pi : w;
}

std::string PairName(const collision::GeometryPair& p) {
  const std::string a =
      p.geometry_a.empty() ? p.link_a_name : absl::StrCat(p.link_a_name, " (", p.geometry_a, ")");
  if (!p.self) return absl::StrCat(a, " vs world element '", p.name_b, "'");
  const std::string b =
      p.geometry_b.empty() ? p.name_b : absl::StrCat(p.name_b, " (", p.geometry_b, ")");
  return absl::StrCat(a, " vs ", b);
}

using LinkIndexPairs = std::vector<std::pair<int, int>>;

// Every link pair that touches at q among those `probe` leaves checked
// (ExactChecker::CheckSelf stops at the first contact: mask it, look again).
absl::StatusOr<LinkIndexPairs> TouchingPairs(const KinematicTree& tree, const Model& model,
                                             const Eigen::VectorXd& q,
                                             collision::LinkPairMask probe,
                                             const collision::ExactCheckerOptions& options = {}) {
  LinkIndexPairs out;
  Data data(model);
  for (int round = 0; round < model.num_links * model.num_links; ++round) {
    AUTOMOMA_ASSIGN_OR_RETURN(const collision::ExactChecker pc,
                              collision::ExactChecker::Create(tree, model, {}, &probe, options));
    if (pc.num_self_pairs() == 0) break;
    const collision::CheckResult c = pc.CheckSelf(q, data);
    if (!c.in_collision) break;
    out.emplace_back(c.pair.link_a, c.pair.link_b);
    probe.Ignore(c.pair.link_a, c.pair.link_b, collision::IgnoreReason::kUser);
  }
  return out;
}

}  // namespace

std::vector<std::string> FloorRestingLinks(const Vkc& vkc) {
  const Model& model = vkc.model;
  std::vector<char> is_object(model.num_links, 0);
  for (const VkcObjectLink& l : vkc.object_links) {
    if (l.link >= 0) is_object[l.link] = 1;
  }
  // on_base[l]: every movable joint from the root to l is a base DoF
  // (x = [q_B, q_M, q_O]: base DoFs are the first num_base_dofs).
  std::vector<char> on_base(model.num_links, 0);
  for (int l = 0; l < model.num_links; ++l) {
    const int p = model.parent[l];
    const int dof = model.dof_of_link[l];
    const bool joint_ok = dof < 0 || dof < vkc.num_base_dofs;
    on_base[l] = (p < 0 || on_base[p]) && joint_ok;
  }
  std::set<std::string> out;
  for (int l = 0; l < model.num_links; ++l) {
    if (on_base[l] && !is_object[l]) out.insert(model.link_names[l]);
  }
  if (vkc.constraint == ChainConstraint::kPlanar && vkc.fixed_link >= 0) {
    const std::vector<int> body = RigidBodies(model);
    for (int l = 0; l < model.num_links; ++l) {
      if (body[l] == body[vkc.fixed_link]) out.insert(model.link_names[l]);
    }
  }
  return {out.begin(), out.end()};
}

ValidationOptions ValidationOptions::Strict() {
  ValidationOptions o;
  o.max_position_drift = 1e-3;
  o.max_rotation_drift = 0.01;
  return o;
}

std::string_view ViolationKindName(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::kNone:
      return "none";
    case ViolationKind::kInvalidInput:
      return "invalid_input";
    case ViolationKind::kChainDrift:
      return "chain_drift";
    case ViolationKind::kPlanarDrift:
      return "planar_drift";
    case ViolationKind::kJointLimit:
      return "joint_limit";
    case ViolationKind::kVelocityLimit:
      return "velocity_limit";
    case ViolationKind::kAccelerationLimit:
      return "acceleration_limit";
    case ViolationKind::kWorldCollision:
      return "world_collision";
    case ViolationKind::kSelfCollision:
      return "self_collision";
  }
  return "unknown";
}

namespace {

// Velocity and acceleration limits per VKC DoF: the robot's (and the
// object's) when a robot is given, else the model's velocity limits and no
// acceleration limit.
absl::Status FillLimits(const Vkc& vkc, const RobotDescription* robot, ValidationContext& ctx) {
  const Model& model = vkc.model;
  const int n = vkc.num_dofs();
  if (robot != nullptr) {
    AUTOMOMA_ASSIGN_OR_RETURN(const VkcDofVectors v, MakeVkcDofVectors(vkc, *robot));
    ctx.velocity_limits = v.velocity_limits;
    ctx.acceleration_limits = v.acceleration_limits;
  } else {
    ctx.velocity_limits = model.velocity_limit;
    ctx.acceleration_limits = Eigen::VectorXd::Constant(n, kInf);
  }
  for (int i = 0; i < n; ++i) {
    if (!(ctx.velocity_limits[i] > 0) || !(ctx.acceleration_limits[i] > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("MakeValidationContext: non-positive velocity/acceleration limit of DoF '",
                       model.dof_names[i], "'"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<int> ContextLinkIndex(const Model& model, const std::string& name) {
  const int l = model.LinkIndex(name);
  if (l < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "MakeValidationContext: '", name, "' is not a link of VKC model '", model.name, "'"));
  }
  return l;
}

// Which side (robot or object) and which rigid body each VKC link is on.
struct LinkSides {
  std::vector<int> body;
  std::vector<bool> is_object;
};

LinkSides MakeLinkSides(const Vkc& vkc) {
  LinkSides sides{RigidBodies(vkc.model), std::vector<bool>(vkc.model.num_links, false)};
  for (const VkcObjectLink& l : vkc.object_links) {
    if (l.link >= 0) sides.is_object[l.link] = true;
  }
  return sides;
}

// Links the world checker leaves out: O''s rigid body (kFixed only: under
// kPlanar / kFree the whole object moves with the robot) and the caller's.
absl::StatusOr<std::set<std::string>> WorldExcludedLinks(const Vkc& vkc, const LinkSides& sides,
                                                         const ValidationContextOptions& options) {
  const Model& model = vkc.model;
  std::set<std::string> excluded;
  if (vkc.constraint == ChainConstraint::kFixed && vkc.fixed_link >= 0) {
    for (int l = 0; l < model.num_links; ++l) {
      if (sides.body[l] == sides.body[vkc.fixed_link]) excluded.insert(model.link_names[l]);
    }
  }
  for (const std::string& name : options.world_excluded_links) {
    AUTOMOMA_RETURN_IF_ERROR(ContextLinkIndex(model, name).status());
    excluded.insert(name);
  }
  return excluded;
}

// The world checker, and the floor checker when options name floor elements:
// they go to their own checker, which also leaves out the floor-resting links.
absl::Status MakeWorldCheckers(const Vkc& vkc, const collision::CollisionWorld& world,
                               const ValidationContextOptions& options,
                               const std::set<std::string>& excluded, ValidationContext& ctx) {
  const Model& model = vkc.model;
  const std::set<std::string> floor_names(options.floor_elements.begin(),
                                          options.floor_elements.end());
  collision::CollisionWorld rest, floor;
  for (const collision::WorldElement& e : world.elements) {
    (floor_names.contains(e.name) ? floor : rest).elements.push_back(e);
  }
  for (const std::string& name : floor_names) {
    const bool known =
        std::any_of(floor.elements.begin(), floor.elements.end(),
                    [&](const collision::WorldElement& e) { return e.name == name; });
    if (!known) {
      return absl::InvalidArgumentError(absl::StrCat("MakeValidationContext: floor element '", name,
                                                     "' is not an element of the world"));
    }
  }
  collision::ExactCheckerOptions wo;
  wo.exclude_links = ctx.world_excluded_links;
  wo.check_self = false;
  AUTOMOMA_ASSIGN_OR_RETURN(collision::ExactChecker c,
                            collision::ExactChecker::Create(vkc.tree, model, rest, nullptr, wo));
  ctx.checker = std::make_shared<const collision::ExactChecker>(std::move(c));
  if (floor.elements.empty()) return absl::OkStatus();
  std::set<std::string> excused;
  for (const std::string& name : FloorRestingLinks(vkc)) excused.insert(name);
  for (const std::string& name : options.floor_excused_links) {
    AUTOMOMA_RETURN_IF_ERROR(ContextLinkIndex(model, name).status());
    excused.insert(name);
  }
  ctx.floor_excused_links.assign(excused.begin(), excused.end());
  collision::ExactCheckerOptions fo = wo;
  for (const std::string& name : excused) {
    if (!excluded.contains(name)) fo.exclude_links.push_back(name);
  }
  AUTOMOMA_ASSIGN_OR_RETURN(collision::ExactChecker f,
                            collision::ExactChecker::Create(vkc.tree, model, floor, nullptr, fo));
  ctx.floor_checker = std::make_shared<const collision::ExactChecker>(std::move(f));
  return absl::OkStatus();
}

// Self mask rules (a) adjacency on each side and (c) the caller's pairs.
absl::Status MaskAdjacentAndUserPairs(const Model& model, const LinkSides& sides,
                                      const ValidationContextOptions& options,
                                      ValidationContext& ctx) {
  const collision::LinkPairMask adjacent = collision::AdjacentLinkMask(model);
  ctx.self_mask = collision::LinkPairMask(model.num_links);
  for (int a = 0; a < model.num_links; ++a) {
    for (int b = a + 1; b < model.num_links; ++b) {
      if (sides.is_object[a] == sides.is_object[b] && adjacent.ignored(a, b)) {
        ctx.self_mask.Ignore(a, b, adjacent.reason(a, b));
      }
    }
  }
  for (const auto& [na, nb] : options.ignore_pairs) {
    AUTOMOMA_ASSIGN_OR_RETURN(const int a, ContextLinkIndex(model, na));
    AUTOMOMA_ASSIGN_OR_RETURN(const int b, ContextLinkIndex(model, nb));
    if (a != b) ctx.self_mask.Ignore(a, b, collision::IgnoreReason::kUser);
  }
  return absl::OkStatus();
}

// Self mask rule (a'): same-side pairs touching in every sampled configuration.
absl::Status MaskAlwaysCollidingPairs(const Vkc& vkc, const LinkSides& sides,
                                      const ValidationContextOptions& options,
                                      ValidationContext& ctx) {
  const Model& model = vkc.model;
  const int n = vkc.num_dofs();
  collision::LinkPairMask probe(model.num_links);
  for (int a = 0; a < model.num_links; ++a) {
    for (int b = a + 1; b < model.num_links; ++b) {
      if (sides.is_object[a] != sides.is_object[b] || ctx.self_mask.ignored(a, b)) {
        probe.Ignore(a, b, collision::IgnoreReason::kUser);
      }
    }
  }
  Rng rng(options.always_colliding_seed);
  auto sample = [&]() {
    Eigen::VectorXd q(n);
    for (int d = 0; d < n; ++d) {
      double lo = model.lower[d], hi = model.upper[d];
      const bool prismatic = model.dof_type[d] == JointType::kPrismatic;
      if (!std::isfinite(lo)) lo = prismatic ? -1.0 : -std::numbers::pi;
      if (!std::isfinite(hi)) hi = prismatic ? 1.0 : std::numbers::pi;
      q[d] = rng.Uniform(lo, hi);
    }
    return q;
  };
  Data data(model);
  // Every touching pair of the first sample.
  AUTOMOMA_ASSIGN_OR_RETURN(const LinkIndexPairs candidates,
                            TouchingPairs(vkc.tree, model, sample(), probe));
  // One two-link checker per candidate, then the other samples.
  std::vector<collision::ExactChecker> pair_checkers;
  for (const auto& [a, b] : candidates) {
    collision::LinkPairMask only(model.num_links);
    collision::ExactCheckerOptions po;
    for (int l = 0; l < model.num_links; ++l) {
      if (l != a && l != b) po.exclude_links.push_back(model.link_names[l]);
    }
    AUTOMOMA_ASSIGN_OR_RETURN(collision::ExactChecker pc,
                              collision::ExactChecker::Create(vkc.tree, model, {}, &only, po));
    pair_checkers.push_back(std::move(pc));
  }
  std::vector<bool> always(candidates.size(), true);
  for (int s = 1; s < options.always_colliding_samples; ++s) {
    const Eigen::VectorXd q = sample();
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (always[c] && !pair_checkers[c].CheckSelf(q, data).in_collision) always[c] = false;
    }
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (!always[c]) continue;
    const auto [a, b] = candidates[c];
    ctx.self_mask.Ignore(a, b, collision::IgnoreReason::kAlwaysColliding);
    ctx.always_colliding_pairs.push_back(
        absl::StrCat(model.link_names[a], "|", model.link_names[b]));
  }
  return absl::OkStatus();
}

// The configuration the grasp rule probes: options.grasp_configuration, or
// the neutral one with the object at its build-time joint values.
absl::StatusOr<Eigen::VectorXd> GraspReference(const Vkc& vkc,
                                               const ValidationContextOptions& options) {
  const int n = vkc.num_dofs();
  if (options.grasp_configuration.size() != 0) {
    if (options.grasp_configuration.size() != n || !options.grasp_configuration.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "MakeValidationContext: grasp_configuration has size ",
          options.grasp_configuration.size(), " (or non-finite values), VKC has ", n, " DoFs"));
    }
    return options.grasp_configuration;
  }
  Eigen::VectorXd x_ref = NeutralConfiguration(vkc.model);
  if (vkc.num_object_dofs > 0) {
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::VectorXd q_O,
                              ObjectValuesToVkc(vkc, vkc.object_joint_values));
    x_ref.tail(vkc.num_object_dofs) = q_O;
  }
  return x_ref;
}

// Self mask rule (b), the grasp rule: robot links of E's rigid body × object
// links that touch at the grasp configuration. Probe with a checker that sees
// only those candidate pairs; each found pair is masked and the probe rerun
// (Check stops at the first contact).
absl::Status MaskGraspPairs(const Vkc& vkc, const LinkSides& sides, const Eigen::VectorXd& x_ref,
                            ValidationContext& ctx) {
  const Model& model = vkc.model;
  if (vkc.end_effector_link < 0) return absl::OkStatus();
  collision::LinkPairMask probe(model.num_links);
  std::vector<std::string> probe_excluded;
  std::vector<bool> in_probe(model.num_links, false);
  for (int l = 0; l < model.num_links; ++l) {
    in_probe[l] = sides.is_object[l] || sides.body[l] == sides.body[vkc.end_effector_link];
    if (!in_probe[l]) probe_excluded.push_back(model.link_names[l]);
  }
  int candidates = 0;
  for (int a = 0; a < model.num_links; ++a) {
    for (int b = a + 1; b < model.num_links; ++b) {
      const bool candidate = in_probe[a] && in_probe[b] &&
                             sides.is_object[a] != sides.is_object[b] &&
                             !ctx.self_mask.ignored(a, b);
      if (candidate) {
        ++candidates;
      } else {
        probe.Ignore(a, b, collision::IgnoreReason::kUser);
      }
    }
  }
  collision::ExactCheckerOptions po;
  po.exclude_links = probe_excluded;
  if (candidates == 0) return absl::OkStatus();
  AUTOMOMA_ASSIGN_OR_RETURN(const LinkIndexPairs touching,
                            TouchingPairs(vkc.tree, model, x_ref, probe, po));
  for (const auto& [a, b] : touching) {
    ctx.self_mask.Ignore(a, b, collision::IgnoreReason::kUser);
    const int robot_link = sides.is_object[a] ? b : a, object_link = sides.is_object[a] ? a : b;
    ctx.grasp_pairs.push_back(
        absl::StrCat(model.link_names[robot_link], "|", model.link_names[object_link]));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ValidationContext> MakeValidationContext(const Vkc& vkc,
                                                        const RobotDescription* robot,
                                                        const collision::CollisionWorld* world,
                                                        const ValidationContextOptions& options) {
  ValidationContext ctx;
  ctx.vkc = &vkc;
  ctx.scene_bounds_W = options.scene_bounds_W;
  AUTOMOMA_RETURN_IF_ERROR(FillLimits(vkc, robot, ctx));
  const LinkSides sides = MakeLinkSides(vkc);
  AUTOMOMA_ASSIGN_OR_RETURN(const std::set<std::string> excluded,
                            WorldExcludedLinks(vkc, sides, options));
  ctx.world_excluded_links.assign(excluded.begin(), excluded.end());
  if (world == nullptr && !options.floor_elements.empty()) {
    return absl::InvalidArgumentError(
        "MakeValidationContext: floor_elements given without a world");
  }
  if (world != nullptr) {
    AUTOMOMA_RETURN_IF_ERROR(MakeWorldCheckers(vkc, *world, options, excluded, ctx));
  }
  AUTOMOMA_RETURN_IF_ERROR(MaskAdjacentAndUserPairs(vkc.model, sides, options, ctx));
  if (!options.check_self) return ctx;
  if (options.always_colliding_samples > 0) {
    AUTOMOMA_RETURN_IF_ERROR(MaskAlwaysCollidingPairs(vkc, sides, options, ctx));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::VectorXd x_ref, GraspReference(vkc, options));
  AUTOMOMA_RETURN_IF_ERROR(MaskGraspPairs(vkc, sides, x_ref, ctx));
  collision::ExactCheckerOptions so;
  AUTOMOMA_ASSIGN_OR_RETURN(
      collision::ExactChecker sc,
      collision::ExactChecker::Create(vkc.tree, vkc.model, {}, &ctx.self_mask, so));
  ctx.self_checker = std::make_shared<const collision::ExactChecker>(std::move(sc));
  return ctx;
}

namespace {

// Fills the violation fields of `r` (first violation only).
struct Verdict {
  ValidationReport& r;
  bool found() const { return r.kind != ViolationKind::kNone; }
  void Set(ViolationKind kind, int waypoint, double magnitude, std::vector<std::string> links,
           std::string what) {
    r.kind = kind;
    r.waypoint = waypoint;
    r.magnitude = magnitude;
    r.links = std::move(links);
    r.message =
        absl::StrCat(std::string(ViolationKindName(kind)), " at waypoint ", waypoint, ": ", what);
  }
};

// Marks `r` as invalid input at `waypoint` (−1: the whole call).
void SetInvalidInput(ValidationReport& r, int waypoint, std::string what) {
  r.kind = ViolationKind::kInvalidInput;
  r.waypoint = waypoint;
  r.message = absl::StrCat(
      "invalid_input", waypoint >= 0 ? absl::StrCat(" at waypoint ", waypoint) : "", ": ", what);
}

// False (with `r` marked invalid input) when a waypoint is absurd: a DoF
// more than kMaxOutsideLimits beyond a finite limit, or the planar base
// (DoFs 0 and 1, in the robot root frame) more than kMaxOutsideBounds
// outside the scene's x/y extent. Independent of check_limits: such a
// waypoint is garbage, and sweeping a segment to it costs minutes of FCL.
bool CheckPlausible(const ValidationContext& ctx, const Eigen::MatrixXd& X, ValidationReport& r) {
  const Vkc& vkc = *ctx.vkc;
  const Model& model = vkc.model;
  const int n = vkc.num_dofs();
  double base_lo[2] = {-kInf, -kInf}, base_hi[2] = {kInf, kInf};
  if (ctx.scene_bounds_W.has_value() && !ctx.scene_bounds_W->isEmpty() && vkc.num_base_dofs >= 2) {
    // As NarrowBaseToBounds: the box seen from the robot root frame.
    const Eigen::Isometry3d X_RW = vkc.X_W_robot_root.inverse();
    Eigen::AlignedBox3d box_R;
    for (int c = 0; c < 8; ++c) {
      box_R.extend(X_RW *
                   ctx.scene_bounds_W->corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
    for (int a = 0; a < 2; ++a) {
      base_lo[a] = box_R.min()[a] - limits::kMaxOutsideBounds;
      base_hi[a] = box_R.max()[a] + limits::kMaxOutsideBounds;
    }
  }
  for (int t = 0; t < static_cast<int>(X.cols()); ++t) {
    for (int i = 0; i < n; ++i) {
      const double x = X(i, t), lo = model.lower[i], hi = model.upper[i];
      std::string what;
      if (i < 2 && vkc.num_base_dofs >= 2 && (x < base_lo[i] || x > base_hi[i])) {
        what = absl::StrFormat(
            "base DoF %s = %g m is outside the scene bounds [%g, %g] by more than the limit of "
            "%g m (kMaxOutsideBounds)",
            model.dof_names[i], x, base_lo[i] + limits::kMaxOutsideBounds,
            base_hi[i] - limits::kMaxOutsideBounds, limits::kMaxOutsideBounds);
      } else if ((std::isfinite(lo) && x < lo - limits::kMaxOutsideLimits) ||
                 (std::isfinite(hi) && x > hi + limits::kMaxOutsideLimits)) {
        what = absl::StrFormat(
            "x[%d] (%s) = %g is beyond its limits [%g, %g] by more than the limit of %g "
            "(kMaxOutsideLimits, m or rad)",
            i, model.dof_names[i], x, lo, hi, limits::kMaxOutsideLimits);
      }
      if (!what.empty()) {
        r.dof = i;
        r.links = {model.dof_names[i]};
        SetInvalidInput(r, t, std::move(what));
        return false;
      }
    }
  }
  return true;
}

// False (with `r` marked invalid input) when the context, the states X, dt
// (unset: a state or segment check, no rates) or the options cannot be
// validated.
bool CheckInput(const ValidationContext& ctx, const Eigen::MatrixXd& X, std::optional<double> dt,
                const ValidationOptions& options, ValidationReport& r) {
  if (ctx.vkc == nullptr) {
    SetInvalidInput(r, -1, "the validation context has no VKC");
    return false;
  }
  const Model& model = ctx.vkc->model;
  const int n = ctx.vkc->num_dofs();
  const int T = static_cast<int>(X.cols());
  std::string what;
  if (X.rows() != n) {
    what = absl::StrFormat("trajectory has %d rows, the VKC has %d DoFs", X.rows(), n);
  } else if (T < 1) {
    what = "trajectory has no waypoints";
  } else if (dt.has_value() && (!std::isfinite(*dt) || *dt <= 0)) {
    what = absl::StrFormat("dt = %g s is not positive and finite", *dt);
  } else if (!(options.motion_resolution > 0)) {
    what = absl::StrFormat("motion_resolution = %g m is not positive", options.motion_resolution);
  } else if (ctx.velocity_limits.size() != n || ctx.acceleration_limits.size() != n) {
    what = "the validation context's limit vectors do not match the VKC";
  }
  if (!what.empty()) {
    SetInvalidInput(r, -1, std::move(what));
    return false;
  }
  for (int t = 0; t < T; ++t) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(X(i, t))) {
        r.dof = i;
        r.links = {model.dof_names[i]};
        SetInvalidInput(
            r, t, absl::StrFormat("x[%d] (%s) = %g is not finite", i, model.dof_names[i], X(i, t)));
        return false;
      }
    }
  }
  return CheckPlausible(ctx, X, r);
}

// Which checks of the header comment a TrajectoryCheck runs: all of them
// (ValidateTrajectory), or only limits and collision at the states and
// between them (ValidateState, ValidateSegment: no chain drift, no rates).
struct CheckSet {
  bool drift = true;
  bool rates = true;  // velocity and acceleration (needs dt)
};

// The checks of one trajectory, waypoint by waypoint, into one report: the
// ONE implementation of the per-state and per-segment checks, also behind
// ValidateState (one column) and ValidateSegment (two). Static collision of a
// waypoint is computed once (segment t−1 → t needs it).
class TrajectoryCheck {
 public:
  TrajectoryCheck(const ValidationContext& ctx, const Eigen::MatrixXd& X, double dt,
                  const ValidationOptions& options, const StopCondition& stop, ValidationReport& r,
                  Data& data, CheckSet checks = {})
      : ctx_(ctx),
        stop_(stop),
        model_(ctx.vkc->model),
        X_(X),
        dt_(dt),
        options_(options),
        r_(r),
        v_{r},
        n_(ctx.vkc->num_dofs()),
        T_(static_cast<int>(X.cols())),
        world_(options.check_collision && ctx.checker != nullptr),
        self_(options.check_collision && ctx.self_checker != nullptr),
        drift_kind_(ctx.vkc->constraint == ChainConstraint::kPlanar ? ViolationKind::kPlanarDrift
                                                                    : ViolationKind::kChainDrift),
        fixed_name_(ctx.vkc->fixed_link >= 0 ? model_.link_names[ctx.vkc->fixed_link] : ""),
        grasp_name_(ctx.vkc->grasp_link >= 0 ? model_.link_names[ctx.vkc->grasp_link] : ""),
        checks_(checks),
        data_(data),
        world_at_(T_),
        self_at_(T_) {}

  bool world() const { return world_; }
  bool self() const { return self_; }
  bool found() const { return v_.found(); }
  bool stopped() const { return r_.stop_reason != StopReason::kNone; }

  /// Drift over the whole trajectory (maxima regardless of the verdict).
  void MeasureDrift() {
    if (!checks_.drift) return;
    drift_.resize(T_);
    std::atomic<int> latch{0};
    StopPoller poller(stop_, &latch);  // one FK per waypoint: poll cheaply
    for (int t = 0; t < T_; ++t) {
      if (poller.ShouldStop()) {
        Stop(LatchedReason(latch), t, "measuring the chain drift");
        return;
      }
      drift_[t] = ComputeChainDrift(*ctx_.vkc, X_.col(t));
      r_.max_position_drift = std::max(r_.max_position_drift, drift_[t].position);
      r_.max_rotation_drift = std::max(r_.max_rotation_drift, drift_[t].rotation);
      r_.max_grasp_position_drift = std::max(r_.max_grasp_position_drift, drift_[t].grasp_position);
      r_.max_grasp_rotation_drift = std::max(r_.max_grasp_rotation_drift, drift_[t].grasp_rotation);
    }
  }

  /// Every check in waypoint order up to the first violation, or until the
  /// stop fires (checked before each waypoint and each segment: one of them
  /// is at least one FCL check, so the full Check is cheap next to it).
  void Run() {
    if (stopped()) return;
    for (int t = 0; t < T_ && !found(); ++t) {
      if (StopNow(t, "at waypoint")) return;
      if (options_.check_limits && JointLimitViolated(t)) break;
      if (WaypointCollides(t) || (checks_.drift && Drifts(t))) break;
      if (checks_.rates && options_.check_limits && t + 1 < T_ && RateLimitViolated(t)) break;
      if ((world_ || self_) && t + 1 < T_ && WaypointFree(t + 1)) {
        if (StopNow(t, "before the segment from waypoint")) return;
        CheckMotion(t);
      }
    }
  }

 private:
  void Stop(StopReason reason, int t, const char* where) {
    r_.stop_reason = reason;
    r_.waypoint = t;
    r_.message = absl::StrCat(reason == StopReason::kCancelled ? "cancelled" : "deadline passed",
                              " ", where, " ", t, " of ", T_, "; no verdict");
  }
  bool StopNow(int t, const char* where) {
    const StopReason reason = stop_.Check();
    if (reason == StopReason::kNone) return false;
    Stop(reason, t, where);
    return true;
  }

  const collision::CheckResult& StaticWorld(int t) {
    if (!world_at_[t]) {
      world_at_[t] = ctx_.checker->CheckWorld(X_.col(t), data_);
      ++r_.poses_checked;
      if (!world_at_[t]->in_collision && ctx_.floor_checker != nullptr) {
        world_at_[t] = ctx_.floor_checker->CheckWorld(X_.col(t), data_);
        ++r_.poses_checked;
      }
    }
    return *world_at_[t];
  }
  const collision::CheckResult& StaticSelf(int t) {
    if (!self_at_[t]) {
      self_at_[t] = ctx_.self_checker->CheckSelf(X_.col(t), data_);
      ++r_.poses_checked;
    }
    return *self_at_[t];
  }
  static std::vector<std::string> ContactLinks(const collision::CheckResult& c) {
    return {c.pair.link_a_name, c.pair.name_b};
  }
  bool WaypointFree(int t) {
    return (!world_ || !StaticWorld(t).in_collision) && (!self_ || !StaticSelf(t).in_collision);
  }
  double Velocity(int t, int i) const {
    return Difference(model_, i, X_(i, t + 1), X_(i, t)) / dt_;
  }

  bool JointLimitViolated(int t) {
    const double tol = options_.limit_tolerance;
    for (int i = 0; i < n_ && !found(); ++i) {
      const double x = X_(i, t), lo = model_.lower[i], hi = model_.upper[i];
      if (x < lo - tol || x > hi + tol) {
        r_.dof = i;
        const double beyond = x < lo ? lo - x : x - hi;
        v_.Set(ViolationKind::kJointLimit, t, beyond, {model_.dof_names[i]},
               absl::StrFormat("DoF %s = %.6g outside [%.6g, %.6g] by %.3g", model_.dof_names[i], x,
                               lo, hi, beyond));
      }
    }
    return found();
  }

  // Collision at the waypoint.
  bool WaypointCollides(int t) {
    if (world_ && StaticWorld(t).in_collision) {
      const collision::CheckResult& c = StaticWorld(t);
      v_.Set(ViolationKind::kWorldCollision, t, c.penetration_depth, ContactLinks(c),
             absl::StrFormat("%s, penetration %.3g m", PairName(c.pair), c.penetration_depth));
      return true;
    }
    if (self_ && StaticSelf(t).in_collision) {
      const collision::CheckResult& c = StaticSelf(t);
      v_.Set(ViolationKind::kSelfCollision, t, c.penetration_depth, ContactLinks(c),
             absl::StrFormat("%s, penetration %.3g m", PairName(c.pair), c.penetration_depth));
      return true;
    }
    return false;
  }

  // Chain drift: at the grasp, then at the object's root.
  bool Drifts(int t) {
    const ChainDrift& d = drift_[t];
    const double max_d = options_.max_position_drift, max_theta = options_.max_rotation_drift;
    if (d.grasp_position > max_d) {
      v_.Set(drift_kind_, t, d.grasp_position, {grasp_name_, fixed_name_},
             absl::StrFormat(
                 "the grasp on %s drifts d = %.4g m > %.4g m (theta = %.4g rad; at %s: %.4g m)",
                 grasp_name_, d.grasp_position, max_d, d.grasp_rotation, fixed_name_, d.position));
      return true;
    }
    if (d.position > max_d) {
      v_.Set(drift_kind_, t, d.position, {fixed_name_},
             absl::StrFormat("world-fixed link %s drifts d = %.4g m > %.4g m (theta = %.4g rad)",
                             fixed_name_, d.position, max_d, d.rotation));
      return true;
    }
    if (d.rotation > max_theta) {
      v_.Set(drift_kind_, t, d.rotation, {fixed_name_},
             absl::StrFormat("world-fixed link %s drifts theta = %.4g rad > %.4g rad (d = %.4g m)",
                             fixed_name_, d.rotation, max_theta, d.position));
      return true;
    }
    return false;
  }

  // Velocity t → t+1 and acceleration at t.
  bool RateLimitViolated(int t) {
    const double tol = options_.limit_tolerance;
    for (int i = 0; i < n_ && !found(); ++i) {
      const double vel = Velocity(t, i), vmax = ctx_.velocity_limits[i];
      if (std::abs(vel) > vmax * (1 + tol)) {
        r_.dof = i;
        v_.Set(ViolationKind::kVelocityLimit, t, std::abs(vel), {model_.dof_names[i]},
               absl::StrFormat(
                   "DoF %s velocity |%.4g| > %.4g between waypoints %d and %d (ratio %.3g)",
                   model_.dof_names[i], vel, vmax, t, t + 1, std::abs(vel) / vmax));
      }
    }
    for (int i = 0; i < n_ && t >= 1 && !found(); ++i) {
      const double acc = (Velocity(t, i) - Velocity(t - 1, i)) / dt_,
                   amax = ctx_.acceleration_limits[i];
      if (std::abs(acc) > amax * (1 + tol)) {
        r_.dof = i;
        v_.Set(ViolationKind::kAccelerationLimit, t, std::abs(acc), {model_.dof_names[i]},
               absl::StrFormat("DoF %s acceleration |%.4g| > %.4g (ratio %.3g)",
                               model_.dof_names[i], acc, amax, std::abs(acc) / amax));
      }
    }
    return found();
  }

  // Motion t → t+1, between two free waypoints: the earliest contact of the
  // world, floor and self checkers.
  void CheckMotion(int t) {
    Eigen::VectorXd q1 = X_.col(t + 1);
    for (int i = 0; i < n_; ++i) q1[i] = X_(i, t) + Difference(model_, i, X_(i, t + 1), X_(i, t));
    collision::MotionCheckOptions mo;
    mo.resolution = options_.motion_resolution;
    mo.max_steps = limits::kMaxMotionSubsteps;
    // The number of poses a checker would walk, before walking them: a
    // segment whose robot points travel more than kMaxMotionSubsteps
    // resolutions is invalid input, not a sweep of minutes.
    for (const collision::ExactChecker* c :
         {world_ ? ctx_.checker.get() : nullptr, world_ ? ctx_.floor_checker.get() : nullptr,
          self_ ? ctx_.self_checker.get() : nullptr}) {
      if (c == nullptr) continue;
      const double travel = c->DisplacementBound(X_.col(t), q1);
      const double wanted = std::ceil(travel / mo.resolution);
      if (!(wanted <= limits::kMaxMotionSubsteps)) {
        SetInvalidInput(
            r_, t,
            absl::StrFormat("the segment to waypoint %d moves a robot point up to %.6g m: %.6g "
                            "poses at motion_resolution %g m exceed the limit of %d per segment "
                            "(kMaxMotionSubsteps)",
                            t + 1, travel, wanted, mo.resolution, limits::kMaxMotionSubsteps));
        return;
      }
    }
    std::optional<collision::MotionCheckResult> hit;
    ViolationKind kind = ViolationKind::kNone;
    // Each checker after a contact at τ* sweeps only τ ≤ τ* (a later contact
    // could not be the first): the same verdict as full sweeps, and a world
    // contact found cheaply spares most of the (costly) self sweep.
    auto check = [&](const collision::ExactChecker& c, ViolationKind contact_kind) {
      mo.max_tau = hit ? hit->tau : 1.0;
      collision::MotionCheckResult m = c.CheckMotion(X_.col(t), q1, data_, mo);
      r_.poses_checked += m.num_checked;
      if (m.in_collision && (!hit || m.tau < hit->tau)) {
        hit = std::move(m);
        kind = contact_kind;
      }
    };
    if (world_) {
      for (const collision::ExactChecker* c : {ctx_.checker.get(), ctx_.floor_checker.get()}) {
        if (c != nullptr) check(*c, ViolationKind::kWorldCollision);
      }
    }
    if (self_) check(*ctx_.self_checker, ViolationKind::kSelfCollision);
    if (!hit) return;
    r_.tau = hit->tau;
    v_.Set(kind, t, hit->contact.penetration_depth, ContactLinks(hit->contact),
           absl::StrFormat(
               "between waypoints %d and %d (tau = %.3g of %d steps%s): %s, penetration %.3g m", t,
               t + 1, hit->tau, hit->num_steps, hit->step_limited ? ", step-limited" : "",
               PairName(hit->contact.pair), hit->contact.penetration_depth));
  }

  const ValidationContext& ctx_;
  const StopCondition& stop_;
  const Model& model_;
  const Eigen::MatrixXd& X_;
  const double dt_;
  const ValidationOptions& options_;
  ValidationReport& r_;
  Verdict v_;
  const int n_, T_;
  const bool world_, self_;
  const ViolationKind drift_kind_;
  const std::string fixed_name_, grasp_name_;
  const CheckSet checks_;
  std::vector<ChainDrift> drift_;
  Data& data_;
  std::vector<std::optional<collision::CheckResult>> world_at_, self_at_;
};

// The verdict's message when valid (`what` was validated; empty: a
// trajectory, with its drift), and what was not checked.
void FinishReport(const ValidationOptions& options, bool world, bool self, ValidationReport& r,
                  std::string_view what = {}) {
  r.valid = r.kind == ViolationKind::kNone;
  if (r.valid) {
    r.message =
        what.empty()
            ? absl::StrFormat(
                  "valid: %d waypoints, max drift at the grasp %.3g m / %.3g rad (object %.3g m)",
                  r.num_waypoints, r.max_grasp_position_drift, r.max_grasp_rotation_drift,
                  r.max_position_drift)
            : absl::StrCat("valid: ", std::string(what), " (", r.poses_checked, " poses checked)");
  }
  if (!world || !self) {
    std::vector<std::string> skipped;
    if (!world) skipped.push_back("world collision");
    if (!self) skipped.push_back("self collision");
    absl::StrAppend(&r.message, " [not checked: ", absl::StrJoin(skipped, ", "), "]");
  }
  if (!options.check_limits) absl::StrAppend(&r.message, " [limits not checked]");
}

}  // namespace

ValidationReport ValidateTrajectory(const ValidationContext& ctx, const Eigen::MatrixXd& X,
                                    double dt, const ValidationOptions& options,
                                    const StopCondition& stop) {
  ValidationReport r;
  r.num_waypoints = static_cast<int>(X.cols());
  if (!CheckInput(ctx, X, dt, options, r)) return r;
  Data data(ctx.vkc->model);
  TrajectoryCheck check(ctx, X, dt, options, stop, r, data);
  check.MeasureDrift();
  r.world_collision_checked = check.world();
  r.self_collision_checked = check.self();
  check.Run();
  if (check.stopped()) return r;  // no verdict: valid stays false
  FinishReport(options, check.world(), check.self(), r);
  return r;
}

namespace {

// ValidateState / ValidateSegment: the columns of X as waypoints, limits and
// collision only (TrajectoryCheck with CheckSet{drift, rates off}).
ValidationReport ValidateStates(const ValidationContext& ctx, const Eigen::MatrixXd& X, Data& data,
                                const ValidationOptions& options, std::string_view what) {
  ValidationReport r;
  r.num_waypoints = static_cast<int>(X.cols());
  if (!CheckInput(ctx, X, std::nullopt, options, r)) return r;
  if (static_cast<int>(data.X_WL.size()) != ctx.vkc->model.num_links) {
    SetInvalidInput(r, -1, "the FK scratch Data is not one of the VKC model");
    return r;
  }
  const StopCondition never;
  TrajectoryCheck check(ctx, X, /*dt=*/0.0, options, never, r, data,
                        CheckSet{.drift = false, .rates = false});
  r.world_collision_checked = check.world();
  r.self_collision_checked = check.self();
  check.Run();
  FinishReport(options, check.world(), check.self(), r, what);
  return r;
}

}  // namespace

ValidationReport ValidateState(const ValidationContext& ctx, const Eigen::VectorXd& x, Data& data,
                               const ValidationOptions& options) {
  return ValidateStates(ctx, x, data, options, "1 configuration");
}

ValidationReport ValidateSegment(const ValidationContext& ctx, const Eigen::VectorXd& x0,
                                 const Eigen::VectorXd& x1, Data& data,
                                 const ValidationOptions& options) {
  if (x0.size() != x1.size()) {
    ValidationReport r;
    r.num_waypoints = 2;
    SetInvalidInput(
        r, -1, absl::StrFormat("segment endpoints have sizes %d and %d", x0.size(), x1.size()));
    return r;
  }
  Eigen::MatrixXd X(x0.size(), 2);
  X << x0, x1;
  return ValidateStates(ctx, X, data, options, "segment");
}

absl::StatusOr<std::vector<std::pair<std::string, std::string>>> HomePoseContacts(
    const RobotDescription& robot) {
  const Model& model = robot.model;
  collision::LinkPairMask probe = collision::AdjacentLinkMask(model);
  collision::IgnoreNamedPairs(model, robot.self_collision_ignore, collision::IgnoreReason::kConfig,
                              probe);
  Eigen::VectorXd q = robot.retract_config;
  if (q.size() != model.num_dofs) q = NeutralConfiguration(model);
  AUTOMOMA_ASSIGN_OR_RETURN(const LinkIndexPairs touching,
                            TouchingPairs(robot.tree, model, q, std::move(probe)));
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : touching) {
    out.emplace_back(std::min(model.link_names[a], model.link_names[b]),
                     std::max(model.link_names[a], model.link_names[b]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

absl::Status FindHomePoseContacts(RobotDescription& robot) {
  AUTOMOMA_ASSIGN_OR_RETURN(robot.home_pose_contacts, HomePoseContacts(robot));
  for (const auto& [a, b] : *robot.home_pose_contacts) {
    robot.warnings.push_back(absl::StrCat(
        "links ", a, " and ", b, " touch in the home (retract) pose: ",
        robot.excuse_home_pose_contacts
            ? "excused from self-collision checks (home_pose_contacts: check keeps them)"
            : "checked (home_pose_contacts: check), so plans near that pose will fail"));
  }
  return absl::OkStatus();
}

}  // namespace automoma::validate
