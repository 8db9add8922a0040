// Robot-only motion (engine/tasks/robot_motion.h) with the project's
// summit_franka (arm-only: fixed_base, the base at the origin unless said
// otherwise) among box scenes built here, and, when the shared assets are
// present, the shared cuRobo Franka with its own sphere model. Also the
// pieces it is made of: the endpoint ramp of the collision terms
// (collision_terms.h) and the spline repair (spline_repair.h).
//
// Independent checks of every success (ExpectValidMotion): the samples
// start at the start and end at the goal, stay within the position
// limits, their finite-difference velocities and accelerations within the
// limits, and an ExactChecker built here from the VKC's own tree and the
// scene (floor elements left out: the base rests on them) finds every
// segment between consecutive samples free by CheckMotion at 5 mm (the
// validator uses 10 mm), floor clearance of the arm checked by FK.
//
// The problems are posed with the sphere model pinned to the covering fit
// of 12 spheres and 4 cm overshoot (PinnedSpheres): the fallbacks under
// test depend on what the sphere model sees, so a change of the default
// model must not silently turn a test into a different one; each test
// asserts its preconditions (the straight segment collides, the sphere
// model rejects the endpoint, the unrepaired spline collides, ...).

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "absl/strings/str_format.h"
#include "engine/collision/exact_checker.h"
#include "engine/collision/sphere_model.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/scene/scene.h"
#include "engine/tasks/collision_terms.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/robot_motion.h"
#include "engine/tasks/spline_repair.h"
#include "engine/trajopt/residual_term.h"
#include "engine/trajopt/time_scaling.h"
#include "engine/validate/collision_world.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/tasks/tasks_test_util.h"

namespace automoma::tasks {
namespace {

using ContextPtr = std::shared_ptr<const PlanningContext>;

SceneElement Box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& xyz,
                 std::vector<std::string> tags = {}) {
  SceneElement e;
  e.name = name;
  e.type = SceneElement::Type::kBox;
  e.geometry.kind = Geometry::Kind::kBox;
  e.geometry.box_size = size;
  e.X_WE.translation() = xyz;
  e.tags = std::move(tags);
  return e;
}

// A floor (top at z = 0) plus `elements`.
SceneDescription Scene(const std::string& name, std::vector<SceneElement> elements) {
  SceneDescription s;
  s.name = name;
  s.elements = {Box("floor", {3.0, 3.0, 0.05}, {0.0, 0.0, -0.025}, {"floor"})};
  s.elements.insert(s.elements.end(), elements.begin(), elements.end());
  s.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1.5, -1.5, -0.1), Eigen::Vector3d(1.5, 1.5, 2.0));
  return s;
}

// A wall in the plane y = 0 in front of the robot, from x = 0.42 m out,
// floor to 1.9 m, with a 0.5 m window above z = 0.8 m between x = 0.42 and
// 0.8 m: an arm on one side must lift into the window to reach the other.
SceneDescription WindowScene() {
  const double x0 = 0.42, x2 = 1.4, wz0 = 0.8, wz1 = 1.3, wx1 = 0.8, zt = 1.9, w = 0.02;
  return Scene("window",
               {Box("wall_low", {x2 - x0, w, wz0}, {(x0 + x2) / 2, 0, wz0 / 2}),
                Box("wall_high", {x2 - x0, w, zt - wz1}, {(x0 + x2) / 2, 0, (wz1 + zt) / 2}),
                Box("wall_far", {x2 - wx1, w, wz1 - wz0}, {(wx1 + x2) / 2, 0, (wz0 + wz1) / 2})});
}

// Two cubbies (boxes open toward the robot) side by side at y = ±0.35 m,
// x from 0.6 to 1.0 m, z from 0.45 to 0.95 m, 0.36 m wide inside.
SceneDescription CubbyScene() {
  std::vector<SceneElement> el;
  const double w = 0.02, x0 = 0.6, x1 = 1.0, zb = 0.45, zt = 0.95, half_width = 0.18;
  for (const double c : {0.35, -0.35}) {
    const std::string n = c > 0 ? "left" : "right";
    const double y0 = c - half_width, y1 = c + half_width;
    el.push_back(Box(n + "_bottom", {x1 - x0, y1 - y0 + 2 * w, w}, {(x0 + x1) / 2, c, zb - w / 2}));
    el.push_back(Box(n + "_top", {x1 - x0, y1 - y0 + 2 * w, w}, {(x0 + x1) / 2, c, zt + w / 2}));
    el.push_back(
        Box(n + "_back", {w, y1 - y0 + 2 * w, zt - zb + 2 * w}, {x1 + w / 2, c, (zb + zt) / 2}));
    el.push_back(
        Box(n + "_side0", {x1 - x0, w, zt - zb}, {(x0 + x1) / 2, y0 - w / 2, (zb + zt) / 2}));
    el.push_back(
        Box(n + "_side1", {x1 - x0, w, zt - zb}, {(x0 + x1) / 2, y1 + w / 2, (zb + zt) / 2}));
  }
  return Scene("cubbies", el);
}

// Two upright plates beside the arm's retract pose, at y = ±0.25 m.
SceneDescription PlateScene() {
  return Scene("plates", {Box("plate_left", {0.5, 0.02, 0.6}, {0.5, 0.25, 0.85}),
                          Box("plate_right", {0.5, 0.02, 0.6}, {0.5, -0.25, 0.85})});
}

// The sphere model the problems were posed with (see the header comment).
PlanningContextOptions PinnedSpheres() {
  PlanningContextOptions o;
  o.spheres.fitter = collision::SphereFitter::kCovering;
  o.spheres.covering.max_spheres = 12;
  o.spheres.covering.max_overshoot = 0.04;
  return o;
}

const RobotDescription& Summit() { return *test_util::SummitFranka(); }

// One context per scene name, built once per test binary.
const ContextPtr& SummitContext(const SceneDescription& scene) {
  static auto* cache = new std::map<std::string, ContextPtr>;
  auto it = cache->find(scene.name);
  if (it != cache->end()) return it->second;
  auto ctx = BuildRobotMotionContext(Summit(), &scene, PinnedSpheres());
  EXPECT_TRUE(ctx.ok()) << ctx.status();
  return cache->emplace(scene.name, ctx.ok() ? *ctx : nullptr).first->second;
}

