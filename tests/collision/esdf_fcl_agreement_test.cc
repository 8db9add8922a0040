// Spheres + ESDF against FCL on the real geometry, over thousands of random
// summit_franka configurations in a cluttered scene of boxes, cylinders and
// a ball (built once as ESDF shapes and once as FCL shapes):
//  - no false negatives: every configuration whose spheres are clear of the
//    ESDF by the buffer (min_s φ(c_s) − r_s ≥ buffer) is collision-free for
//    FCL. The buffer is the ESDF's worst overestimate outside obstacles,
//    h·√3/2 (esdf.h), plus 1 mm; the covering spheres (covering_spheres.h)
//    contain the geometry, so this must hold without exception;
//  - the same for self-collision with the shared mask: an FCL self-contact
//    implies a penetrating sphere pair;
//  - the false-positive rate (spheres not clear, FCL free) is printed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_cost.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/robot.h"
#include "engine/sdf/esdf.h"
#include "tests/collision/collision_test_util.h"
#include "tests/common/status_matchers.h"

namespace automoma::collision {
namespace {

TEST(EsdfFclAgreement, SummitFrankaInClutterHasNoFalseNegatives) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(testing::SummitFrankaYaml()));
  const Model& model = robot.model;
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(model, &robot.tree, nullptr, testing::Covering()));
  const SelfCollisionModel self = BuildSelfCollisionModel(model, spheres, nullptr, {});
  const CollisionWorld world = testing::ClutteredWorld();
  const double h = 0.02;
  const std::vector<sdf::EsdfShape> shapes = world.ToEsdfShapes();
  ASSERT_OK_AND_ASSIGN(
      const sdf::Esdf esdf,
      sdf::BuildEsdf(shapes, Eigen::Vector3d(-2.6, -2.6, -0.2), Eigen::Vector3d(2.6, 2.6, 2.3), h));
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(robot.tree, model, world, &self.mask));
  const double buffer = h * std::sqrt(3.0) / 2 + 1e-3;

  SphereWorkspace ws(model, spheres);
  Data data(model);
  std::mt19937_64 rng(2025);
  const int N = 5000;
  int clear = 0, fcl_world = 0, false_negative = 0, false_positive = 0;
  int fcl_self = 0, self_false_negative = 0, sphere_self = 0, self_false_positive = 0;
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd q = testing::RandomConfiguration(model, rng, -1.4, 1.4);
    UpdateSpheres(model, spheres, q, ws);
    const bool spheres_clear = MinSphereClearance(spheres, esdf.view(), ws) >= buffer;
    const CheckResult world_check = checker.CheckWorld(q, data);
    clear += spheres_clear;
    fcl_world += world_check.in_collision;
    if (spheres_clear && world_check.in_collision) {
      ++false_negative;
      ADD_FAILURE() << "false negative at configuration " << i << ": "
                    << world_check.pair.link_a_name << "/" << world_check.pair.geometry_a
                    << " hits " << world_check.pair.name_b << " (depth "
                    << world_check.penetration_depth << " m), sphere clearance "
                    << MinSphereClearance(spheres, esdf.view(), ws);
    }
    if (!spheres_clear && !world_check.in_collision) ++false_positive;
    const bool spheres_self = MaxSelfPenetration(spheres, self, ws) > 0.0;
    const CheckResult self_check = checker.CheckSelf(q, data);
    fcl_self += self_check.in_collision;
    sphere_self += spheres_self;
    if (self_check.in_collision && !spheres_self) {
      ++self_false_negative;
      ADD_FAILURE() << "self false negative at configuration " << i << ": "
                    << self_check.pair.link_a_name << " - " << self_check.pair.name_b;
    }
    if (spheres_self && !self_check.in_collision) ++self_false_positive;
  }
  const int fcl_free = N - fcl_world;
  std::printf("[   INFO   ] %d configurations, %d spheres, ESDF h = %.3f m, buffer = %.4f m\n", N,
              spheres.num_spheres, h, buffer);
  std::printf(
      "[   INFO   ] world: FCL in collision %d, spheres clear %d, false negatives %d, false "
      "positives %d "
      "(%.1f %% of the %d FCL-free configurations)\n",
      fcl_world, clear, false_negative, false_positive,
      100.0 * false_positive / std::max(1, fcl_free), fcl_free);
  std::printf(
      "[   INFO   ] self: FCL in collision %d, spheres penetrating %d, false negatives %d, false "
      "positives %d "
      "(%.1f %% of the %d FCL self-free configurations)\n",
      fcl_self, sphere_self, self_false_negative, self_false_positive,
      100.0 * self_false_positive / std::max(1, N - fcl_self), N - fcl_self);
  EXPECT_EQ(false_negative, 0);
  EXPECT_EQ(self_false_negative, 0);
  // Both classes are well populated, so the check above means something.
  EXPECT_GT(fcl_world, N / 10);
  EXPECT_GT(clear, N / 10);
  EXPECT_GT(fcl_self, 20);
}

}  // namespace
}  // namespace automoma::collision
