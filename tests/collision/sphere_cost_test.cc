// Sphere collision costs: the smooth hinge, world (ESDF), swept and
// self-collision costs and their configuration gradients against central
// finite differences and against explicit PointJacobian products; the
// residual form (½‖ρ‖² = C, Jᵀρ = ∇C, J against differences); the swept
// cost sees a wall between two clear waypoints; the hot path allocates
// nothing.

#include "engine/collision/sphere_cost.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>

#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/robot.h"
#include "engine/sdf/esdf.h"
#include "tests/collision/collision_test_util.h"
#include "tests/common/malloc_counter.h"  // this binary counts malloc calls (AllocationFree)
#include "tests/common/status_matchers.h"

namespace automoma::collision {
namespace {

using testing::RandomConfiguration;
using testing::Translation;

TEST(SmoothHinge, ValuesSlopesAndContinuity) {
  const double eta = 0.05;
  double s = 1.0;
  EXPECT_EQ(SmoothHinge(-0.1, eta, &s), 0.0);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(SmoothHinge(0.0, eta, &s), 0.0);
  EXPECT_DOUBLE_EQ(SmoothHinge(0.02, eta, &s), 0.02 * 0.02 / (2 * eta));
  EXPECT_DOUBLE_EQ(s, 0.02 / eta);
  EXPECT_DOUBLE_EQ(SmoothHinge(0.3, eta, &s), 0.3 - eta / 2);
  EXPECT_EQ(s, 1.0);
  // C¹ at η.
  double s_lo, s_hi;
  const double lo = SmoothHinge(eta - 1e-9, eta, &s_lo), hi = SmoothHinge(eta + 1e-9, eta, &s_hi);
  EXPECT_NEAR(lo, hi, 1e-8);
  EXPECT_NEAR(s_lo, s_hi, 1e-6);
  // Slope against differences.
  for (double d : {0.001, 0.01, 0.049, 0.051, 0.2}) {
    SmoothHinge(d, eta, &s);
    const double fd =
        (SmoothHinge(d + 1e-7, eta, nullptr) - SmoothHinge(d - 1e-7, eta, nullptr)) / 2e-7;
    EXPECT_NEAR(s, fd, 1e-6) << d;
  }
  // η = 0: plain max(d, 0).
  EXPECT_DOUBLE_EQ(SmoothHinge(0.3, 0.0, &s), 0.3);
  // Residual: ρ²/2 = h, ∂ρ/∂d consistent.
  for (double d : {0.001, 0.03, 0.05, 0.2}) {
    double dr = 0;
    const double rho = HingeResidual(d, eta, &dr);
    EXPECT_NEAR(0.5 * rho * rho, SmoothHinge(d, eta, nullptr), 1e-15);
    double drp, drm;
    const double fd =
        (HingeResidual(d + 1e-8, eta, &drp) - HingeResidual(d - 1e-8, eta, &drm)) / 2e-8;
    EXPECT_NEAR(dr, fd, 1e-5) << d;
  }
}

// summit_franka with covering spheres in the cluttered scene.
class SphereCostTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto robot = LoadRobotConfig(testing::SummitFrankaYaml());
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = std::make_unique<RobotDescription>(*std::move(robot));
    auto spheres = BuildSphereModel(robot_->model, &robot_->tree, nullptr, testing::Covering());
    ASSERT_TRUE(spheres.ok()) << spheres.status();
    spheres_ = std::make_unique<SphereModel>(*std::move(spheres));
    self_ = std::make_unique<SelfCollisionModel>(
        BuildSelfCollisionModel(robot_->model, *spheres_, nullptr, {}, testing::WithSamples(200)));
    const std::vector<sdf::EsdfShape> shapes = testing::ClutteredWorld().ToEsdfShapes();
    auto esdf = sdf::BuildEsdf(shapes, Eigen::Vector3d(-2.5, -2.5, -0.3),
                               Eigen::Vector3d(2.5, 2.5, 2.3), 0.03);
    ASSERT_TRUE(esdf.ok()) << esdf.status();
    esdf_ = std::make_unique<sdf::Esdf>(*std::move(esdf));
  }
  static void TearDownTestSuite() {
    robot_.reset();
    spheres_.reset();
    self_.reset();
    esdf_.reset();
  }
  const Model& model() const { return robot_->model; }