// A robot state: base (x, y, yaw) and the 7 arm joints.
Eigen::VectorXd State(const Vkc& vkc, const Eigen::Vector3d& base,
                      std::initializer_list<double> arm) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(vkc.num_dofs());
  for (int d = 0; d < vkc.num_base_dofs; ++d) x[d] = base[d];
  int k = vkc.num_base_dofs;
  for (const double a : arm) x[k++] = a;
  return x;
}
Eigen::VectorXd Arm(const Vkc& vkc, std::initializer_list<double> arm) {
  return State(vkc, Eigen::Vector3d::Zero(), arm);
}
Eigen::VectorXd Retract(const Vkc& vkc) {
  auto r = RobotVectorToVkc(vkc, Summit().model, Summit().retract_config, 0.0);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : Eigen::VectorXd::Zero(vkc.num_dofs());
}

PlanOptions ArmOnly() {
  PlanOptions o = test_util::FastPlanOptions();
  o.fixed_base = true;
  return o;
}

std::string Describe(const PlanResult& r) {
  return absl::StrFormat("%s (source %s, repairs %d, overrides %d/%d): %s",
                         std::string(PlanStatusName(r.status)),
                         std::string(PlanSourceName(r.source)), r.spline_repairs,
                         r.start_exact_override, r.goal_exact_override, r.message);
}

PlanResult PlanOne(const PlanningContext& ctx, const RobotMotionItem& item, const PlanOptions& o,
                   const RobotMotionOptions& mo = {}) {
  auto rs = PlanRobotMotion(ctx, {&item, 1}, o, mo);
  EXPECT_TRUE(rs.ok()) << rs.status();
  return rs.ok() ? (*rs)[0] : PlanResult{};
}

// The independent check of the header comment. `goal`: the expected last
// sample (empty = not checked).
void ExpectValidMotion(const PlanningContext& ctx, const SceneDescription* scene,
                       const PlanResult& r, const Eigen::VectorXd& start,
                       const Eigen::VectorXd& goal = {}) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << Describe(r);
  ASSERT_TRUE(r.timed.has_value());
  EXPECT_TRUE(r.validation.valid) << r.validation.message;
  const Vkc& vkc = *ctx.vkc;
  const Model& model = vkc.model;
  const Eigen::MatrixXd& S = r.timed->samples;
  const double dt = r.timed->sample_dt;
  ASSERT_EQ(S.rows(), vkc.num_dofs());
  ASSERT_GE(S.cols(), 2);
  ASSERT_GT(dt, 0.0);
  EXPECT_LE((S.col(0) - start).cwiseAbs().maxCoeff(), 1e-9);
  if (goal.size() > 0) {
    EXPECT_LE((S.col(S.cols() - 1) - goal).cwiseAbs().maxCoeff(), 1e-6);
  }
  for (int t = 0; t < S.cols(); ++t) {
    for (int d = 0; d < model.num_dofs; ++d) {
      ASSERT_GE(S(d, t), model.lower[d] - 1e-9) << model.dof_names[d] << " at " << t;
      ASSERT_LE(S(d, t), model.upper[d] + 1e-9) << model.dof_names[d] << " at " << t;
    }
  }
  const Eigen::VectorXd& vmax = ctx.dof.velocity_limits;
  const Eigen::VectorXd& amax = ctx.dof.acceleration_limits;
  for (int t = 0; t + 1 < S.cols(); ++t) {
    const Eigen::VectorXd v = (S.col(t + 1) - S.col(t)) / dt;
    for (int d = 0; d < model.num_dofs; ++d) {
      ASSERT_LE(std::abs(v[d]), vmax[d] * (1 + 1e-6)) << model.dof_names[d] << " at " << t;
    }
    if (t == 0) continue;
    const Eigen::VectorXd a = (S.col(t + 1) - 2 * S.col(t) + S.col(t - 1)) / (dt * dt);
    for (int d = 0; d < model.num_dofs; ++d) {
      ASSERT_LE(std::abs(a[d]), amax[d] * (1 + 1e-6)) << model.dof_names[d] << " at " << t;
    }
  }
  // Exact world (floor left out) and self (the validator's mask) between samples.
  collision::CollisionWorld world;
  if (scene != nullptr) {
    auto w = validate::BuildCollisionWorld(*scene, {}, {"floor"});
    ASSERT_TRUE(w.ok()) << w.status();
    world = std::move(w->world);
  }
  auto checker =
      collision::ExactChecker::Create(vkc.tree, model, world, &ctx.validation->self_mask);
  ASSERT_TRUE(checker.ok()) << checker.status();
  Data data(model);
  collision::MotionCheckOptions mo;
  mo.resolution = 0.005;
  for (int t = 0; t + 1 < S.cols(); ++t) {
    const collision::MotionCheckResult m = checker->CheckMotion(S.col(t), S.col(t + 1), data, mo);
    ASSERT_FALSE(m.in_collision) << "samples " << t << " → " << t + 1 << ": "
                                 << m.contact.pair.link_a_name << " vs " << m.contact.pair.name_b;
    ASSERT_FALSE(m.step_limited);
  }
  // The arm (links moved by an arm joint) stays above the floor: its link
  // origins by FK (a coarse but independent floor check).
  if (scene == nullptr) return;
  auto floor_z = FloorHeight(*scene, {"floor"});
  ASSERT_TRUE(floor_z.ok()) << floor_z.status();
  if (!floor_z->has_value()) return;
  for (int t = 0; t < S.cols(); ++t) {
    ForwardKinematics(model, data, S.col(t), vkc.X_W_robot_root);
    for (int l = 0; l < model.num_links; ++l) {
      if (model.dof_of_link[l] >= vkc.num_base_dofs) {
        ASSERT_GT(data.X_WL[l].translation().z(), **floor_z) << model.link_names[l];
      }
    }
  }
}

// ---------------------------------------------------------------------------
// The endpoint ramp (collision_terms.h).

