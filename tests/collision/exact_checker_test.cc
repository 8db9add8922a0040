// Exact FCL checks: known box distances and penetrations with names,
// self-collision through the shared mask, Franka OBJ meshes as BVH models,
// missing meshes, the continuous check catching a thin wall that both
// waypoints clear, the displacement bound against measured point motion,
// and certification by clearance.

#include "engine/collision/exact_checker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/collision/self_collision.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "tests/collision/collision_test_util.h"
#include "tests/common/status_matchers.h"

namespace automoma::collision {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using testing::Translation;

constexpr char kSlider[] = R"(<robot name="slider">
  <link name="base"/>
  <link name="slider"><collision name="block"><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";

struct Loaded {
  KinematicTree tree;
  Model model;
};
Loaded Load(const std::string& text) {
  Loaded l;
  auto tree = LoadUrdfString(text, "");
  EXPECT_TRUE(tree.ok()) << tree.status();
  l.tree = *tree;
  auto model = CompileModel(l.tree);
  EXPECT_TRUE(model.ok()) << model.status();
  l.model = *model;
  return l;
}

TEST(ExactChecker, BoxDistancesPenetrationAndNames) {
  const Loaded r = Load(kSlider);
  CollisionWorld world;
  world.AddBox("obstacle", {0.2, 0.2, 0.2}, Translation(1.0, 0.0, 0.0));
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(r.tree, r.model, world, nullptr));
  EXPECT_EQ(checker.num_robot_geometries(), 1);
  EXPECT_EQ(checker.num_world_geometries(), 1);
  Data data(r.model);
  Eigen::VectorXd q(1);
  q << 0.0;
  EXPECT_FALSE(checker.Check(q, data).in_collision);
  EXPECT_NEAR(checker.WorldDistance(q, data).distance, 0.8, 1e-6);
  q << 0.5;
  const DistanceResult d = checker.WorldDistance(q, data);
  EXPECT_NEAR(d.distance, 0.3, 1e-6);
  EXPECT_EQ(d.pair.link_a_name, "slider");
  EXPECT_EQ(d.pair.name_b, "obstacle");
  EXPECT_NEAR(d.p_WA.x(), 0.6, 1e-6);
  EXPECT_NEAR(d.p_WB.x(), 0.9, 1e-6);
  q << 0.85;
  const CheckResult c = checker.Check(q, data);
  ASSERT_TRUE(c.in_collision);
  EXPECT_FALSE(c.pair.self);
  EXPECT_EQ(c.pair.link_a_name, "slider");
  EXPECT_EQ(c.pair.geometry_a, "block");
  EXPECT_EQ(c.pair.name_b, "obstacle");
  EXPECT_NEAR(c.penetration_depth, 0.05, 1e-6);
  EXPECT_EQ(c.num_narrow_phase, 1);
  // Far away: the bounding-box prefilter skips the narrow phase.
  q << -1.5;
  EXPECT_EQ(checker.Check(q, data).num_narrow_phase, 0);
}

ExactCheckerOptions ExcludeNope() {
  ExactCheckerOptions o;
  o.exclude_links = {"nope"};
  return o;
}