  // A configuration near the clutter: base in the room, arm random.
  Eigen::VectorXd Sample(std::mt19937_64& rng) const {
    Eigen::VectorXd q = RandomConfiguration(model(), rng, -1.3, 1.3);
    return q;
  }

  static std::unique_ptr<RobotDescription> robot_;
  static std::unique_ptr<SphereModel> spheres_;
  static std::unique_ptr<SelfCollisionModel> self_;
  static std::unique_ptr<sdf::Esdf> esdf_;
};
std::unique_ptr<RobotDescription> SphereCostTest::robot_;
std::unique_ptr<SphereModel> SphereCostTest::spheres_;
std::unique_ptr<SelfCollisionModel> SphereCostTest::self_;
std::unique_ptr<sdf::Esdf> SphereCostTest::esdf_;

// Max over DoFs of |g − fd| / (1 + |g|∞), fd by central differences of f.
template <typename F>
double GradientError(const Eigen::VectorXd& q, const Eigen::VectorXd& g, const F& f,
                     double h = 1e-6) {
  double err = 0.0;
  const double scale = 1.0 + g.cwiseAbs().maxCoeff();
  for (int d = 0; d < q.size(); ++d) {
    Eigen::VectorXd qp = q, qm = q;
    qp[d] += h;
    qm[d] -= h;
    err = std::max(err, std::abs((f(qp) - f(qm)) / (2 * h) - g[d]) / scale);
  }
  return err;
}

TEST_F(SphereCostTest, WorldGradientMatchesFiniteDifferencesAndJacobians) {
  const SphereCostOptions options{.activation_distance = 0.05};
  const sdf::EsdfView view = esdf_->view();
  SphereWorkspace ws(model(), *spheres_), ws_fd(model(), *spheres_);
  std::mt19937_64 rng(21);
  const int n = model().num_dofs;
  Eigen::VectorXd grad(n), grad_j(n);
  int tested = 0;
  std::vector<double> errors;
  for (int trial = 0; trial < 400 && tested < 40; ++trial) {
    const Eigen::VectorXd q = Sample(rng);
    const double cost = SphereEsdfCost(model(), *spheres_, view, options, q, ws, grad);
    if (cost <= 1e-4) continue;
    ++tested;
    // The subtree accumulation equals Σ J_sᵀ ∂h/∂c_s with explicit Jacobians.
    ComputeSphereJacobians(model(), *spheres_, ws.data, ws.centers_W.data(), ws.jacobians.data());
    grad_j.setZero();
    for (int s = 0; s < spheres_->num_spheres; ++s) {
      grad_j +=
          Eigen::Map<const Eigen::Matrix3Xd>(ws.jacobians.data() + 3 * n * s, 3, n).transpose() *
          Eigen::Map<const Eigen::Vector3d>(ws.dcost_dc.data() + 3 * s);
    }
    EXPECT_LT((grad - grad_j).cwiseAbs().maxCoeff(), 1e-10 * (1 + grad.cwiseAbs().maxCoeff()));
    // Central differences (the ESDF gradient may jump slightly across voxel
    // faces; the max tolerance leaves room for a rare crossing).
    errors.push_back(GradientError(q, grad, [&](const Eigen::VectorXd& x) {
      return SphereEsdfCost(model(), *spheres_, view, options, x, ws_fd);
    }));
  }
  ASSERT_GE(tested, 20);
  std::sort(errors.begin(), errors.end());
  std::printf(
      "[   INFO   ] world gradient vs FD: median rel. error %.2e, max %.2e over %d "
      "configurations\n",
      errors[errors.size() / 2], errors.back(), tested);
  EXPECT_LT(errors[errors.size() / 2], 1e-7);
  EXPECT_LT(errors.back(), 1e-4);
}