// A span-k term with one residual row = 1 and violation 0.3 m everywhere.
class ConstantTerm final : public trajopt::ResidualTerm {
 public:
  explicit ConstantTerm(int span) : span_(span) {}
  std::string_view name() const override { return "constant"; }
  int span() const override { return span_; }
  int max_rows(const Vkc&) const override { return 1; }
  double tolerance() const override { return 0.0; }
  int Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch*,
               Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
               double* violation) const override {
    residual[0] = 1.0;
    if (jacobian != nullptr) jacobian->row(0).setConstant(2.0);
    (void)in;
    *violation = 0.3;
    return 1;
  }

 private:
  int span_;
};

TEST(RampedCollisionTerm, FadesTheTermInOverTheRampAndAllowsTheEndpointPenetration) {
  const Vkc& vkc = *SummitContext(PlateScene())->vkc;
  const int T = 12, R = 4;
  for (const int span : {1, 2}) {
    const RampedCollisionTerm ramped(std::make_shared<ConstantTerm>(span), R, 0.3, 2, 0.1);
    EXPECT_EQ(ramped.span(), span);
    EXPECT_EQ(ramped.name(), "constant_ramped");
    for (int f = 0; f + span <= T; ++f) {
      // Reference: the smallest factor over the block's waypoints.
      double s = 1.0, allow = 0.0;
      for (int t = f; t < f + span; ++t) {
        const double ss = std::min(1.0, t / 4.0), sg = std::min(1.0, (T - 1 - t) / 2.0);
        if (std::min(ss, sg) < s) {
          s = std::min(ss, sg);
          allow = std::max((1 - ss) * 0.3, (1 - sg) * 0.1);
        }
      }
      trajopt::BlockInput in;
      in.vkc = &vkc;
      in.num_waypoints = T;
      in.first = f;
      in.span = span;
      Eigen::VectorXd r(1);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(1, span * vkc.num_dofs());
      double violation = -std::numeric_limits<double>::infinity();
      ASSERT_EQ(ramped.Evaluate(in, nullptr, r, &J, &violation), 1);
      EXPECT_NEAR(r[0], s, 1e-12) << "span " << span << " block " << f;
      EXPECT_NEAR(J(0, 0), 2.0 * s, 1e-12);
      EXPECT_NEAR(violation, 0.3 - allow, 1e-12) << "span " << span << " block " << f;
    }
  }
  // At the start's own block the whole penetration is allowed; from R on none.
  const RampedCollisionTerm start_only(std::make_shared<ConstantTerm>(1), R, 0.3, 0, 0.0);
  EXPECT_EQ(start_only.Ramp(0, T), std::make_pair(0.0, 0.3));
  EXPECT_EQ(start_only.Ramp(R, T), std::make_pair(1.0, 0.0));
  EXPECT_EQ(start_only.Ramp(T - 1, T), std::make_pair(1.0, 0.0));
}

// ---------------------------------------------------------------------------
// Spline repair (spline_repair.h).

TEST(TimeStraightSegments, RestsAtEveryKnotOnTheChordsWithinTheLimits) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 4, K = 6;
  Eigen::MatrixXd knots(n, K);
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < n; ++i) knots(i, k) = u(rng);
  knots.col(3) = knots.col(2);  // a repeated knot is skipped
  const Eigen::VectorXd v = Eigen::Vector4d(1.0, 2.0, 0.5, 1.5);
  const Eigen::VectorXd a = Eigen::Vector4d(3.0, 1.0, 2.0, 4.0);
  const Eigen::VectorXd j = Eigen::Vector4d(50.0, 20.0, 30.0, 40.0);
  const double dt = 0.01;
  ASSERT_OK_AND_ASSIGN(trajopt::TimedTrajectory t, TimeStraightSegments(knots, v, a, j, dt, 0.95));
  const Eigen::MatrixXd& S = t.samples;
  EXPECT_EQ(t.waypoints, S);
  EXPECT_DOUBLE_EQ(t.sample_dt, dt);
  EXPECT_NEAR(t.duration, (S.cols() - 1) * dt, 1e-12);
  // Every knot is a sample, in order, and every sample between two knots
  // lies on their chord.
  int next = 1, last_knot_col = 0;
  for (int c = 1; c < S.cols(); ++c) {
    while (next < K && (knots.col(next) - knots.col(next - 1)).norm() < 1e-12) ++next;
    ASSERT_LT(next, K);
    const Eigen::VectorXd p0 = knots.col(next - 1), d = knots.col(next) - p0;
    const double s = (S.col(c) - p0).dot(d) / d.squaredNorm();
    EXPECT_LE((S.col(c) - (p0 + s * d)).norm(), 1e-12) << "sample " << c << " off its chord";
    EXPECT_GE(s, -1e-12);
    EXPECT_LE(s, 1.0 + 1e-12);
    if ((S.col(c) - knots.col(next)).norm() == 0.0) {
      // At rest at the knot: the samples on either side are close.
      EXPECT_GT(c, last_knot_col);
      last_knot_col = c;
      ++next;
    }
  }
  EXPECT_EQ(next, K) << "not every knot is a sample";
  for (int c = 0; c + 1 < S.cols(); ++c) {
    const Eigen::VectorXd vel = (S.col(c + 1) - S.col(c)) / dt;
    EXPECT_TRUE((vel.cwiseAbs().array() <= v.array() * 0.95 + 1e-9).all()) << c;
    if (c == 0) continue;
    const Eigen::VectorXd acc = (S.col(c + 1) - 2 * S.col(c) + S.col(c - 1)) / (dt * dt);
    EXPECT_TRUE((acc.cwiseAbs().array() <= a.array() * 0.95 + 1e-6).all()) << c;
  }
  EXPECT_LE(t.max_velocity_ratio, 0.95 + 1e-12);
  EXPECT_LE(t.max_acceleration_ratio, 0.95 + 1e-12);
  EXPECT_LE(t.max_jerk_ratio, 0.95 + 1e-12);
  EXPECT_GT(t.max_velocity_ratio, 0.5);  // not needlessly slow
  // Bad input.
  EXPECT_FALSE(TimeStraightSegments(knots, v, a, j, 0.0).ok());
  EXPECT_FALSE(TimeStraightSegments(knots, Eigen::Vector2d(1, 1), a, j, dt).ok());
  Eigen::MatrixXd bad = knots;
  bad(0, 0) = std::nan("");
  EXPECT_FALSE(TimeStraightSegments(bad, v, a, j, dt).ok());
}

