// Collision residual terms (engine/tasks/collision_terms.h) on the project's
// summit_franka + wall_cabinet VKC. References: central finite differences
// of each term's own residuals (Jacobians), sphere_cost.h's independent
// scalar costs (½‖r‖² = W² Σ h), MinSphereClearance (clearance after the
// solve) and FCL on the real meshes (ExactChecker::CheckWorld).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <set>
#include <random>

#include "engine/collision/exact_checker.h"
#include "engine/collision/sphere_cost.h"
#include "engine/tasks/collision_ik.h"
#include "engine/tasks/collision_terms.h"
#include "engine/trajopt/trajopt.h"
#include "tests/common/status_matchers.h"
#include "tests/trajopt/trajopt_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::MakeScenario;
using ::automoma::testing::Scenario;
using collision::SelfCollisionModel;
using collision::SphereModel;

const Scenario& Door() {
  static const Scenario* s = [] {
    auto r = MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 1.0);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.ok() ? new Scenario(*std::move(r)) : nullptr;
  }();
  return *s;
}

struct Models {
  std::shared_ptr<const SphereModel> spheres;
  std::shared_ptr<const SelfCollisionModel> self;
  std::vector<int> world;
};

const Models& DoorModels() {
  static const Models* m = [] {
    const Vkc& vkc = *Door().vkc;
    collision::SphereModelOptions o;
    o.fitter = collision::SphereFitter::kCovering;
    auto spheres = collision::BuildSphereModel(vkc.model, &vkc.tree, nullptr, o);
    EXPECT_TRUE(spheres.ok()) << spheres.status();
    auto* out = new Models;
    out->spheres = std::make_shared<const SphereModel>(*std::move(spheres));
    collision::SelfCollisionOptions so;
    so.always_colliding.num_samples = 200;
    out->self = std::make_shared<const SelfCollisionModel>(
        collision::BuildSelfCollisionModel(vkc.model, *out->spheres, nullptr, {}, so));
    out->world = WorldSphereIndices(vkc, *out->spheres);
    return out;
  }();
  return *m;
}

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

std::shared_ptr<const sdf::Esdf> BoxEsdf(const Eigen::Vector3d& center, double size,
                                         double resolution) {
  sdf::EsdfShape shape;
  shape.geometry.kind = Geometry::Kind::kBox;
  shape.geometry.box_size = Eigen::Vector3d::Constant(size);
  shape.X_WG = At(center);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.4);
  auto esdf = sdf::BuildEsdf({&shape, 1}, center - half, center + half, resolution);
  EXPECT_TRUE(esdf.ok()) << esdf.status();
  return std::make_shared<const sdf::Esdf>(*std::move(esdf));
}

// Evaluates block 0 of `term` at states xs (span of them).
struct BlockEval {
  int rows = 0;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  double violation = 0.0;
};

BlockEval EvalBlock(const trajopt::ResidualTerm& term, const Vkc& vkc,
                    const std::vector<Eigen::VectorXd>& xs, bool jacobian) {
  const int span = term.span();
  std::vector<std::unique_ptr<ChainWorkspace>> kin;
  trajopt::BlockInput in;
  in.vkc = &vkc;
  in.num_waypoints = span;
  in.dt = 0.1;
  in.first = 0;
  in.span = span;
  for (int k = 0; k < span; ++k) {
    kin.push_back(std::make_unique<ChainWorkspace>(vkc));
    ForwardKinematics(vkc.model, kin[k]->data, xs[k], vkc.X_W_robot_root);
    in.x[k] = xs[k].data();
    in.kinematics[k] = kin[k].get();
  }
  const int rows = term.max_rows(vkc);
  BlockEval e;
  e.r = Eigen::VectorXd::Constant(std::max(rows, 1), 123.0);
  e.J = Eigen::MatrixXd::Constant(std::max(rows, 1), span * vkc.num_dofs(), 77.0);
  auto scratch = term.MakeScratch(vkc);
  e.violation = -std::numeric_limits<double>::infinity();
  e.rows = term.Evaluate(in, scratch.get(), e.r, jacobian ? &e.J : nullptr, &e.violation);
  e.r.conservativeResize(e.rows);
  e.J.conservativeResize(e.rows, span * vkc.num_dofs());
  return e;
}