// A smooth synthetic field φ(p) = n·p + c0 sampled at voxel centres: the
// trilinear interpolant is exactly linear, so the cost is C¹ in q and the
// differences must agree tightly.
struct LinearField {
  std::vector<float> data;
  sdf::EsdfView view;
  LinearField(const Eigen::Vector3d& normal, double c0) {
    view.origin[0] = view.origin[1] = -3.0;
    view.origin[2] = -1.0;
    view.resolution = 0.25;
    view.dims[0] = view.dims[1] = 24;
    view.dims[2] = 16;
    data.resize(24 * 24 * 16);
    for (int k = 0; k < 16; ++k) {
      for (int j = 0; j < 24; ++j) {
        for (int i = 0; i < 24; ++i) {
          const Eigen::Vector3d p(view.origin[0] + (i + 0.5) * 0.25,
                                  view.origin[1] + (j + 0.5) * 0.25,
                                  view.origin[2] + (k + 0.5) * 0.25);
          data[i + 24 * (j + 24 * k)] = static_cast<float>(normal.dot(p) + c0);
        }
      }
    }
    view.data = data.data();
  }
};

TEST_F(SphereCostTest, WorldAndSweptGradientsOnASmoothFieldAreTight) {
  // A tilted "floor" at height ~0.7 m that the arm dips into.
  const LinearField field(Eigen::Vector3d(0.1, -0.05, 1.0).normalized(), -0.7);
  const SphereCostOptions options{.activation_distance = 0.05, .swept_samples = 3};
  SphereWorkspace ws0(model(), *spheres_), ws1(model(), *spheres_), a(model(), *spheres_),
      b(model(), *spheres_);
  std::mt19937_64 rng(4);
  const int n = model().num_dofs;
  Eigen::VectorXd g(n), g0(n), g1(n), scratch0(n), scratch1(n);
  int tested = 0;
  for (int trial = 0; trial < 50 && tested < 10; ++trial) {
    const Eigen::VectorXd q0 = Sample(rng);
    const Eigen::VectorXd q1 = q0 + 0.2 * (Sample(rng) - q0);
    const double c = SphereEsdfCost(model(), *spheres_, field.view, options, q0, ws0, g);
    const double cs =
        SweptSphereEsdfCost(model(), *spheres_, field.view, options, q0, q1, ws0, ws1, g0, g1);
    if (c <= 1e-3 || cs <= 1e-3) continue;
    ++tested;
    EXPECT_LT(GradientError(q0, g,
                            [&](const Eigen::VectorXd& x) {
                              return SphereEsdfCost(model(), *spheres_, field.view, options, x, a);
                            }),
              1e-6);
    EXPECT_LT(GradientError(q0, g0,
                            [&](const Eigen::VectorXd& x) {
                              return SweptSphereEsdfCost(model(), *spheres_, field.view, options, x,
                                                         q1, a, b, scratch0, scratch1);
                            }),
              1e-6);
    EXPECT_LT(GradientError(q1, g1,
                            [&](const Eigen::VectorXd& x) {
                              return SweptSphereEsdfCost(model(), *spheres_, field.view, options,
                                                         q0, x, a, b, scratch0, scratch1);
                            }),
              1e-6);
  }
  EXPECT_GE(tested, 5);
}