// The arm's joint 1 rotated toward plate_left: the first angle at which the
// exact checker finds contact (bisection to 1e-6 rad) from a free `from`.
double ContactAngle(const PlanningContext& ctx, const Eigen::VectorXd& from, double toward) {
  const int j1 = ctx.vkc->num_base_dofs;
  Data data(ctx.vkc->model);
  Eigen::VectorXd x = from;
  double free = from[j1], hit = toward;
  x[j1] = hit;
  EXPECT_FALSE(validate::ValidateState(*ctx.validation, x, data).valid)
      << "no contact up to " << toward;
  while (std::abs(hit - free) > 1e-6) {
    x[j1] = 0.5 * (free + hit);
    (validate::ValidateState(*ctx.validation, x, data).valid ? free : hit) = x[j1];
  }
  return hit;
}

TEST(SplineRepair, DensifiesTheKnotsOfASplineThatBulgesIntoAnObstacle) {
  const ContextPtr& ctx = SummitContext(PlateScene());
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  const int j1 = vkc.num_base_dofs;
  const Eigen::VectorXd q0 = Retract(vkc);
  const double contact = ContactAngle(*ctx, q0, 1.2);
  // Knots: joint 1 from 0 to a in two steps, then held (the arm stops
  // short of the plate): the clamped spline overshoots a after the stop.
  auto knots_to = [&](double a) {
    Eigen::MatrixXd K(vkc.num_dofs(), 6);
    const double s[] = {0.0, 0.5, 1.0, 1.0, 1.0, 1.0};
    for (int k = 0; k < 6; ++k) {
      K.col(k) = q0;
      K(j1, k) = s[k] * a;
    }
    return K;
  };
  const double dt = 0.15;
  trajopt::TimeScalingOptions ts;
  ts.sample_dt = 0.02;
  ASSERT_OK_AND_ASSIGN(
      const trajopt::TimedTrajectory probe,
      trajopt::TimeScaleAndResample(knots_to(1.0), dt, ctx->dof.velocity_limits,
                                    ctx->dof.acceleration_limits, ctx->dof.jerk_limits, ts));
  const double overshoot = probe.samples.row(j1).maxCoeff() - 1.0;  // per unit of a
  ASSERT_GT(overshoot, 0.02);
  // Stop short of the contact by 60 % of the overshoot: the polyline is
  // free, the spline reaches into the plate.
  const double a = contact / (1.0 + 0.6 * overshoot);
  const Eigen::MatrixXd knots = knots_to(a);
  ASSERT_TRUE(ValidatePolyline(*ctx->validation, knots, {}).valid);

  SplineRepairOptions ro;
  ro.sample_dt = 0.02;
  ro.max_repairs = 3;
  ASSERT_OK_AND_ASSIGN(RepairedTrajectory rep,
                       TimeScaleAndValidate(*ctx->validation, ctx->dof, knots, dt, ro, {}));
  EXPECT_FALSE(rep.unrepaired.valid);
  EXPECT_EQ(rep.unrepaired.kind, validate::ViolationKind::kWorldCollision)
      << rep.unrepaired.message;
  EXPECT_TRUE(rep.polyline_checked);
  EXPECT_TRUE(rep.polyline_valid);
  EXPECT_TRUE(rep.valid) << rep.report.message;
  EXPECT_GE(rep.repairs, 1);
  EXPECT_FALSE(rep.straight_segments);
  // Independently: the returned samples never pass the contact angle, and
  // re-validate; the first spline's did pass it.
  EXPECT_LT(rep.timed.samples.row(j1).maxCoeff(), contact);
  EXPECT_GT(a * (1.0 + overshoot), contact);
  EXPECT_TRUE(
      validate::ValidateTrajectory(*ctx->validation, rep.timed.samples, rep.timed.sample_dt).valid);

  // No densification allowed: the straight-segment timing is the last resort.
  ro.max_repairs = 0;
  ASSERT_OK_AND_ASSIGN(rep, TimeScaleAndValidate(*ctx->validation, ctx->dof, knots, dt, ro, {}));
  EXPECT_TRUE(rep.valid) << rep.report.message;
  EXPECT_TRUE(rep.straight_segments);
  EXPECT_LE(rep.timed.samples.row(j1).maxCoeff(), a + 1e-12);
  ro.straight_fallback = false;
  ASSERT_OK_AND_ASSIGN(rep, TimeScaleAndValidate(*ctx->validation, ctx->dof, knots, dt, ro, {}));
  EXPECT_FALSE(rep.valid);

  // A polyline that itself collides is not repaired.
  ro.max_repairs = 3;
  ro.straight_fallback = true;
  ASSERT_OK_AND_ASSIGN(
      rep, TimeScaleAndValidate(*ctx->validation, ctx->dof, knots_to(contact + 0.05), dt, ro, {}));
  EXPECT_FALSE(rep.valid);
  EXPECT_TRUE(rep.polyline_checked);
  EXPECT_FALSE(rep.polyline_valid);
  EXPECT_EQ(rep.repairs, 0);
}

// ---------------------------------------------------------------------------
// PlanRobotMotion.