TEST(ExactChecker, CreateErrors) {
  Loaded r = Load(kSlider);
  CollisionWorld world;
  world.AddBox("bad", {0.2, -1.0, 0.2}, Eigen::Isometry3d::Identity());
  EXPECT_THAT(ExactChecker::Create(r.tree, r.model, world, nullptr),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("world element 'bad'")));
  GeometryInstance g;
  g.name = "ghost_mesh";
  g.geometry.kind = Geometry::Kind::kMesh;
  g.geometry.mesh_path = "/nonexistent/ghost.obj";
  r.tree.FindLink("slider")->collisions.push_back(g);
  EXPECT_THAT(ExactChecker::Create(r.tree, r.model, {}, nullptr),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/nonexistent/ghost.obj")));
  LinkPairMask wrong(5);
  EXPECT_THAT(ExactChecker::Create(Load(kSlider).tree, r.model, {}, &wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mask has 5 links")));
  EXPECT_THAT(ExactChecker::Create(Load(kSlider).tree, r.model, {}, nullptr, ExcludeNope()),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("excluded link 'nope'")));
}

// See self_collision_test.cc: base–l2 always overlap (ignored by the
// always-colliding pass), base–l3 only near zero total rotation.
constexpr char kSpinner[] = R"(<robot name="spinner">
  <link name="base">
    <collision name="hub"><geometry><sphere radius="0.1"/></geometry></collision>
    <collision name="stop"><origin xyz="0.3 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="l1"/>
  <link name="l2"><collision name="hub2"><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="l3"><collision name="tip"><origin xyz="0.3 0 0"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

TEST(ExactChecker, SelfCollisionUsesTheSphereMask) {
  const Loaded r = Load(kSpinner);
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(r.model, &r.tree, nullptr, testing::Covering()));
  const SelfCollisionModel self = BuildSelfCollisionModel(r.model, spheres, nullptr, {});
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(r.tree, r.model, {}, &self.mask));
  EXPECT_EQ(checker.num_self_pairs(), 2);  // base.hub–tip, base.stop–tip
  Data data(r.model);
  Eigen::Vector3d q(0, 0, 0);
  const CheckResult c = checker.Check(q, data);
  ASSERT_TRUE(c.in_collision);
  EXPECT_TRUE(c.pair.self);
  EXPECT_EQ(c.pair.link_a_name, "base");
  EXPECT_EQ(c.pair.geometry_a, "stop");
  EXPECT_EQ(c.pair.name_b, "l3");
  EXPECT_EQ(c.pair.geometry_b, "tip");
  q << 1.0, 0.5, 0.0;
  EXPECT_FALSE(checker.Check(q, data).in_collision);  // hub–hub2 overlap, but ignored
  // Without a mask every pair is checked except the same link.
  LinkPairMask none(r.model.num_links);
  ASSERT_OK_AND_ASSIGN(const ExactChecker all, ExactChecker::Create(r.tree, r.model, {}, &none));
  EXPECT_TRUE(all.Check(q, data).in_collision);
  EXPECT_FALSE(all.CheckWorld(q, data).in_collision);
}

TEST(ExactChecker, FrankaMeshesAsBvh) {
  SKIP_WITHOUT_SHARED_ASSETS();
  UrdfLoadOptions o;
  o.load_visuals = false;
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfFile(testing::FrankaUrdf(), o));
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_dofs);
  q[model.DofIndex("panda_joint4")] = -1.8;
  q[model.DofIndex("panda_joint6")] = 1.6;
  Data data(model);
  ForwardKinematics(model, data, q);
  const Eigen::Vector3d p_hand = data.X_WL[model.LinkIndex("panda_hand")].translation();
  CollisionWorld world;
  world.AddBox("block", {0.05, 0.05, 0.05}, Translation(p_hand.x(), p_hand.y(), p_hand.z()));
  world.AddSphere("far_ball", 0.1, Translation(1.5, 0, 0.5));
  ASSERT_OK_AND_ASSIGN(const SphereConfig config, ReadCuroboSphereConfig(testing::FrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(model, &tree, &config, testing::NoFit()));
  const SelfCollisionModel self = BuildSelfCollisionModel(model, spheres, &config, {});
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(tree, model, world, &self.mask));
  EXPECT_EQ(checker.num_robot_geometries(), 11);
  const CheckResult c = checker.Check(q, data);
  ASSERT_TRUE(c.in_collision);
  EXPECT_EQ(c.pair.name_b, "block");
  EXPECT_THAT(c.pair.link_a_name,
              AnyOf("panda_hand", "panda_link7", "panda_leftfinger", "panda_rightfinger"));
  // Without the block: free, and the distance to the ball is consistent
  // with the reported points.
  CollisionWorld far;
  far.AddSphere("far_ball", 0.1, Translation(1.5, 0, 0.5));
  ASSERT_OK_AND_ASSIGN(const ExactChecker free_checker,
                       ExactChecker::Create(tree, model, far, &self.mask));
  EXPECT_FALSE(free_checker.Check(q, data).in_collision);
  const DistanceResult d = free_checker.WorldDistance(q, data);
  EXPECT_GT(d.distance, 0.3);
  EXPECT_LT(d.distance, 1.6);
  EXPECT_NEAR((d.p_WA - d.p_WB).norm(), d.distance, 1e-3);
  EXPECT_NEAR((d.p_WB - Eigen::Vector3d(1.5, 0, 0.5)).norm(), 0.1, 1e-3);
}