TEST_F(SphereCostTest, SweptGradientMatchesFiniteDifferencesOnTheEsdf) {
  const SphereCostOptions options{.activation_distance = 0.05, .swept_samples = 4};
  const sdf::EsdfView view = esdf_->view();
  SphereWorkspace ws0(model(), *spheres_), ws1(model(), *spheres_), a(model(), *spheres_),
      b(model(), *spheres_);
  std::mt19937_64 rng(8);
  const int n = model().num_dofs;
  Eigen::VectorXd g0(n), g1(n), s0(n), s1(n);
  std::vector<double> errors;
  for (int trial = 0; trial < 400 && errors.size() < 40; ++trial) {
    const Eigen::VectorXd q0 = Sample(rng);
    const Eigen::VectorXd q1 = q0 + 0.1 * (Sample(rng) - q0);
    if (SweptSphereEsdfCost(model(), *spheres_, view, options, q0, q1, ws0, ws1, g0, g1) <= 1e-4)
      continue;
    errors.push_back(GradientError(q0, g0, [&](const Eigen::VectorXd& x) {
      return SweptSphereEsdfCost(model(), *spheres_, view, options, x, q1, a, b, s0, s1);
    }));
    errors.push_back(GradientError(q1, g1, [&](const Eigen::VectorXd& x) {
      return SweptSphereEsdfCost(model(), *spheres_, view, options, q0, x, a, b, s0, s1);
    }));
  }
  ASSERT_GE(errors.size(), 20u);
  std::sort(errors.begin(), errors.end());
  std::printf("[   INFO   ] swept gradient vs FD: median rel. error %.2e, max %.2e\n",
              errors[errors.size() / 2], errors.back());
  EXPECT_LT(errors[errors.size() / 2], 1e-7);
  EXPECT_LT(errors.back(), 1e-4);
}

TEST_F(SphereCostTest, SelfGradientMatchesFiniteDifferences) {
  const SphereCostOptions options{.activation_distance = 0.02};
  SphereWorkspace ws(model(), *spheres_), a(model(), *spheres_);
  std::mt19937_64 rng(13);
  const int n = model().num_dofs;
  Eigen::VectorXd g(n), scratch(n);
  int tested = 0;
  for (int trial = 0; trial < 2000 && tested < 30; ++trial) {
    const Eigen::VectorXd q = Sample(rng);
    if (SelfCollisionCost(model(), *spheres_, *self_, options, q, ws, g) <= 1e-5) continue;
    ++tested;
    EXPECT_LT(GradientError(q, g,
                            [&](const Eigen::VectorXd& x) {
                              return SelfCollisionCost(model(), *spheres_, *self_, options, x, a,
                                                       scratch);
                            }),
              1e-6);
    EXPECT_GT(MaxSelfPenetration(*spheres_, *self_, ws), 0.0);
  }
  EXPECT_GE(tested, 10);
  // Base motion does not change self-collision.
  const Eigen::VectorXd q = Sample(rng);
  SelfCollisionCost(model(), *spheres_, *self_, options, q, ws, g);
  EXPECT_NEAR(g[0], 0.0, 1e-12);
  EXPECT_NEAR(g[1], 0.0, 1e-12);
  EXPECT_NEAR(g[2], 0.0, 1e-12);
}