TEST(PlanRobotMotion, JointGoalAroundAWallThroughItsWindow) {
  const SceneDescription scene = WindowScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  RobotMotionItem item;
  item.start = Arm(vkc, {0.45, 0.4, 0.0, -1.6, 0.0, 2.0, 0.785});
  item.goal.joints = Arm(vkc, {-0.45, 0.4, 0.0, -1.6, 0.0, 2.0, 0.785});
  Data data(vkc.model);
  // Preconditions: both ends free, the straight segment through the wall not.
  ASSERT_TRUE(validate::ValidateState(*ctx->validation, item.start, data).valid);
  ASSERT_TRUE(validate::ValidateState(*ctx->validation, item.goal.joints, data).valid);
  ASSERT_FALSE(
      validate::ValidateSegment(*ctx->validation, item.start, item.goal.joints, data).valid);
  // The chassis' fitted spheres overshoot into the wall's foot (x = 0.42 m)
  // in every configuration, the meshes clear it: both ends are accepted by
  // the exact checker, and with the base fixed those spheres are left out
  // of trajopt's terms (a constant violation), so trajopt itself succeeds.
  EXPECT_GT(SpherePenetration(*ctx, item.start), ctx->collision_options.tolerance);
  const PlanResult r = PlanOne(*ctx, item, ArmOnly());
  ExpectValidMotion(*ctx, &scene, r, item.start, item.goal.joints);
  EXPECT_TRUE(r.start_exact_override);
  EXPECT_TRUE(r.goal_exact_override);
  EXPECT_EQ(r.source, PlanSource::kTrajopt) << Describe(r);
  EXPECT_EQ(r.num_goals, 1);
  EXPECT_GE(r.pairs_tried, 1);
  // The base never moved (fixed_base), exactly.
  for (int d = 0; d < vkc.num_base_dofs; ++d)
    EXPECT_EQ(r.timed->samples.row(d).cwiseAbs().maxCoeff(), 0.0);
}

// cubby problem: the hand deep in the left cubby to deep in the right one
// (the configurations are IK answers for the TCP 0.2 m inside each cubby,
// pointing in).
RobotMotionItem CubbyItem(const Vkc& vkc) {
  RobotMotionItem item;
  item.start =
      Arm(vkc, {1.4928358, 0.63360826, -1.020038, -1.8968395, -2.179241, 2.5342167, 0.52584169});
  item.goal.joints =
      Arm(vkc, {-0.4215143, 0.37239651, -0.21239346, -1.9685485, 2.3695251, 2.1626598, 1.377203});
  return item;
}

TEST(PlanRobotMotion, GeometricSeedSolvesWhatTrajoptCannot) {
  const SceneDescription scene = CubbyScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  const RobotMotionItem item = CubbyItem(vkc);
  Data data(vkc.model);
  ASSERT_TRUE(validate::ValidateState(*ctx->validation, item.start, data).valid);
  ASSERT_TRUE(validate::ValidateState(*ctx->validation, item.goal.joints, data).valid);
  ASSERT_FALSE(
      validate::ValidateSegment(*ctx->validation, item.start, item.goal.joints, data).valid);
  RobotMotionOptions mo;
  mo.geometric_seeds = false;
  const PlanResult without = PlanOne(*ctx, item, ArmOnly(), mo);
  EXPECT_EQ(without.status, PlanStatus::kTrajoptFail) << Describe(without);
  EXPECT_EQ(without.source, PlanSource::kNone);
  mo.geometric_seeds = true;
  const PlanResult with = PlanOne(*ctx, item, ArmOnly(), mo);
  ExpectValidMotion(*ctx, &scene, with, item.start, item.goal.joints);
  EXPECT_TRUE(with.source == PlanSource::kTrajoptGeometricSeed ||
              with.source == PlanSource::kGeometricPath)
      << Describe(with);
  EXPECT_GE(with.pairs_tried, 2);  // the line, then the geometric seed

  // The last resort: trajopt given one iteration cannot smooth the seed,
  // and the geometric path itself is returned, at rest at its vertices.
  PlanOptions weak = ArmOnly();
  weak.trajopt_iterations = 1;
  weak.trajopt_seeds = 1;
  const PlanResult path = PlanOne(*ctx, item, weak, mo);
  ExpectValidMotion(*ctx, &scene, path, item.start, item.goal.joints);
  EXPECT_EQ(path.source, PlanSource::kGeometricPath) << Describe(path);
  EXPECT_EQ(path.waypoints, path.timed->samples);
}

TEST(PlanRobotMotion, WarmStartIsTheFirstSeed) {
  const SceneDescription scene = CubbyScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const RobotMotionItem item = CubbyItem(*ctx->vkc);
  const PlanResult seeded = PlanOne(*ctx, item, ArmOnly());
  ASSERT_EQ(seeded.status, PlanStatus::kSuccess) << Describe(seeded);
  ASSERT_EQ(seeded.source, PlanSource::kTrajoptGeometricSeed) << Describe(seeded);
  ASSERT_EQ(seeded.waypoints.cols(), ArmOnly().num_waypoints);
  // Without geometric seeds the problem fails from the line
  // (GeometricSeedSolvesWhatTrajoptCannot); warm-started from a solution it
  // is solved by trajopt's own first seed.
  RobotMotionItem warm = item;
  warm.initial_trajectory = seeded.waypoints;
  RobotMotionOptions mo;
  mo.geometric_seeds = false;
  const PlanResult r = PlanOne(*ctx, warm, ArmOnly(), mo);
  ExpectValidMotion(*ctx, &scene, r, item.start, item.goal.joints);
  EXPECT_EQ(r.source, PlanSource::kTrajopt);
  EXPECT_EQ(r.pairs_tried, 1);
}

// Plate problem: joint 1 turned from just short of the left plate to just
// short of the right one (0.01 rad, a few millimetres at the hand).
struct PlateProblem {
  RobotMotionItem item;
  double contact_left = 0.0, contact_right = 0.0;
};
PlateProblem MakePlateProblem(const PlanningContext& ctx) {
  PlateProblem p;
  const Eigen::VectorXd q0 = Retract(*ctx.vkc);
  const int j1 = ctx.vkc->num_base_dofs;
  p.contact_left = ContactAngle(ctx, q0, 1.2);
  p.contact_right = ContactAngle(ctx, q0, -1.2);
  p.item.start = q0;
  p.item.start[j1] = p.contact_left - 0.01;
  p.item.goal.joints = q0;
  p.item.goal.joints[j1] = p.contact_right + 0.01;
  return p;
}