class SummitChecks : public ::testing::Test {
 protected:
  void SetUp() override {
    auto robot = LoadRobotConfig(testing::SummitFrankaYaml());
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = *std::move(robot);
  }
  RobotDescription robot_;
};

TEST_F(SummitChecks, ContinuousCheckCatchesAThinWallBetweenFreeWaypoints) {
  const Model& model = robot_.model;
  const int j1 = model.DofIndex("panda_joint1");
  Eigen::VectorXd q0 = robot_.retract_config, q1 = robot_.retract_config;
  q0[j1] = -1.2;
  q1[j1] = 1.2;
  // A 5 mm plate across the hand's path at τ = 0.3.
  Data data(model);
  const double tau_wall = 0.3;
  const int hand = model.LinkIndex("panda_hand");
  ForwardKinematics(model, data, q0 + tau_wall * (q1 - q0));
  const Eigen::Vector3d p = data.X_WL[hand].translation();
  const Eigen::Vector3d arm_base = data.X_WL[model.LinkIndex("panda_link1")].translation();
  const Eigen::Vector3d radial =
      Eigen::Vector3d(p.x() - arm_base.x(), p.y() - arm_base.y(), 0).normalized();
  const Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ().cross(radial);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear().col(0) = tangent;  // thin along the motion
  X_WP.linear().col(1) = radial;
  X_WP.linear().col(2) = Eigen::Vector3d::UnitZ();
  X_WP.translation() = p;
  CollisionWorld world;
  world.AddBox("thin_wall", {0.005, 0.06, 0.06}, X_WP);
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(robot_.tree, model, world, nullptr));
  EXPECT_FALSE(checker.Check(q0, data).in_collision);
  EXPECT_FALSE(checker.Check(q1, data).in_collision);
  EXPECT_FALSE(checker.Check(0.5 * (q0 + q1), data).in_collision);  // the midpoint misses it too
  const MotionCheckResult m = checker.CheckMotion(q0, q1, data, {.resolution = 0.004});
  ASSERT_TRUE(m.in_collision);
  EXPECT_EQ(m.contact.pair.name_b, "thin_wall");
  // The first contact: at or before the plate's placement, the sample
  // before it is free.
  EXPECT_LE(m.tau, tau_wall + 1.0 / m.num_steps);
  EXPECT_GT(m.tau, 0.0);
  EXPECT_TRUE(checker.Check(q0 + m.tau * (q1 - q0), data).in_collision);
  EXPECT_FALSE(checker.Check(q0 + (m.tau - 1.0 / m.num_steps) * (q1 - q0), data).in_collision);
  EXPECT_GE(m.num_steps, static_cast<int>(m.displacement_bound / 0.004));
  std::printf("[   INFO   ] thin wall: B = %.3f m, %d steps, hit at tau = %.3f by %s/%s\n",
              m.displacement_bound, m.num_steps, m.tau, m.contact.pair.link_a_name.c_str(),
              m.contact.pair.geometry_a.c_str());
  // The reverse motion finds it as well.
  EXPECT_TRUE(checker.CheckMotion(q1, q0, data, {.resolution = 0.004}).in_collision);
  EXPECT_EQ(m.num_checked, static_cast<int>(std::lround(m.tau * m.num_steps)) + 1);
  // max_tau: a sweep that stops just before the contact sees none, and
  // checked only the samples up to max_tau; one that reaches it, the same
  // contact.
  MotionCheckOptions before;
  before.resolution = 0.004;
  before.max_tau = m.tau - 0.5 / m.num_steps;
  const MotionCheckResult short_sweep = checker.CheckMotion(q0, q1, data, before);
  EXPECT_FALSE(short_sweep.in_collision);
  EXPECT_EQ(short_sweep.num_checked, static_cast<int>(std::lround(m.tau * m.num_steps)));
  EXPECT_EQ(short_sweep.num_steps, m.num_steps);
  MotionCheckOptions upto = before;
  upto.max_tau = m.tau;
  const MotionCheckResult reach = checker.CheckMotion(q0, q1, data, upto);
  EXPECT_TRUE(reach.in_collision);
  EXPECT_EQ(reach.tau, m.tau);
  // A free motion checks all N + 1 samples.
  const MotionCheckResult free_part =
      checker.CheckMotion(q0, q0 + 0.5 * m.tau * (q1 - q0), data, {.resolution = 0.004});
  EXPECT_FALSE(free_part.in_collision);
  EXPECT_EQ(free_part.num_checked, free_part.num_steps + 1);
}