TEST_F(SphereCostTest, ResidualsReproduceCostGradientAndJacobian) {
  const SphereCostOptions options{.activation_distance = 0.05, .swept_samples = 3};
  const sdf::EsdfView view = esdf_->view();
  const int S = spheres_->num_spheres, n = model().num_dofs, k = options.swept_samples;
  SphereWorkspace ws(model(), *spheres_), ws1(model(), *spheres_), a(model(), *spheres_),
      b(model(), *spheres_);
  Eigen::VectorXd r(S), g(n), g1(n), rs(S * k), rp(self_->num_pairs());
  Eigen::MatrixXd J(S, n), J0(S * k, n), J1(S * k, n), Jp(self_->num_pairs(), n);
  std::vector<int> index(std::max(S * k, self_->num_pairs()));
  std::mt19937_64 rng(17);
  int world_tested = 0, self_tested = 0, swept_tested = 0;
  for (int trial = 0; trial < 1000 && (world_tested < 10 || self_tested < 10 || swept_tested < 10);
       ++trial) {
    const Eigen::VectorXd q = Sample(rng);
    const Eigen::VectorXd q1 = q + 0.1 * (Sample(rng) - q);
    // World.
    const double c = SphereEsdfCost(model(), *spheres_, view, options, q, ws, g);
    const int m = SphereEsdfResiduals(model(), *spheres_, view, options, q, ws, r, J, index.data());
    EXPECT_NEAR(0.5 * r.head(m).squaredNorm(), c, 1e-12 * (1 + c));
    if (m > 0) {
      ++world_tested;
      EXPECT_LT((J.topRows(m).transpose() * r.head(m) - g).cwiseAbs().maxCoeff(),
                1e-9 * (1 + g.norm()));
      // Each active row against differences of its own residual √(2 h_s).
      std::vector<double> cost_p(S), cost_m(S);
      for (int d = 0; d < n; ++d) {
        Eigen::VectorXd qp = q, qm = q;
        qp[d] += 1e-6;
        qm[d] -= 1e-6;
        UpdateSpheres(model(), *spheres_, qp, a);
        SphereEsdfCostKernel(view, a.centers_W.data(), spheres_->radius.data(), S,
                             options.activation_distance, cost_p.data(), nullptr);
        UpdateSpheres(model(), *spheres_, qm, a);
        SphereEsdfCostKernel(view, a.centers_W.data(), spheres_->radius.data(), S,
                             options.activation_distance, cost_m.data(), nullptr);
        for (int i = 0; i < m; ++i) {
          const int s = index[i];
          const double fd = (std::sqrt(2 * cost_p[s]) - std::sqrt(2 * cost_m[s])) / 2e-6;
          EXPECT_NEAR(J(i, d), fd, 2e-3 * (1 + std::abs(J(i, d))))
              << "sphere " << s << " dof " << d;
        }
      }
    }
    // Swept.
    Eigen::VectorXd gs0(n), gs1(n);
    const double cs =
        SweptSphereEsdfCost(model(), *spheres_, view, options, q, q1, ws, ws1, gs0, gs1);
    const int ms =
        SweptSphereEsdfResiduals(model(), *spheres_, view, options, q, q1, ws, ws1, rs, J0, J1);
    EXPECT_NEAR(0.5 * rs.head(ms).squaredNorm(), cs, 1e-12 * (1 + cs));
    if (ms > 0) {
      ++swept_tested;
      EXPECT_LT((J0.topRows(ms).transpose() * rs.head(ms) - gs0).cwiseAbs().maxCoeff(),
                1e-9 * (1 + gs0.norm()));
      EXPECT_LT((J1.topRows(ms).transpose() * rs.head(ms) - gs1).cwiseAbs().maxCoeff(),
                1e-9 * (1 + gs1.norm()));
    }
    // Self.
    const double cself = SelfCollisionCost(model(), *spheres_, *self_, options, q, ws, g);
    const int mp = SelfCollisionResiduals(model(), *spheres_, *self_, options, q, ws, rp, Jp);
    EXPECT_NEAR(0.5 * rp.head(mp).squaredNorm(), cself, 1e-12 * (1 + cself));
    if (mp > 0) {
      ++self_tested;
      EXPECT_LT((Jp.topRows(mp).transpose() * rp.head(mp) - g).cwiseAbs().maxCoeff(),
                1e-9 * (1 + g.norm()));
    }
  }
  EXPECT_GE(world_tested, 10);
  EXPECT_GE(swept_tested, 10);
  EXPECT_GE(self_tested, 10);
  // Capacity smaller than the active count: the count is still reported.
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = Sample(rng);
    Eigen::VectorXd r2(1);
    Eigen::MatrixXd J2(1, n);
    const int m = SphereEsdfResiduals(model(), *spheres_, view, options, q, ws, r2, J2);
    if (m < 2) continue;
    const int full = SphereEsdfResiduals(model(), *spheres_, view, options, q, ws, r, J);
    EXPECT_EQ(m, full);
    EXPECT_DOUBLE_EQ(r2[0], r[0]);
    break;
  }
}