TEST(PlanRobotMotion, ExactCheckerDecidesAtEndpointsTheSpheresReject) {
  const SceneDescription scene = PlateScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  const PlateProblem p = MakePlateProblem(*ctx);
  Data data(vkc.model);
  // Preconditions: the sphere model sees both ends collide (PlanTasks would
  // answer start_in_collision), the exact checker finds them free.
  for (const Eigen::VectorXd* x : {&p.item.start, &p.item.goal.joints}) {
    EXPECT_GT(SpherePenetration(*ctx, *x), ctx->collision_options.tolerance + 0.005);
    ASSERT_TRUE(validate::ValidateState(*ctx->validation, *x, data).valid);
  }
  const PlanResult r = PlanOne(*ctx, p.item, ArmOnly());
  ExpectValidMotion(*ctx, &scene, r, p.item.start, p.item.goal.joints);
  EXPECT_TRUE(r.start_exact_override);
  EXPECT_TRUE(r.goal_exact_override);
  EXPECT_EQ(r.source, PlanSource::kTrajopt) << Describe(r);

  // Ends that really collide are refused, by the exact checker's verdict.
  const int j1 = vkc.num_base_dofs;
  RobotMotionItem bad = p.item;
  bad.start[j1] = p.contact_left + 0.05;
  PlanResult b = PlanOne(*ctx, bad, ArmOnly());
  EXPECT_EQ(b.status, PlanStatus::kStartInCollision) << Describe(b);
  EXPECT_EQ(b.validation.kind, validate::ViolationKind::kWorldCollision);
  bad = p.item;
  bad.goal.joints[j1] = p.contact_right - 0.05;
  b = PlanOne(*ctx, bad, ArmOnly());
  EXPECT_EQ(b.status, PlanStatus::kGoalInCollision) << Describe(b);
  // A start the spheres accept needs no override.
  RobotMotionItem easy = p.item;
  easy.start = Retract(vkc);
  ASSERT_LE(SpherePenetration(*ctx, easy.start), ctx->collision_options.tolerance);
  const PlanResult e = PlanOne(*ctx, easy, ArmOnly());
  ExpectValidMotion(*ctx, &scene, e, easy.start, easy.goal.joints);
  EXPECT_FALSE(e.start_exact_override);
  EXPECT_TRUE(e.goal_exact_override);
}

// FK pose of the TCP at x.
Eigen::Isometry3d TcpPose(const Vkc& vkc, const Eigen::VectorXd& x) {
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  return data.X_WL[vkc.end_effector_link];
}

TEST(PlanRobotMotion, LinkPoseGoalMeetsTheActiveAxesAndLeavesAMaskedOneFree) {
  const SceneDescription scene = PlateScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  const Eigen::VectorXd reachable = Arm(vkc, {0.15, 0.1, 0.0, -2.0, 0.0, 2.1, 0.6});
  Data data(vkc.model);
  ASSERT_TRUE(validate::ValidateState(*ctx->validation, reachable, data).valid);
  // The target: the TCP pose there moved 2 m along its own z (into the
  // floor: unreachable), with that axis free. Only the line through the
  // reachable pose along z, at that orientation, is asked for.
  RobotMotionItem item;
  item.start = Retract(vkc);
  item.goal.kind = RobotMotionGoal::Kind::kLinkPose;
  item.goal.X_WL = TcpPose(vkc, reachable) * Eigen::Translation3d(0.0, 0.0, 2.0);
  item.goal.axis_mask << 1, 1, 0, 1, 1, 1;
  const PlanResult r = PlanOne(*ctx, item, ArmOnly());
  ExpectValidMotion(*ctx, &scene, r, item.start);
  EXPECT_GE(r.num_goals, 1);
  const Eigen::MatrixXd& S = r.timed->samples;
  const Eigen::Isometry3d X = TcpPose(vkc, S.col(S.cols() - 1));
  const Eigen::Vector3d e =
      item.goal.X_WL.linear().transpose() * (X.translation() - item.goal.X_WL.translation());
  EXPECT_LE(std::abs(e.x()), 1e-3 + 1e-9);
  EXPECT_LE(std::abs(e.y()), 1e-3 + 1e-9);
  EXPECT_GT(std::abs(e.z()), 1.0);  // free, and far from the unreachable target
  const double angle = Eigen::AngleAxisd(item.goal.X_WL.linear().transpose() * X.linear()).angle();
  EXPECT_LE(angle, 0.01 + 1e-9);

  // The whole pose (z constrained) cannot be reached.
  item.goal.axis_mask.setOnes();
  const PlanResult full = PlanOne(*ctx, item, ArmOnly());
  EXPECT_EQ(full.status, PlanStatus::kIkFail) << Describe(full);
  // An empty link name is the end effector; another link can be named.
  item.goal.axis_mask << 1, 1, 1, 0, 0, 0;
  item.goal.link = "panda_hand";
  item.goal.X_WL = Eigen::Isometry3d::Identity();
  {
    ForwardKinematics(vkc.model, data, reachable, vkc.X_W_robot_root);
    item.goal.X_WL.translation() = data.X_WL[vkc.model.LinkIndex("panda_hand")].translation();
  }
  const PlanResult hand = PlanOne(*ctx, item, ArmOnly());
  ExpectValidMotion(*ctx, &scene, hand, item.start);
  ForwardKinematics(vkc.model, data, hand.timed->samples.rightCols(1), vkc.X_W_robot_root);
  EXPECT_LE(
      (data.X_WL[vkc.model.LinkIndex("panda_hand")].translation() - item.goal.X_WL.translation())
          .norm(),
      1e-3 + 1e-9);
}