// ∂r/∂x by central differences, compared with the analytic Jacobian.
void CheckJacobian(const trajopt::ResidualTerm& term, const Vkc& vkc,
                   const std::vector<Eigen::VectorXd>& xs, int min_rows) {
  const BlockEval e = EvalBlock(term, vkc, xs, true);
  ASSERT_GE(e.rows, min_rows) << term.name();
  const int n = vkc.num_dofs();
  const double h = 1e-6;
  double worst = 0.0, scale = 0.0;
  int compared = 0;
  for (int k = 0; k < term.span(); ++k) {
    for (int i = 0; i < n; ++i) {
      std::vector<Eigen::VectorXd> plus = xs, minus = xs;
      plus[k][i] += h;
      minus[k][i] -= h;
      const BlockEval ep = EvalBlock(term, vkc, plus, false),
                      em = EvalBlock(term, vkc, minus, false);
      if (ep.rows != e.rows || em.rows != e.rows)
        continue;  // an activation boundary: skip the column
      const Eigen::VectorXd fd = (ep.r - em.r) / (2 * h);
      worst = std::max(worst, (fd - e.J.col(k * n + i)).cwiseAbs().maxCoeff());
      scale = std::max(scale, fd.cwiseAbs().maxCoeff());
      ++compared;
    }
  }
  std::cout << "[ info ] " << term.name() << ": " << e.rows << " active rows, " << compared
            << " columns, max |J − FD| " << worst << " (max |FD| " << scale << ")\n";
  EXPECT_GE(compared, term.span() * n - 2);
  EXPECT_GT(scale, 1e-2);
  EXPECT_LT(worst, 1e-5 * std::max(1.0, scale));
}

TEST(CollisionTerms, WorldSpheresLeaveOutTheFixedBody) {
  const Vkc& vkc = *Door().vkc;
  const Models& m = DoorModels();
  int fixed_spheres = 0;
  for (int s = 0; s < m.spheres->num_spheres; ++s)
    fixed_spheres += m.spheres->link[s] == vkc.fixed_link;
  EXPECT_GT(fixed_spheres, 0);
  EXPECT_EQ(static_cast<int>(m.world.size()) + fixed_spheres, m.spheres->num_spheres);
  for (const int s : m.world) EXPECT_NE(m.spheres->link[s], vkc.fixed_link);
}

// A box next to an arm sphere at the start; world and swept Jacobians vs FD,
// and ½‖r‖² vs the scalar cost of sphere_cost.h.
TEST(CollisionTerms, WorldAndSweptJacobiansMatchFiniteDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const Models& m = DoorModels();
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, s.start, vkc.X_W_robot_root);
  std::vector<double> c(3 * m.spheres->num_spheres);
  collision::ComputeSphereCenters(*m.spheres, data, c.data());
  const int elbow = vkc.model.LinkIndex("panda_link4");
  ASSERT_GE(elbow, 0);
  int target = -1;
  for (const int k : m.world) {
    if (m.spheres->link[k] == elbow) target = k;
  }
  ASSERT_GE(target, 0);
  const Eigen::Vector3d center(c[3 * target], c[3 * target + 1], c[3 * target + 2]);
  const auto esdf = BoxEsdf(center + Eigen::Vector3d(0.0, 0.0, 0.09), 0.08, 0.01);
  CollisionTermOptions o;
  o.weight = 3.0;
  const WorldCollisionTerm world(m.spheres, esdf, m.world, o);
  CheckJacobian(world, vkc, {s.start}, 2);
  // ½‖r‖² = W² C_world over the world spheres (all of them here: the box is
  // far from the cabinet body).
  const BlockEval e = EvalBlock(world, vkc, {s.start}, false);
  collision::SphereWorkspace ws(vkc.model, *m.spheres);
  collision::SphereCostOptions co;
  co.activation_distance = o.activation_distance;
  const double C = collision::SphereEsdfCost(vkc.model, *m.spheres, esdf->view(), co, s.start, ws);
  EXPECT_NEAR(0.5 * e.r.squaredNorm(), o.weight * o.weight * C, 1e-9 * std::max(1.0, C));
  EXPECT_GT(C, 0.0);
  // Violation = deepest penetration of an un-inflated sphere.
  EXPECT_NEAR(e.violation, -collision::MinSphereClearance(*m.spheres, esdf->view(), ws), 1e-12);

  // Swept: the second waypoint moves the arm through the box region.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.05);
  Eigen::VectorXd x1 = s.start;
  for (int i = 3; i < 10; ++i) x1[i] += g(rng);
  const SweptCollisionTerm swept(m.spheres, esdf, m.world, o);
  CheckJacobian(swept, vkc, {s.start, x1}, 2);
  // ½‖r‖² = W² C_swept (sphere_cost.h's swept cost, same sample count).
  const BlockEval es = EvalBlock(swept, vkc, {s.start, x1}, false);
  collision::SphereWorkspace ws1(vkc.model, *m.spheres);
  co.swept_samples = o.swept_samples;
  Eigen::VectorXd g0(vkc.num_dofs()), g1(vkc.num_dofs());
  const double Cs = collision::SweptSphereEsdfCost(vkc.model, *m.spheres, esdf->view(), co, s.start,
                                                   x1, ws, ws1, g0, g1);
  EXPECT_NEAR(0.5 * es.r.squaredNorm(), o.weight * o.weight * Cs, 1e-9 * std::max(1.0, Cs));
}