TEST_F(SummitChecks, DisplacementBoundHoldsForEveryGeometryPoint) {
  const Model& model = robot_.model;
  ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                       ExactChecker::Create(robot_.tree, model, {}, nullptr));
  // Test points: corners of every collision primitive's bounding box.
  struct Point {
    int link;
    Eigen::Vector3d p_L;
  };
  std::vector<Point> points;
  for (const LinkDescription& link : robot_.tree.links) {
    const int l = model.LinkIndex(link.name);
    for (const GeometryInstance& g : link.collisions) {
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      if (g.geometry.kind == Geometry::Kind::kBox) half = 0.5 * g.geometry.box_size;
      if (g.geometry.kind == Geometry::Kind::kCylinder)
        half << g.geometry.radius, g.geometry.radius, 0.5 * g.geometry.length;
      if (g.geometry.kind == Geometry::Kind::kSphere) half.setConstant(g.geometry.radius);
      for (int c = 0; c < 8; ++c) {
        points.push_back({l, g.X_LG * half.cwiseProduct(Eigen::Vector3d(
                                          c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1))});
      }
    }
  }
  ASSERT_GT(points.size(), 100u);
  std::mt19937_64 rng(9);
  Data a(model), b(model);
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q0 = testing::RandomConfiguration(model, rng);
    const Eigen::VectorXd q1 = q0 + 0.3 * (testing::RandomConfiguration(model, rng) - q0);
    const double B = checker.DisplacementBound(q0, q1);
    const int steps = 64;
    for (int i = 0; i < steps; ++i) {
      ForwardKinematics(model, a, q0 + (double(i) / steps) * (q1 - q0));
      ForwardKinematics(model, b, q0 + (double(i + 1) / steps) * (q1 - q0));
      for (const Point& pt : points) {
        const double moved = (b.X_WL[pt.link] * pt.p_L - a.X_WL[pt.link] * pt.p_L).norm();
        EXPECT_LE(moved, B / steps + 1e-12);
        worst_ratio = std::max(worst_ratio, moved * steps / B);
      }
    }
  }
  std::printf("[   INFO   ] displacement bound: largest measured/bound ratio %.3f\n", worst_ratio);
  EXPECT_GT(worst_ratio, 0.2);  // the bound is not vacuous
}

TEST_F(SummitChecks, CertificationNeedsClearanceOfHalfAStep) {
  const Model& model = robot_.model;
  Eigen::VectorXd q0 = robot_.retract_config, q1 = robot_.retract_config;
  q0[0] = 0.0;
  q1[0] = 1.0;  // drive 1 m along x: B = 1 m
  // The chassis' widest part (top plate) reaches y = 0.305.
  for (const auto& [gap, certified] : {std::pair{0.003, false}, std::pair{0.02, true}}) {
    CollisionWorld world;
    world.AddBox("side_wall", {3.0, 0.02, 1.0}, Translation(0.5, 0.305 + gap + 0.01, 0.5));
    ASSERT_OK_AND_ASSIGN(const ExactChecker checker,
                         ExactChecker::Create(robot_.tree, model, world, nullptr));
    Data data(model);
    const MotionCheckResult m =
        checker.CheckMotion(q0, q1, data, {.resolution = 0.01, .certify = true});
    EXPECT_FALSE(m.in_collision) << gap;
    EXPECT_NEAR(m.displacement_bound, 1.0, 1e-12);
    EXPECT_NEAR(m.num_steps, 100, 1);
    EXPECT_NEAR(m.min_clearance, gap, 1e-4) << gap;
    EXPECT_EQ(m.certified, certified) << gap;
  }
}

}  // namespace
}  // namespace automoma::collision