TEST(PlanRobotMotion, FixedBaseHoldsTheBaseWhereTheStartHasIt) {
  const auto ctx = BuildRobotMotionContext(Summit(), nullptr, PinnedSpheres());
  ASSERT_TRUE(ctx.ok()) << ctx.status();
  const Vkc& vkc = *(*ctx)->vkc;
  const Eigen::Vector3d base(0.3, -0.2, 2.8);
  RobotMotionItem item;
  item.start = State(vkc, base, {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785});
  const Eigen::VectorXd near = State(vkc, base, {0.6, 0.2, 0.1, -1.8, 0.2, 2.0, 0.5});
  item.goal.kind = RobotMotionGoal::Kind::kLinkPose;
  item.goal.X_WL = TcpPose(vkc, near);
  PlanOptions o = ArmOnly();
  const PlanResult r = PlanOne(**ctx, item, o);
  ExpectValidMotion(**ctx, nullptr, r, item.start);
  const Eigen::MatrixXd& S = r.timed->samples;
  for (int t = 0; t < S.cols(); ++t) {
    for (int d = 0; d < vkc.num_base_dofs; ++d) ASSERT_EQ(S(d, t), base[d]) << "t " << t;
  }
  const Eigen::Isometry3d X = TcpPose(vkc, S.col(S.cols() - 1));
  EXPECT_LE((X.translation() - item.goal.X_WL.translation()).norm(), 1e-3 + 1e-9);

  // A pose 1.5 m further away: out of the arm's reach from this base, in
  // reach once the base may move.
  item.goal.X_WL.translation() += Eigen::Vector3d(1.5, 0.5, 0.0);
  const PlanResult held = PlanOne(**ctx, item, o);
  EXPECT_EQ(held.status, PlanStatus::kIkFail) << Describe(held);
  o.fixed_base = false;
  const PlanResult mobile = PlanOne(**ctx, item, o);
  ExpectValidMotion(**ctx, nullptr, mobile, item.start);
  const Eigen::VectorXd last = mobile.timed->samples.rightCols(1);
  EXPECT_GT((last.head(2) - base.head(2)).norm(), 0.5);
  EXPECT_LE((TcpPose(vkc, last).translation() - item.goal.X_WL.translation()).norm(), 1e-3 + 1e-9);
  // Joint goals with fixed_base must keep the base.
  RobotMotionItem joints;
  joints.start = item.start;
  joints.goal.joints = near;
  joints.goal.joints[0] += 0.1;
  EXPECT_EQ(PlanOne(**ctx, joints, ArmOnly()).status, PlanStatus::kInvalidInput);
}

TEST(PlanRobotMotion, DeterministicForAnyThreadCountAndStreamIndex) {
  const SceneDescription scene = PlateScene();
  const ContextPtr& ctx = SummitContext(scene);
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  std::vector<RobotMotionItem> items(3);
  items[0] = MakePlateProblem(*ctx).item;
  items[1].start = Retract(vkc);
  items[1].goal.kind = RobotMotionGoal::Kind::kLinkPose;
  items[1].goal.X_WL = TcpPose(vkc, Arm(vkc, {0.15, 0.1, 0.0, -2.0, 0.0, 2.1, 0.6}));
  items[2] = items[1];
  items[2].goal.X_WL.translation().z() -= 0.1;
  PlanOptions o = ArmOnly();
  ASSERT_OK_AND_ASSIGN(const std::vector<PlanResult> one, PlanRobotMotion(*ctx, items, o));
  o.num_threads = 3;
  ASSERT_OK_AND_ASSIGN(const std::vector<PlanResult> three, PlanRobotMotion(*ctx, items, o));
  ASSERT_EQ(one.size(), 3u);
  for (size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(one[k].status, PlanStatus::kSuccess) << k << ": " << Describe(one[k]);
    EXPECT_EQ(one[k].waypoints, three[k].waypoints) << k;
    EXPECT_EQ(one[k].timed->samples, three[k].timed->samples) << k;
  }
  // Item 2 alone, with its stream index, plans as it did at position 2.
  RobotMotionItem alone = items[2];
  alone.stream_index = 2;
  o.num_threads = 1;
  const PlanResult r = PlanOne(*ctx, alone, o);
  EXPECT_EQ(r.timed->samples, one[2].timed->samples);
}

TEST(PlanRobotMotion, RejectsInvalidInputsAndOptions) {
  const ContextPtr& ctx = SummitContext(PlateScene());
  ASSERT_NE(ctx, nullptr);
  const Vkc& vkc = *ctx->vkc;
  const int n = vkc.num_dofs();
  const RobotMotionItem good = MakePlateProblem(*ctx).item;
  auto status_of = [&](const RobotMotionItem& item) {
    return PlanOne(*ctx, item, ArmOnly()).status;
  };
  RobotMotionItem b = good;
  b.start = Eigen::VectorXd::Zero(n - 1);
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.start[vkc.num_base_dofs + 3] = 0.5;  // panda_joint4 ≤ −0.0698
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.goal.joints[vkc.num_base_dofs] = std::nan("");
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.goal.joints = Eigen::VectorXd::Zero(n + 1);
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.initial_trajectory = Eigen::MatrixXd::Zero(n, 5);
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.initial_trajectory = Eigen::MatrixXd::Zero(n, ArmOnly().num_waypoints);
  b.initial_trajectory(0, 3) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b = good;
  b.goal.kind = RobotMotionGoal::Kind::kLinkPose;
  b.goal.link = "no_such_link";
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.link = kFreeHandDummyLink;
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.link = "";
  b.goal.axis_mask << 1, 1, 1, 1, 0, 0;  // one rotation axis
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.axis_mask << 1, 1, 0.5, 1, 1, 1;
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.axis_mask.setZero();
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.axis_mask.setOnes();
  b.goal.X_WL.translation().x() = std::nan("");
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);
  b.goal.X_WL = Eigen::Isometry3d::Identity();
  b.goal.X_WL.linear() *= 2.0;
  EXPECT_EQ(status_of(b), PlanStatus::kInvalidInput);

  // Options and contexts: errors of the call.
  RobotMotionOptions mo;
  mo.ramp_waypoints = 0;
  EXPECT_FALSE(PlanRobotMotion(*ctx, {&good, 1}, ArmOnly(), mo).ok());
  mo = {};
  mo.geometric_time_budget_s = 0.0;
  EXPECT_FALSE(PlanRobotMotion(*ctx, {&good, 1}, ArmOnly(), mo).ok());
  mo = {};
  mo.max_spline_repairs = -1;
  EXPECT_FALSE(PlanRobotMotion(*ctx, {&good, 1}, ArmOnly(), mo).ok());
  PlanOptions o = ArmOnly();
  o.num_waypoints = 2;
  EXPECT_FALSE(PlanRobotMotion(*ctx, {&good, 1}, o).ok());
  PlanningContext not_motion = *ctx;
  not_motion.vkc = nullptr;
  EXPECT_FALSE(PlanRobotMotion(not_motion, {&good, 1}, ArmOnly()).ok());

  // A spent budget times the item out; a cancelled call cancels it.
  PlanOptions tiny = ArmOnly();
  tiny.time_budget_s = 1e-9;
  EXPECT_EQ(PlanOne(*ctx, good, tiny).status, PlanStatus::kTimedOut);
  std::atomic<bool> cancel{true};
  StopCondition stop;
  stop.flag = &cancel;
  ASSERT_OK_AND_ASSIGN(const std::vector<PlanResult> c,
                       PlanRobotMotion(*ctx, {&good, 1}, ArmOnly(), {}, stop));
  EXPECT_EQ(c[0].status, PlanStatus::kCancelled) << Describe(c[0]);
}