// The floor half-space term with the plane raised to the elbow: Jacobian vs
// central differences, residuals vs the header's hinge written out here
// (h(d) = d²/(2η) on (0, η], d − η/2 beyond), no base sphere in its set.
TEST(CollisionTerms, FloorJacobianMatchesFiniteDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const Models& m = DoorModels();
  const std::vector<int> floor = FloorSphereIndices(vkc, *m.spheres, m.world);
  const std::set<std::string> resting = {"base_link", "front_left_wheel_link",
                                         "rear_right_wheel_link", "panda_link0"};
  int base_spheres = 0;
  for (const int k : m.world)
    base_spheres += resting.contains(vkc.model.link_names[m.spheres->link[k]]);
  EXPECT_GT(base_spheres, 0);
  for (const int k : floor) {
    EXPECT_FALSE(resting.contains(vkc.model.link_names[m.spheres->link[k]]))
        << vkc.model.link_names[m.spheres->link[k]];
  }
  EXPECT_LT(floor.size(), m.world.size());
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, s.start, vkc.X_W_robot_root);
  std::vector<double> c(3 * m.spheres->num_spheres);
  collision::ComputeSphereCenters(*m.spheres, data, c.data());
  const int elbow = vkc.model.LinkIndex("panda_link4");
  int target = -1;
  for (const int k : floor) {
    if (m.spheres->link[k] == elbow) target = k;
  }
  ASSERT_GE(target, 0);
  const double z_f = c[3 * target + 2];
  CollisionTermOptions o;
  o.weight = 3.0;
  const FloorCollisionTerm term(m.spheres, z_f, floor, o);
  CheckJacobian(term, vkc, {s.start}, 3);
  const BlockEval e = EvalBlock(term, vkc, {s.start}, false);
  const double eta = o.activation_distance;
  double cost = 0.0, worst = -std::numeric_limits<double>::infinity();
  int active = 0;
  for (const int k : floor) {
    const double r = m.spheres->radius[k], height = c[3 * k + 2] - z_f;
    const double d = r + eta - height;
    worst = std::max(worst, r - height);
    if (d <= 0) continue;
    ++active;
    cost += d <= eta ? d * d / (2 * eta) : d - eta / 2;
  }
  EXPECT_EQ(e.rows, active);
  EXPECT_NEAR(0.5 * e.r.squaredNorm(), o.weight * o.weight * cost, 1e-9 * std::max(1.0, cost));
  EXPECT_NEAR(e.violation, worst, 1e-12);
  EXPECT_GT(e.violation, 0.0);
  // A floor far below: no rows, violation = −(lowest clearance).
  const FloorCollisionTerm low(m.spheres, -5.0, floor, o);
  EXPECT_EQ(EvalBlock(low, vkc, {s.start}, false).rows, 0);
}