TEST_F(SphereCostTest, SweptCostSeesAWallBetweenClearWaypoints) {
  // Base drives along x through a thin wall at x = 0 (both ends 1 m away).
  CollisionWorld world;
  world.AddBox("wall", {0.04, 3.0, 2.0}, Translation(0.0, 0.0, 1.0));
  const std::vector<sdf::EsdfShape> shapes = world.ToEsdfShapes();
  ASSERT_OK_AND_ASSIGN(const sdf::Esdf esdf, sdf::BuildEsdf(shapes, Eigen::Vector3d(-2, -2, -0.2),
                                                            Eigen::Vector3d(2, 2, 2.2), 0.02));
  const SphereCostOptions options{.activation_distance = 0.02, .swept_samples = 8};
  Eigen::VectorXd q0 = robot_->retract_config, q1 = robot_->retract_config;
  q0[0] = -1.3;
  q1[0] = 1.3;
  SphereWorkspace ws0(model(), *spheres_), ws1(model(), *spheres_);
  const int n = model().num_dofs;
  Eigen::VectorXd g0(n), g1(n);
  EXPECT_EQ(SphereEsdfCost(model(), *spheres_, esdf.view(), options, q0, ws0), 0.0);
  EXPECT_EQ(SphereEsdfCost(model(), *spheres_, esdf.view(), options, q1, ws1), 0.0);
  const double swept =
      SweptSphereEsdfCost(model(), *spheres_, esdf.view(), options, q0, q1, ws0, ws1, g0, g1);
  EXPECT_GT(swept, 0.1);
  // Pushing both waypoints in the same direction (−x) lowers the crossing;
  // the gradient has non-zero base-x components.
  EXPECT_NE(g0[0] + g1[0], 0.0);
}

TEST_F(SphereCostTest, AllocationFree) {
#if !AUTOMOMA_COUNT_MALLOC
  GTEST_SKIP() << "malloc is owned by the sanitizer";
#else
  const SphereCostOptions options{.activation_distance = 0.05, .swept_samples = 4};
  const sdf::EsdfView view = esdf_->view();
  const int S = spheres_->num_spheres, n = model().num_dofs;
  SphereWorkspace ws0(model(), *spheres_), ws1(model(), *spheres_);
  Eigen::VectorXd g0(n), g1(n), r(S * options.swept_samples), rp(self_->num_pairs());
  Eigen::MatrixXd J0(S * options.swept_samples, n), J1(S * options.swept_samples, n),
      Jp(self_->num_pairs(), n);
  std::mt19937_64 rng(1);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 20; ++i) qs.push_back(Sample(rng));
  const long before = g_malloc_calls.load();
  double sink = 0;
  for (size_t i = 0; i + 1 < qs.size(); ++i) {
    sink += SphereEsdfCost(model(), *spheres_, view, options, qs[i], ws0, g0);
    sink +=
        SweptSphereEsdfCost(model(), *spheres_, view, options, qs[i], qs[i + 1], ws0, ws1, g0, g1);
    sink += SelfCollisionCost(model(), *spheres_, *self_, options, qs[i], ws0, g0);
    sink += SphereEsdfResiduals(model(), *spheres_, view, options, qs[i], ws0, r, J0);
    sink += SweptSphereEsdfResiduals(model(), *spheres_, view, options, qs[i], qs[i + 1], ws0, ws1,
                                     r, J0, J1);
    sink += SelfCollisionResiduals(model(), *spheres_, *self_, options, qs[i], ws0, rp, Jp);
    ComputeSphereJacobians(model(), *spheres_, ws0.data, ws0.centers_W.data(),
                           ws0.jacobians.data());
  }
  EXPECT_EQ(g_malloc_calls.load() - before, 0);
  EXPECT_GT(sink, 0.0);
  // The counter works.
  const long after = g_malloc_calls.load();
  std::vector<double> v(10);
  EXPECT_GT(g_malloc_calls.load(), after);
#endif
}

}  // namespace
}  // namespace automoma::collision