// ---------------------------------------------------------------------------
// The shared cuRobo Franka with its own spheres, among table clutter.

struct FrankaSetup {
  RobotDescription robot;
  SceneDescription scene;
  ContextPtr context;
};

absl::StatusOr<FrankaSetup> MakeFranka() {
  FrankaSetup s;
  const std::string dir = testing::SharedAsset("franka_panda_curobo");
  RobotConfig cfg;
  cfg.source = "robot_motion_test";
  cfg.urdf = dir + "/franka_panda.urdf";
  cfg.urdf_options.load_visuals = false;
  cfg.end_effector_link = "panda_hand";
  cfg.curobo_yaml = dir + "/franka_curobo_v2.yml";
  cfg.curobo_lock_joints = true;
  AUTOMOMA_ASSIGN_OR_RETURN(s.robot, AssembleRobot(cfg));
  // The robot on a pedestal at the origin, a table in front with boxes on
  // it, a shelf board above, a side wall (bench_plan_franka's table, boxes
  // only).
  s.scene = Scene("franka_table", {Box("pedestal", {0.3, 0.3, 0.39}, {0.0, 0.0, -0.205}),
                                   Box("table_top", {0.7, 1.2, 0.04}, {0.7, 0.0, 0.18}),
                                   Box("box_tall", {0.1, 0.1, 0.25}, {0.5, 0.2, 0.325}),
                                   Box("box_flat", {0.15, 0.1, 0.12}, {0.6, -0.25, 0.26}),
                                   Box("box_wide", {0.2, 0.2, 0.1}, {0.85, -0.05, 0.25}),
                                   Box("shelf_board", {0.45, 0.8, 0.02}, {0.75, 0.0, 0.75}),
                                   Box("side_wall", {0.6, 0.02, 0.9}, {0.7, -0.62, 0.65})});
  s.scene.elements[0].X_WE.translation().z() = -0.425;  // the floor under the pedestal
  PlanningContextOptions o;
  AUTOMOMA_ASSIGN_OR_RETURN(collision::SphereConfig spheres,
                            collision::ReadCuroboSphereConfig(cfg.curobo_yaml));
  o.sphere_config = std::make_shared<const collision::SphereConfig>(std::move(spheres));
  o.spheres.skip_unknown_config_links = true;  // cuRobo's attached_object
  AUTOMOMA_ASSIGN_OR_RETURN(s.context, BuildRobotMotionContext(s.robot, &s.scene, o));
  return s;
}

// Problems: configurations uniform in the limits, kept when exactly free;
// a pair is kept when its straight segment collides. Fixed seed.
std::vector<RobotMotionItem> FrankaProblems(const PlanningContext& ctx, int count) {
  const Model& m = ctx.vkc->model;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Data data(m);
  auto free_config = [&] {
    for (;;) {
      Eigen::VectorXd q(m.num_dofs);
      for (int d = 0; d < m.num_dofs; ++d) q[d] = m.lower[d] + (m.upper[d] - m.lower[d]) * u(rng);
      if (validate::ValidateState(*ctx.validation, q, data).valid) return q;
    }
  };
  std::vector<RobotMotionItem> out;
  while (static_cast<int>(out.size()) < count) {
    RobotMotionItem item;
    item.start = free_config();
    item.goal.joints = free_config();
    if (!validate::ValidateSegment(*ctx.validation, item.start, item.goal.joints, data).valid)
      out.push_back(std::move(item));
  }
  return out;
}

TEST(PlanRobotMotion, FrankaJointGoalsAmongTableClutter) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const FrankaSetup s, MakeFranka());
  const PlanningContext& ctx = *s.context;
  ASSERT_EQ(ctx.vkc->num_base_dofs, 0);
  // More problems for a timing table: AUTOMOMA_ROBOT_MOTION_PROBLEMS=N.
  const char* env = std::getenv("AUTOMOMA_ROBOT_MOTION_PROBLEMS");
  const int count = env != nullptr ? std::max(1, std::atoi(env)) : 6;
  const std::vector<RobotMotionItem> items = FrankaProblems(ctx, count);
  PlanOptions o;
  o.random_seed = 5;
  o.validation = validate::ValidationOptions::Strict();
  std::vector<double> ms, trajopt_ms, validate_ms;
  int succeeded = 0;
  std::map<std::string, int> sources;
  for (const RobotMotionItem& item : items) {
    const PlanResult r = PlanOne(ctx, item, o);
    ms.push_back(1e3 * r.timings.total_s);
    trajopt_ms.push_back(1e3 * r.timings.trajopt_s);
    validate_ms.push_back(1e3 * r.timings.validate_s);
    ++sources[r.status == PlanStatus::kSuccess ? std::string(PlanSourceName(r.source))
                                               : std::string(PlanStatusName(r.status))];
    if (r.status != PlanStatus::kSuccess) {
      ADD_FAILURE() << Describe(r);
      continue;
    }
    ++succeeded;
    ExpectValidMotion(ctx, &s.scene, r, item.start, item.goal.joints);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::sort(ms.begin(), ms.end());
  std::cout << absl::StrFormat(
      "[franka table] %d/%d valid, plan time median %.1f ms, p95 %.1f ms, max %.1f ms "
      "(medians: trajopt %.1f ms, validation %.1f ms);",
      succeeded, count, ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)],
      ms.back(), median(trajopt_ms), median(validate_ms));
  for (const auto& [k, v] : sources) std::cout << " " << k << " " << v;
  std::cout << "\n";
}

}  // namespace
}  // namespace automoma::tasks