// IK's floor cost: the same ½‖r‖² as the trajopt term when its rows hold
// every active sphere, and with the overflow folded into the last row; its
// Jacobian vs central differences of its own residuals.
TEST(CollisionTerms, IkFloorCostMatchesTheTermAndFiniteDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const Models& m = DoorModels();
  const std::vector<int> floor = FloorSphereIndices(vkc, *m.spheres, m.world);
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, s.start, vkc.X_W_robot_root);
  std::vector<double> c(3 * m.spheres->num_spheres);
  collision::ComputeSphereCenters(*m.spheres, data, c.data());
  const int elbow = vkc.model.LinkIndex("panda_link4");
  double z_f = 0.0;
  for (const int k : floor) {
    if (m.spheres->link[k] == elbow) z_f = c[3 * k + 2];
  }
  CollisionTermOptions o;
  o.weight = 3.0;
  const FloorCollisionTerm term(m.spheres, z_f, floor, o);
  const BlockEval e = EvalBlock(term, vkc, {s.start}, false);
  ASSERT_GT(e.rows, 4);
  const int n = vkc.num_dofs();
  for (const int rows : {static_cast<int>(floor.size()), 4}) {
    const IkFloorCollisionCost cost(m.spheres, z_f, floor, o, rows);
    auto ws = cost.NewWorkspace(vkc.model);
    auto eval = [&](const Eigen::VectorXd& x, Eigen::MatrixXd* J) {
      Data d(vkc.model);
      ForwardKinematics(vkc.model, d, x, vkc.X_W_robot_root);
      Eigen::VectorXd r(cost.num_residuals(vkc.model));
      Eigen::MatrixXd Jm(r.size(), n);
      Eigen::Ref<Eigen::VectorXd> rr(r);
      Eigen::Ref<Eigen::MatrixXd> Jr(Jm);
      cost.Evaluate(vkc.model, d, x, ws.get(), rr, J != nullptr ? &Jr : nullptr);
      if (J != nullptr) *J = Jm;
      return r;
    };
    Eigen::MatrixXd J;
    const Eigen::VectorXd r = eval(s.start, &J);
    EXPECT_NEAR(0.5 * r.squaredNorm(), 0.5 * e.r.squaredNorm(), 1e-9) << rows << " rows";
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd p = s.start, q = s.start;
      p[i] += 1e-6;
      q[i] -= 1e-6;
      const Eigen::VectorXd fd = (eval(p, nullptr) - eval(q, nullptr)) / 2e-6;
      worst = std::max(worst, (fd - J.col(i)).cwiseAbs().maxCoeff());
      scale = std::max(scale, fd.cwiseAbs().maxCoeff());
    }
    std::cout << "[ info ] IK floor cost, " << rows << " rows: max |J − FD| " << worst
              << " (max |FD| " << scale << ")\n";
    EXPECT_GT(scale, 1e-2);
    EXPECT_LT(worst, 1e-5 * std::max(1.0, scale));
  }
}

TEST(CollisionTerms, SelfJacobianMatchesFiniteDifferences) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const Models& m = DoorModels();
  ASSERT_GT(m.self->num_pairs(), 0);
  CollisionTermOptions o;
  o.weight = 2.0;
  const SelfCollisionTerm self(m.spheres, m.self, o);
  // Random arm configurations until several pairs are active.
  std::mt19937 rng(11);
  Eigen::VectorXd x = s.start;
  int found = 0;
  for (int attempt = 0; attempt < 500 && found == 0; ++attempt) {
    x = s.start;
    for (int i = 3; i < 10; ++i) {
      std::uniform_real_distribution<double> u(vkc.model.lower[i], vkc.model.upper[i]);
      x[i] = u(rng);
    }
    if (EvalBlock(self, vkc, {x}, false).rows >= 3) found = 1;
  }
  ASSERT_TRUE(found);
  CheckJacobian(self, vkc, {x}, 3);
  // ½‖r‖² = W² C_self and violation = MaxSelfPenetration.
  const BlockEval e = EvalBlock(self, vkc, {x}, false);
  collision::SphereWorkspace ws(vkc.model, *m.spheres);
  collision::SphereCostOptions co;
  co.activation_distance = o.activation_distance;
  Eigen::VectorXd grad(vkc.num_dofs());
  const double C = collision::SelfCollisionCost(vkc.model, *m.spheres, *m.self, co, x, ws, grad);
  EXPECT_NEAR(0.5 * e.r.squaredNorm(), o.weight * o.weight * C, 1e-9 * std::max(1.0, C));
  EXPECT_NEAR(e.violation, collision::MaxSelfPenetration(*m.spheres, *m.self, ws), 1e-12);
}

// The straight-line trajectory of the door task runs an arm sphere through
// a box; the world + swept terms give it a positive cost, and LM finds a
// trajectory whose spheres clear the box (and FCL agrees on the meshes).
TEST(CollisionTerms, LmRemovesAnObstacleCrossing) {
  const Scenario& s = Door();
  const Vkc& vkc = *s.vkc;
  const Models& m = DoorModels();
  trajopt::TrajoptOptions o;
  ASSERT_OK_AND_ASSIGN(const VkcDofVectors v, MakeVkcDofVectors(vkc, s.robot));
  trajopt::SetDofVectors(v, o);
  o.num_seeds = 2;
  const int T = o.num_waypoints;
  Eigen::MatrixXd X(vkc.num_dofs(), T);
  for (int t = 0; t < T; ++t)
    X.col(t) = s.start + (s.goal - s.start) * (static_cast<double>(t) / (T - 1));
  // A box next to an arm sphere at the middle waypoint, clear (by 3 cm,
  // bounding-sphere test) of every world sphere at the fixed start and goal.
  Data data(vkc.model);
  auto centers = [&](const Eigen::VectorXd& x) {
    std::vector<double> c(3 * m.spheres->num_spheres);
    ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
    collision::ComputeSphereCenters(*m.spheres, data, c.data());
    return c;
  };
  const auto c0 = centers(X.col(0)), cm = centers(X.col(T / 2)), c1 = centers(X.col(T - 1));
  const double box = 0.06;
  auto end_clearance = [&](const Eigen::Vector3d& b) {
    double clear = std::numeric_limits<double>::infinity();
    for (const int k : m.world) {
      for (const auto* c : {&c0, &c1}) {
        const Eigen::Vector3d p(c->data() + 3 * k);
        clear = std::min(clear, (p - b).norm() - m.spheres->radius[k] - box * std::sqrt(3.0) / 2);
      }
    }
    return clear;
  };
  Eigen::Vector3d box_center;
  double best_clear = 0.03;
  bool found = false;
  for (const int k : m.world) {
    if (m.spheres->link_names[m.spheres->link[k]].rfind("panda_link", 0) != 0) continue;
    // Off the sphere's centre (a centred box gives a zero ESDF gradient there).
    const Eigen::Vector3d b = Eigen::Vector3d(cm.data() + 3 * k) + Eigen::Vector3d(0.0, 0.0, 0.03);
    const double clear = end_clearance(b);
    if (clear > best_clear) best_clear = clear, box_center = b, found = true;
  }
  ASSERT_TRUE(found) << "no arm sphere position at mid-trajectory is clear of the ends";
  const auto esdf = BoxEsdf(box_center, box, 0.01);
  CollisionTermOptions co;
  std::vector<std::shared_ptr<const trajopt::ResidualTerm>> terms = {
      std::make_shared<WorldCollisionTerm>(m.spheres, esdf, m.world, co),
      std::make_shared<SweptCollisionTerm>(m.spheres, esdf, m.world, co)};
  ASSERT_OK_AND_ASSIGN(const trajopt::TrajectoryEvaluation before,
                       trajopt::EvaluateTrajectory(vkc, X, o, terms));
  double world_before = 0.0;
  for (const auto& t : before.terms) {
    if (t.name == "world_collision") {
      world_before = t.cost;
      EXPECT_GT(t.violation, 0.0);
    }
  }
  EXPECT_GT(world_before, 0.0);

  trajopt::TrajoptProblem p = trajopt::TrajoptProblem::ToConfiguration(s.start, s.goal);
  p.terms = terms;
  p.initial_trajectory = X;
  ASSERT_OK_AND_ASSIGN(const auto results, trajopt::OptimizeTrajectories(vkc, {&p, 1}, o));
  const trajopt::TrajoptResult& r = results[0];
  std::cout << "[ info ] obstacle: " << trajopt::TrajoptOutcomeName(r.outcome) << " iters "
            << r.iterations << ", world cost before " << world_before << "\n";
  if (r.outcome != trajopt::TrajoptOutcome::kSuccess) {
    for (int t = 0; t < T; ++t) {
      const BlockEval e0 = EvalBlock(*terms[0], vkc, {X.col(t)}, false);
      const BlockEval e1 = EvalBlock(*terms[0], vkc, {r.waypoints.col(t)}, false);
      std::cout << "  t " << t << " before " << e0.violation << " after " << e1.violation << "\n";
    }
  }
  ASSERT_EQ(r.outcome, trajopt::TrajoptOutcome::kSuccess) << r.message;
  for (const auto& t : r.evaluation.terms) {
    if (t.name == "world_collision" || t.name == "swept_collision") {
      EXPECT_LE(t.violation, 0.0) << t.name;
    }
  }
  // Independent: sphere clearance by sphere_cost.h and FCL on the meshes.
  collision::SphereWorkspace ws(vkc.model, *m.spheres);
  collision::CollisionWorld world;
  world.AddBox("box", Eigen::Vector3d::Constant(box), At(box_center));
  collision::ExactCheckerOptions eo;
  eo.exclude_links = {vkc.model.link_names[vkc.fixed_link]};
  eo.check_self = false;
  ASSERT_OK_AND_ASSIGN(const collision::ExactChecker checker,
                       collision::ExactChecker::Create(vkc.tree, vkc.model, world, nullptr, eo));
  for (int t = 0; t < T; ++t) {
    collision::UpdateSpheres(vkc.model, *m.spheres, r.waypoints.col(t), ws);
    int worst = -1;
    const double clearance = collision::MinSphereClearance(*m.spheres, esdf->view(), ws, &worst);
    if (std::find(m.world.begin(), m.world.end(), worst) != m.world.end()) {
      EXPECT_GE(clearance, 0.0) << "waypoint " << t;
    }
    EXPECT_FALSE(checker.CheckWorld(r.waypoints.col(t), data).in_collision) << "waypoint " << t;
  }
}

}  // namespace
}  // namespace automoma::tasks
