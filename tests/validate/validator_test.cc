// The trajectory validator on the project's summit_franka opening the
// wall_cabinet door (a kFixed VKC). The reference trajectory comes from VKC
// IK by continuation in the door angle (tests/trajopt/trajopt_test_util.h):
// every waypoint closes the chain to 1e-10. Each tampered copy must be
// caught with the right kind AND waypoint; the magnitudes are compared with
// independent computations (rigid shifts, FK of the original object link,
// plain finite differences), and the geometric set-ups are verified
// independently of the validator (point-in-box, FCL distances).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <thread>

#include "engine/common/limits.h"
#include "engine/validate/collision_world.h"
#include "engine/trajopt/trajopt.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"
#include "tests/common/lowest_point.h"
#include "tests/common/status_matchers.h"
#include "tests/trajopt/trajopt_test_util.h"

namespace automoma::validate {
namespace {

using ::automoma::testing::MakeScenario;
using ::automoma::testing::Scenario;
using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr int kWaypoints = 21;  // door 0 → 1 rad in 0.05 rad steps

struct DoorFixture {
  Scenario s;
  Eigen::MatrixXd X;  // n × kWaypoints
  double dt = 0.0;
};

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A box well behind the robot: the "simple scene" of the valid trajectory.
collision::CollisionWorld FarBoxWorld() {
  collision::CollisionWorld w;
  w.AddBox("far_box", {0.3, 0.3, 0.3}, At(-1.5, 0.0, 0.5));
  return w;
}

const DoorFixture& Door() {
  static const DoorFixture* f = [] {
    auto r = MakeScenario(AUTOMOMA_SOURCE_DIR, "wall_cabinet", "front_center", 0.0, 1.0);
    EXPECT_TRUE(r.ok()) << r.status();
    if (!r.ok()) return static_cast<DoorFixture*>(nullptr);
    auto* out = new DoorFixture{*std::move(r), {}, 0.0};
    const Vkc& vkc = *out->s.vkc;
    const int n = vkc.num_dofs();
    out->X.resize(n, kWaypoints);
    Eigen::VectorXd x = out->s.start;
    for (int k = 0; k < kWaypoints; ++k) {
      auto q = ObjectValuesToVkc(vkc, {{out->s.task_joint, 0.05 * k}});
      EXPECT_TRUE(q.ok());
      x.tail(vkc.num_object_dofs) = *q;
      EXPECT_TRUE(testing::VkcChainIk(vkc, out->s.weights, x)) << "waypoint " << k;
      out->X.col(k) = x;
    }
    // dt: twice the smallest spacing that keeps every finite-difference
    // velocity and acceleration within the robot's limits (and ≥ 0.5 s).
    auto v = ::automoma::MakeVkcDofVectors(vkc, out->s.robot);
    EXPECT_TRUE(v.ok());
    double dt_v = 0.0, dt_a = 0.0;
    for (int k = 0; k + 1 < kWaypoints; ++k) {
      for (int i = 0; i < n; ++i) {
        dt_v = std::max(dt_v, std::abs(out->X(i, k + 1) - out->X(i, k)) / v->velocity_limits[i]);
        if (k >= 1) {
          const double a = out->X(i, k + 1) - 2 * out->X(i, k) + out->X(i, k - 1);
          dt_a = std::max(dt_a, std::sqrt(std::abs(a) / v->acceleration_limits[i]));
        }
      }
    }
    out->dt = std::max(0.5, 2.0 * std::max(dt_v, dt_a));
    std::cout << "[ info ] door trajectory: " << kWaypoints << " waypoints, dt " << out->dt
              << " s (dt_v " << dt_v << ", dt_a " << dt_a << ")\n";
    return out;
  }();
  return *f;
}

const ValidationContext& Context() {
  static const ValidationContext* ctx = [] {
    static const collision::CollisionWorld world = FarBoxWorld();
    auto c = MakeValidationContext(*Door().s.vkc, &Door().s.robot, &world);
    EXPECT_TRUE(c.ok()) << c.status();
    if (c.ok()) {
      std::cout << "[ info ] grasp pairs masked:";
      for (const std::string& p : c->grasp_pairs) std::cout << " " << p;
      std::cout << "\n[ info ] world-excluded links:";
      for (const std::string& l : c->world_excluded_links) std::cout << " " << l;
      std::cout << "\n";
    }
    return c.ok() ? new ValidationContext(*std::move(c)) : nullptr;
  }();
  return *ctx;
}

int Dof(const Vkc& vkc, const std::string& name) {
  const int i = vkc.model.DofIndex(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

// The world position of F (original frame of the world-fixed link), through
// the VKC's object links — the same check trajopt_vkc_test uses.
Eigen::Vector3d FixedLinkPosition(const Scenario& s, const Eigen::VectorXd& x) {
  const Vkc& vkc = *s.vkc;
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  return ObjectLinkPose(vkc, data, vkc.ObjectLinkIndex(s.object.fixed_link)).translation();
}

// A VKC of the door scenario's robot and object with another grasp or
// constraint (same DoFs, same placement, door at 0).
absl::StatusOr<Vkc> VariantVkc(const Scenario& s, const Eigen::Isometry3d& X_HE,
                               ChainConstraint constraint) {
  VkcTask task;
  task.fixed_link = s.object.fixed_link;
  task.X_WO = s.X_WO;
  task.object_joint_values = s.object.default_joint_values;
  task.grasp_link = s.object.handle_link;
  task.X_HE = X_HE;
  task.task_joints = s.object.task_joints;
  task.constraint = constraint;
  return BuildVkc(MakeVkcRobot(s.robot), s.object.tree, task);
}

Eigen::Isometry3d FrontCenterGrasp(const Scenario& s) {
  for (const Grasp& g : s.object.grasps) {
    if (g.name == "front_center") return g.X_HG;
  }
  ADD_FAILURE() << "no front_center grasp";
  return Eigen::Isometry3d::Identity();
}

TEST(Validator, UntouchedTrajectoryPassesStrict) {
  const DoorFixture& d = Door();
  const ValidationReport r = ValidateTrajectory(Context(), d.X, d.dt, ValidationOptions::Strict());
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.kind, ViolationKind::kNone);
  EXPECT_EQ(r.waypoint, -1);
  EXPECT_TRUE(r.world_collision_checked);
  EXPECT_TRUE(r.self_collision_checked);
  EXPECT_EQ(r.num_waypoints, kWaypoints);
  EXPECT_LT(r.max_position_drift, 1e-8);
  EXPECT_LT(r.max_rotation_drift, 1e-8);
  // Both checkers see every waypoint and at least the two ends of every
  // segment again.
  EXPECT_GE(r.poses_checked, 2 * kWaypoints + 2 * 2 * (kWaypoints - 1));
  std::cout << "[ info ] " << r.message << ", " << r.poses_checked << " poses checked\n";
  // The world-fixed body is out of the world check, the door is in it.
  EXPECT_THAT(Context().world_excluded_links, Contains("cabinet_body"));
  EXPECT_THAT(Context().world_excluded_links, ::testing::Not(Contains("door")));
}

TEST(Validator, NoCheckersMeansCollisionNotChecked) {
  const DoorFixture& d = Door();
  ValidationContextOptions o;
  o.check_self = false;
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(*d.s.vkc, &d.s.robot, nullptr, o));
  EXPECT_EQ(ctx.checker, nullptr);
  EXPECT_EQ(ctx.self_checker, nullptr);
  const ValidationReport r = ValidateTrajectory(ctx, d.X, d.dt);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_FALSE(r.world_collision_checked);
  EXPECT_FALSE(r.self_collision_checked);
  EXPECT_EQ(r.poses_checked, 0);
  EXPECT_THAT(r.message, HasSubstr("not checked: world collision, self collision"));
}

TEST(Validator, TwoCentimetreDriftAtOneWaypoint) {
  const DoorFixture& d = Door();
  const int k = 8;
  Eigen::MatrixXd X = d.X;
  // A rigid shift of the whole VKC by 2 cm along world x (base_x is the
  // first joint from the world): F moves by exactly 2 cm.
  X(Dof(*d.s.vkc, "base_x"), k) += 0.02;
  const double d_fk = (FixedLinkPosition(d.s, X.col(k)) - d.s.X_WO.translation()).norm();
  EXPECT_NEAR(d_fk, 0.02, 1e-9);
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt);  // default 1 mm
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.kind, ViolationKind::kChainDrift) << r.message;
  EXPECT_EQ(r.waypoint, k);
  EXPECT_NEAR(r.magnitude, d_fk, 1e-9);
  EXPECT_NEAR(r.max_position_drift, d_fk, 1e-9);
  EXPECT_LT(r.max_rotation_drift, 1e-8);
  EXPECT_THAT(r.links, Contains("cabinet_body"));
  EXPECT_THAT(r.message, HasSubstr("chain_drift at waypoint 8"));
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, DriftThresholdsDefaultVersusStrict) {
  const DoorFixture& d = Door();
  const int k = 3;
  Eigen::MatrixXd X = d.X;
  X(Dof(*d.s.vkc, "base_y"), k) -= 0.005;  // 5 mm: within a loose 1 cm, beyond the default 1 mm
  ValidationOptions loose;
  loose.max_position_drift = 0.01;
  loose.max_rotation_drift = 0.05;
  EXPECT_TRUE(ValidateTrajectory(Context(), X, d.dt, loose).valid);
  // The default is strict: 1 mm / 0.01 rad.
  EXPECT_EQ(ValidationOptions().max_position_drift, ValidationOptions::Strict().max_position_drift);
  EXPECT_EQ(ValidationOptions().max_rotation_drift, ValidationOptions::Strict().max_rotation_drift);
  const ValidationReport strict = ValidateTrajectory(Context(), X, d.dt);
  EXPECT_EQ(strict.kind, ViolationKind::kChainDrift) << strict.message;
  EXPECT_EQ(strict.waypoint, k);
  // A pure translation of the chain moves the grasp and the root alike.
  EXPECT_NEAR(strict.magnitude, 0.005, 1e-9);
  EXPECT_NEAR(strict.max_grasp_position_drift, 0.005, 1e-9);
  EXPECT_NEAR(strict.max_position_drift, 0.005, 1e-9);
  // Rotation drift: a base yaw of 0.03 rad at waypoint 0 turns F by 0.03 rad
  // about the vertical (and moves it, so take a loose position threshold).
  Eigen::MatrixXd Y = d.X;
  Y(Dof(*d.s.vkc, "base_yaw"), 0) += 0.03;
  ValidationOptions rot;
  rot.max_position_drift = 1.0;
  rot.max_rotation_drift = 0.02;
  const ValidationReport rr = ValidateTrajectory(Context(), Y, d.dt, rot);
  EXPECT_EQ(rr.kind, ViolationKind::kChainDrift) << rr.message;
  EXPECT_EQ(rr.waypoint, 0);
  EXPECT_NEAR(rr.magnitude, 0.03, 1e-9);
}

TEST(Validator, VelocitySpikeFromSkippedWaypoints) {
  const DoorFixture& d = Door();
  // Waypoints 0..3 then 18..20: every waypoint closes the chain, but the
  // step 3 → 18 is taken in one dt.
  const int n = d.s.vkc->num_dofs();
  Eigen::MatrixXd X(n, 4 + 3);
  X << d.X.leftCols(4), d.X.rightCols(3);
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt, ValidationOptions::Strict());
  EXPECT_EQ(r.kind, ViolationKind::kVelocityLimit) << r.message;
  EXPECT_EQ(r.waypoint, 3);
  ASSERT_GE(r.dof, 0);
  auto v = ::automoma::MakeVkcDofVectors(*d.s.vkc, d.s.robot);
  ASSERT_TRUE(v.ok());
  // Independent: the plain difference (no continuous DoF wraps here) and
  // the first DoF, in order, over its limit.
  int expected_dof = -1;
  for (int i = 0; i < n && expected_dof < 0; ++i) {
    if (std::abs(X(i, 4) - X(i, 3)) / d.dt > v->velocity_limits[i]) expected_dof = i;
  }
  ASSERT_GE(expected_dof, 0);
  EXPECT_EQ(r.dof, expected_dof);
  EXPECT_NEAR(r.magnitude, std::abs(X(r.dof, 4) - X(r.dof, 3)) / d.dt, 1e-12);
  EXPECT_THAT(r.links, Contains(d.s.vkc->model.dof_names[r.dof]));
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, AccelerationLimit) {
  const DoorFixture& d = Door();
  // Within velocity limits but a sharp stop: the arm DoF j moves at 90 % of
  // its velocity limit from waypoint 0 to 1 and then stays.
  const Vkc& vkc = *d.s.vkc;
  const int j = Dof(vkc, "panda_joint1");
  auto v = ::automoma::MakeVkcDofVectors(vkc, d.s.robot);
  ASSERT_TRUE(v.ok());
  ValidationContextOptions o;
  o.check_self = false;
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(vkc, &d.s.robot, nullptr, o));
  const double dt = 0.1;
  Eigen::MatrixXd X(vkc.num_dofs(), 3);
  X.col(0) = d.X.col(0);
  X.col(1) = d.X.col(0);
  X(j, 1) += 0.9 * v->velocity_limits[j] * dt;
  X.col(2) = X.col(1);
  ValidationOptions no_drift;
  no_drift.max_position_drift = no_drift.max_rotation_drift = 10.0;
  const ValidationReport r = ValidateTrajectory(ctx, X, dt, no_drift);
  EXPECT_EQ(r.kind, ViolationKind::kAccelerationLimit) << r.message;
  EXPECT_EQ(r.waypoint, 1);
  EXPECT_EQ(r.dof, j);
  EXPECT_NEAR(r.magnitude, 0.9 * v->velocity_limits[j] / dt, 1e-9);
}

TEST(Validator, JointBeyondItsLimit) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  // The arm DoF and waypoint closest to a limit; push it 1 cm/rad beyond.
  int best_i = -1, best_k = -1;
  double best = std::numeric_limits<double>::infinity(), sign = 1.0;
  for (int k = 1; k < kWaypoints; ++k) {
    for (int i = vkc.num_base_dofs; i < vkc.num_base_dofs + vkc.num_arm_dofs; ++i) {
      const double up = vkc.model.upper[i] - d.X(i, k), lo = d.X(i, k) - vkc.model.lower[i];
      if (std::min(up, lo) < best) {
        best = std::min(up, lo);
        best_i = i;
        best_k = k;
        sign = up < lo ? 1.0 : -1.0;
      }
    }
  }
  ASSERT_GE(best_i, 0);
  Eigen::MatrixXd X = d.X;
  X(best_i, best_k) = sign > 0 ? vkc.model.upper[best_i] + 0.01 : vkc.model.lower[best_i] - 0.01;
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt);
  EXPECT_EQ(r.kind, ViolationKind::kJointLimit) << r.message;
  EXPECT_EQ(r.waypoint, best_k);
  EXPECT_EQ(r.dof, best_i);
  EXPECT_NEAR(r.magnitude, 0.01, 1e-12);
  EXPECT_THAT(r.message, HasSubstr(vkc.model.dof_names[best_i]));
  std::cout << "[ info ] " << r.message << "\n";
  // Within the tolerance: passes.
  X(best_i, best_k) = sign > 0 ? vkc.model.upper[best_i] + 5e-7 : vkc.model.lower[best_i] - 5e-7;
  const ValidationReport ok = ValidateTrajectory(Context(), X, d.dt);
  EXPECT_NE(ok.kind, ViolationKind::kJointLimit) << ok.message;
}

TEST(Validator, NanIsInvalidInput) {
  const DoorFixture& d = Door();
  Eigen::MatrixXd X = d.X;
  X(4, 12) = std::numeric_limits<double>::quiet_NaN();
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.kind, ViolationKind::kInvalidInput);
  EXPECT_EQ(r.waypoint, 12);
  EXPECT_EQ(r.dof, 4);
  EXPECT_THAT(r.message, HasSubstr("not finite"));
  // Sizes and dt.
  EXPECT_EQ(ValidateTrajectory(Context(), d.X.topRows(5), d.dt).kind, ViolationKind::kInvalidInput);
  EXPECT_EQ(ValidateTrajectory(Context(), d.X, 0.0).kind, ViolationKind::kInvalidInput);
  EXPECT_EQ(ValidateTrajectory(Context(), d.X, std::nan("")).kind, ViolationKind::kInvalidInput);
  EXPECT_EQ(ValidateTrajectory(Context(), Eigen::MatrixXd(d.X.rows(), 0), d.dt).kind,
            ViolationKind::kInvalidInput);
  EXPECT_EQ(ValidateTrajectory(ValidationContext{}, d.X, d.dt).kind, ViolationKind::kInvalidInput);
}

TEST(Validator, WaypointMovedIntoAnObstacle) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  const int k = 10;
  // A 10 × 10 × 20 cm box to the right of the chassis at waypoint k, level
  // with its top plate (base_link: chassis body 0.72 × 0.4 × 0.26 m at
  // z = 0.23, top plate 0.72 × 0.61 × 0.02 m at z = 0.37).
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, d.X.col(k), vkc.X_W_robot_root);
  const Eigen::Isometry3d X_WBase = data.X_WL[vkc.model.LinkIndex("base_link")];
  const Eigen::Vector3d right = -X_WBase.linear().col(1);
  // The box beside the chassis at waypoint k, pushed out until every
  // waypoint of the untouched trajectory clears it by 2 cm (independent FCL
  // distance; the base turns a little while the door opens).
  ValidationContextOptions o;
  o.check_self = false;
  collision::CollisionWorld world;
  std::optional<ValidationContext> found;
  for (double offset = 0.04; offset < 0.5 && !found; offset += 0.02) {
    world = FarBoxWorld();
    Eigen::Isometry3d X_WBox = X_WBase;
    X_WBox.translation() = X_WBase * Eigen::Vector3d(0.0, -(0.305 + offset + 0.05), 0.3);
    world.AddBox("side_box", {0.1, 0.1, 0.2}, X_WBox);
    ASSERT_OK_AND_ASSIGN(ValidationContext ctx, MakeValidationContext(vkc, &d.s.robot, &world, o));
    bool clear = true;
    for (int t = 0; t < kWaypoints && clear; ++t)
      clear = ctx.checker->WorldDistance(d.X.col(t), data).distance > 0.02;
    if (clear) found = std::move(ctx);
  }
  ASSERT_TRUE(found.has_value());
  const ValidationContext& ctx = *found;
  const double clearance = ctx.checker->WorldDistance(d.X.col(k), data).distance;
  {
    const collision::DistanceResult dr = ctx.checker->WorldDistance(d.X.col(k), data);
    std::cout << "[ info ] side box clearance at waypoint " << k << ": " << clearance << " m ("
              << dr.pair.link_a_name << " " << dr.pair.geometry_a << " vs " << dr.pair.name_b
              << ")\n";
  }
  ASSERT_TRUE(ValidateTrajectory(ctx, d.X, d.dt).valid);
  // Move the base to the right at waypoint k by the clearance + 3 cm: the
  // top plate then overlaps the box.
  const double shift = clearance + 0.03;
  Eigen::MatrixXd X = d.X;
  X(Dof(vkc, "base_x"), k) += shift * right.x();
  X(Dof(vkc, "base_y"), k) += shift * right.y();
  // Slow time (10 × dt) so that the displaced waypoint keeps within the
  // base's velocity limit: the collision is the first violation.
  const ValidationReport r = ValidateTrajectory(ctx, X, 10 * d.dt);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
  EXPECT_EQ(r.waypoint, k);
  EXPECT_THAT(r.links, Contains("side_box"));
  EXPECT_THAT(r.links, Contains("base_link"));
  EXPECT_NEAR(r.max_position_drift, shift, 1e-9);  // drift maxima regardless of the verdict
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, ContinuousCheckCatchesAThinWallBetweenFreeWaypoints) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  // Two waypoints (door at 0 and 1 rad), far apart in time so no limit
  // matters; a 2 cm plate where the TCP passes halfway along the straight
  // joint-space segment, normal to its motion there.
  Eigen::MatrixXd X(vkc.num_dofs(), 2);
  X << d.X.col(0), d.X.col(kWaypoints - 1);
  Data data(vkc.model);
  auto tcp = [&](double tau) {
    ForwardKinematics(vkc.model, data, X.col(0) + tau * (X.col(1) - X.col(0)), vkc.X_W_robot_root);
    return Eigen::Vector3d(data.X_WL[vkc.end_effector_link].translation());
  };
  const Eigen::Vector3d p_mid = tcp(0.5), dir = (tcp(0.55) - tcp(0.45)).normalized();
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), dir).toRotationMatrix();
  X_WP.translation() = p_mid;
  collision::CollisionWorld world = FarBoxWorld();
  world.AddBox("thin_plate", {0.02, 0.08, 0.08}, X_WP);
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx, MakeValidationContext(vkc, &d.s.robot, &world));
  ValidationOptions o;
  o.max_position_drift = 1e-3;
  // Both waypoints are free (independent FCL distance), the segment without
  // the plate is free too.
  EXPECT_GT(ctx.checker->WorldDistance(X.col(0), data).distance, 0.02);
  EXPECT_GT(ctx.checker->WorldDistance(X.col(1), data).distance, 0.02);
  EXPECT_TRUE(ValidateTrajectory(Context(), X, 100.0, o).valid)
      << ValidateTrajectory(Context(), X, 100.0, o).message;
  const ValidationReport r = ValidateTrajectory(ctx, X, 100.0, o);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
  EXPECT_EQ(r.waypoint, 0);
  EXPECT_GT(r.tau, 0.0);
  EXPECT_LT(r.tau, 1.0);
  EXPECT_THAT(r.links, Contains("thin_plate"));
  EXPECT_THAT(r.message, HasSubstr("between waypoints 0 and 1"));
  std::cout << "[ info ] " << r.message << "\n";
  // Without the motion check there is nothing to find.
  ValidationOptions off = o;
  off.check_collision = false;
  EXPECT_TRUE(ValidateTrajectory(ctx, X, 100.0, off).valid);
}

TEST(Validator, ArmFoldedIntoTheBase) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  // Arm turned to the back (joint 1), shoulder and elbow folded: the hand
  // goes down into the chassis behind the arm mount (found with a separate
  // FK of the URDF; checked below).
  Eigen::VectorXd x = d.X.col(0);
  x[Dof(vkc, "panda_joint1")] = 2.8;
  x[Dof(vkc, "panda_joint2")] = 1.2;
  x[Dof(vkc, "panda_joint3")] = 0.0;
  x[Dof(vkc, "panda_joint4")] = -2.0;
  x[Dof(vkc, "panda_joint5")] = 0.0;
  x[Dof(vkc, "panda_joint6")] = 2.0;
  // Independent: the hand origin lies inside the chassis volume (base_link
  // frame: chassis body |x| ≤ 0.36, |y| ≤ 0.2, z ∈ [0.1, 0.36]; top plate
  // |y| ≤ 0.305, z ∈ [0.36, 0.38]).
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
  const Eigen::Vector3d p = data.X_WL[vkc.model.LinkIndex("base_link")].inverse() *
                            data.X_WL[vkc.model.LinkIndex("panda_hand")].translation();
  std::cout << "[ info ] hand in base_link: " << p.transpose() << "\n";
  ASSERT_LT(std::abs(p.x()), 0.36);
  ASSERT_LT(std::abs(p.y()), 0.2);
  ASSERT_GT(p.z(), 0.1);
  ASSERT_LT(p.z(), 0.38);
  Eigen::MatrixXd X = d.X;
  const int k = 4;
  X.col(k) = x;
  ValidationOptions o;  // the fold also breaks the chain; collision is named first
  const ValidationReport r = ValidateTrajectory(Context(), X, 1000.0, o);
  EXPECT_EQ(r.kind, ViolationKind::kSelfCollision) << r.message;
  EXPECT_EQ(r.waypoint, k);
  EXPECT_THAT(r.links, Contains("base_link"));
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, GraspContactIsMaskedAndOnlyThere) {
  const DoorFixture& d = Door();
  const ValidationContext& ctx = Context();
  const Vkc& vkc = *d.s.vkc;
  // Every masked grasp pair pairs a link rigidly attached to the hand with an
  // object link, and really touches at the grasp: with the mask minus the
  // grasp pairs the start configuration is in self-collision.
  std::set<std::pair<int, int>> grasp;
  for (const std::string& p : ctx.grasp_pairs) {
    const auto bar = p.find('|');
    ASSERT_NE(bar, std::string::npos);
    const int a = vkc.model.LinkIndex(p.substr(0, bar)), b = vkc.model.LinkIndex(p.substr(bar + 1));
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_TRUE(ctx.self_mask.ignored(a, b));
    grasp.insert({std::min(a, b), std::max(a, b)});
  }
  if (!grasp.empty()) {
    collision::LinkPairMask without(vkc.model.num_links);
    for (int a = 0; a < vkc.model.num_links; ++a) {
      for (int b = a + 1; b < vkc.model.num_links; ++b) {
        if (ctx.self_mask.ignored(a, b) && !grasp.contains({a, b}))
          without.Ignore(a, b, ctx.self_mask.reason(a, b));
      }
    }
    ASSERT_OK_AND_ASSIGN(const collision::ExactChecker unmasked,
                         collision::ExactChecker::Create(vkc.tree, vkc.model, {}, &without));
    Data data(vkc.model);
    const collision::CheckResult c =
        unmasked.CheckSelf(d.X.col(0), data);  // door at its build-time angle
    ASSERT_TRUE(c.in_collision);
    EXPECT_TRUE(grasp.contains(
        {std::min(c.pair.link_a, c.pair.link_b), std::max(c.pair.link_a, c.pair.link_b)}));
  }
  // Robot–object pairs off the grasp are checked: the forearm vs the door and
  // the chassis vs the carcass.
  for (const auto& [ra, ob] : {std::pair<std::string, std::string>{"panda_link5", "door"},
                               {"base_link", "cabinet_body"},
                               {"panda_link6", "door"}}) {
    const int a = vkc.model.LinkIndex(ra), b = vkc.model.LinkIndex(ob);
    ASSERT_GE(a, 0) << ra;
    ASSERT_GE(b, 0) << ob;
    EXPECT_FALSE(ctx.self_mask.ignored(a, b)) << ra << " " << ob;
  }
  // Door vs carcass (one hinge apart) and the hand's own links are adjacent.
  EXPECT_TRUE(
      ctx.self_mask.ignored(vkc.model.LinkIndex("door"), vkc.model.LinkIndex("cabinet_body")));
  EXPECT_TRUE(ctx.self_mask.ignored(vkc.model.LinkIndex("panda_hand"),
                                    vkc.model.LinkIndex("panda_leftfinger")));
}

TEST(Validator, PlanarConstraintIgnoresPlanarMotion) {
  const DoorFixture& d = Door();
  ASSERT_OK_AND_ASSIGN(const Vkc planar,
                       VariantVkc(d.s, FrontCenterGrasp(d.s), ChainConstraint::kPlanar));
  ASSERT_EQ(planar.num_dofs(), d.s.vkc->num_dofs());
  ValidationContextOptions o;
  o.check_self = false;
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(planar, &d.s.robot, nullptr, o));
  EXPECT_TRUE(ValidateTrajectory(ctx, d.X, d.dt, ValidationOptions::Strict()).valid);
  // Turning the arm about the vertical (joint 1) moves the carcass in the
  // plane only: fine for kPlanar, a drift for kFixed.
  Eigen::MatrixXd X = d.X;
  X(Dof(planar, "panda_joint1"), 6) += 0.05;
  EXPECT_TRUE(ValidateTrajectory(ctx, X, d.dt, ValidationOptions::Strict()).valid)
      << ValidateTrajectory(ctx, X, d.dt, ValidationOptions::Strict()).message;
  EXPECT_EQ(ValidateTrajectory(Context(), X, d.dt, ValidationOptions::Strict()).kind,
            ViolationKind::kChainDrift);
  // The shoulder (joint 2) lifts/tilts it: kPlanarDrift with d = |Δz| by FK.
  Eigen::MatrixXd Y = d.X;
  Y(Dof(planar, "panda_joint2"), 6) += 0.05;
  const ValidationReport r = ValidateTrajectory(ctx, Y, d.dt, ValidationOptions::Strict());
  EXPECT_EQ(r.kind, ViolationKind::kPlanarDrift) << r.message;
  EXPECT_EQ(r.waypoint, 6);
  Data data(planar.model);
  ForwardKinematics(planar.model, data, Y.col(6), planar.X_W_robot_root);
  const Eigen::Isometry3d X_WF =
      ObjectLinkPose(planar, data, planar.ObjectLinkIndex(d.s.object.fixed_link));
  const double dz = std::abs(X_WF.translation().z() - d.s.X_WO.translation().z());
  const double tilt =
      std::acos(std::clamp(X_WF.linear().col(2).dot(d.s.X_WO.linear().col(2)), -1.0, 1.0));
  // The grasp is tested first: the hand would have to follow the object back
  // into its plane (a tilt about F's origin moves the handle by its lever arm).
  EXPECT_NEAR(r.magnitude, r.max_grasp_position_drift, 1e-12);
  EXPECT_GT(r.max_grasp_position_drift, 1e-3);
  EXPECT_THAT(r.links, Contains(d.s.object.handle_link));
  EXPECT_NEAR(r.max_grasp_rotation_drift, tilt, 1e-9);
  EXPECT_NEAR(r.max_position_drift, dz, 1e-9);
  EXPECT_NEAR(r.max_rotation_drift, tilt, 1e-9);
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, OffsetGraspTouchesTheHandleAndIsMasked) {
  const DoorFixture& d = Door();
  // The TCP 4 cm along its closing axis y: one finger pad (±0.04 m) now sits
  // on the handle bar. The grasp rule must find that pair and mask it.
  Eigen::Isometry3d X_HE = FrontCenterGrasp(d.s);
  X_HE = X_HE * Eigen::Translation3d(0.0, 0.04, 0.0);
  ASSERT_OK_AND_ASSIGN(const Vkc offset, VariantVkc(d.s, X_HE, ChainConstraint::kFixed));
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(offset, &d.s.robot, nullptr));
  std::cout << "[ info ] offset grasp pairs masked:";
  for (const std::string& p : ctx.grasp_pairs) std::cout << " " << p;
  std::cout << "\n";
  ASSERT_FALSE(ctx.grasp_pairs.empty());
  std::set<std::pair<int, int>> grasp;
  for (const std::string& p : ctx.grasp_pairs) {
    const auto bar = p.find('|');
    const int a = offset.model.LinkIndex(p.substr(0, bar)),
              b = offset.model.LinkIndex(p.substr(bar + 1));
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_THAT(p.substr(0, bar), HasSubstr("finger"));
    grasp.insert({std::min(a, b), std::max(a, b)});
  }
  // Independent: without the grasp pairs the same geometry is in contact
  // (a checker with only the finger/handle pair enabled, a configuration
  // where nothing else touches).
  const Eigen::VectorXd x = d.X.col(0);
  for (const auto& [a, b] : grasp) {
    collision::LinkPairMask only(offset.model.num_links);
    collision::ExactCheckerOptions po;
    for (int l = 0; l < offset.model.num_links; ++l) {
      if (l != a && l != b) po.exclude_links.push_back(offset.model.link_names[l]);
    }
    ASSERT_OK_AND_ASSIGN(const collision::ExactChecker pair,
                         collision::ExactChecker::Create(offset.tree, offset.model, {}, &only, po));
    Data data(offset.model);
    EXPECT_TRUE(pair.CheckSelf(x, data).in_collision)
        << offset.model.link_names[a] << " " << offset.model.link_names[b];
  }
  // With the mask the trajectory is not reported for it (drift ignored: this
  // VKC's chain is not closed by the door trajectory).
  ValidationOptions loose;
  loose.max_position_drift = loose.max_rotation_drift = 100.0;
  const ValidationReport r = ValidateTrajectory(ctx, d.X.leftCols(1), d.dt, loose);
  EXPECT_TRUE(r.valid) << r.message;
}

TEST(Validator, ConcurrentValidationsAgree) {
  const DoorFixture& d = Door();
  Eigen::MatrixXd X = d.X;
  X(Dof(*d.s.vkc, "base_x"), 12) += 0.02;
  const ValidationReport ref = ValidateTrajectory(Context(), X, d.dt);
  std::vector<ValidationReport> out(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { out[i] = ValidateTrajectory(Context(), X, d.dt); });
  for (std::thread& t : threads) t.join();
  for (const ValidationReport& r : out) {
    EXPECT_EQ(r.kind, ref.kind);
    EXPECT_EQ(r.waypoint, ref.waypoint);
    EXPECT_EQ(r.magnitude, ref.magnitude);
    EXPECT_EQ(r.message, ref.message);
  }
  EXPECT_EQ(ref.kind, ViolationKind::kChainDrift);
  EXPECT_EQ(ref.waypoint, 12);
}

TEST(Validator, AlwaysTouchingPairsAreMasked) {
  // summit_franka's panda_link5 joint-6 housing overlaps panda_link7's
  // flange disc in every configuration: masked as always colliding; with the
  // rule off the untouched trajectory is (wrongly) in self-collision.
  const DoorFixture& d = Door();
  std::cout << "[ info ] always-colliding pairs:";
  for (const std::string& p : Context().always_colliding_pairs) std::cout << " " << p;
  std::cout << "\n";
  EXPECT_THAT(Context().always_colliding_pairs, Contains("panda_link5|panda_link7"));
  ValidationContextOptions o;
  o.always_colliding_samples = 0;
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(*d.s.vkc, &d.s.robot, nullptr, o));
  const ValidationReport r = ValidateTrajectory(ctx, d.X, d.dt);
  EXPECT_EQ(r.kind, ViolationKind::kSelfCollision);
  EXPECT_EQ(r.waypoint, 0);
}

TEST(Validator, WheelsRestingOnTheFloor) {
  // The wheels (radius 0.127 m at z = 0.127) are tangent to a floor whose
  // top face is z = 0: FCL's box–cylinder test does not count that as a
  // contact, so a kitchen floor needs no special case. A floor 1 mm higher
  // sinks the wheels into it.
  const DoorFixture& d = Door();
  ValidationContextOptions o;
  o.check_self = false;
  for (const double top : {0.0, 0.001}) {
    collision::CollisionWorld world;
    world.AddBox("floor", {6.0, 6.0, 0.05}, At(0.0, 0.0, top - 0.025));
    ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                         MakeValidationContext(*d.s.vkc, &d.s.robot, &world, o));
    const ValidationReport r = ValidateTrajectory(ctx, d.X, d.dt);
    std::cout << "[ info ] floor top at z = " << top << ": " << r.message << "\n";
    if (top == 0.0) {
      EXPECT_TRUE(r.valid) << r.message;
    } else {
      EXPECT_EQ(r.kind, ViolationKind::kWorldCollision);
      EXPECT_EQ(r.waypoint, 0);
      EXPECT_THAT(r.links, Contains("floor"));
      EXPECT_THAT(r.links[0], HasSubstr("wheel"));
      EXPECT_NEAR(r.magnitude, 0.001, 2e-4);
    }
  }
}

double LowestPointZ(const Vkc& vkc, const Data& data, int l) {
  return testing::LowestPointZ(vkc, data, l, testing::MeshGeometry::kFail);
}

collision::CollisionWorld FloorWorld(double top) {
  collision::CollisionWorld world;
  world.AddBox("floor", {6.0, 6.0, 0.05}, At(0.0, 0.0, top - 0.025));
  return world;
}

TEST(Validator, FloorRestingLinksAreTheBaseBody) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  const std::vector<std::string> links = FloorRestingLinks(vkc);
  std::cout << "[ info ] floor-resting links:";
  for (const std::string& l : links) std::cout << " " << l;
  std::cout << "\n";
  EXPECT_THAT(links, Contains("base_link"));
  for (const char* w : {"front_left_wheel_link", "front_right_wheel_link", "rear_left_wheel_link",
                        "rear_right_wheel_link"}) {
    EXPECT_THAT(links, Contains(w));
  }
  // Independently: no link beyond a movable arm or object joint.
  for (const std::string& name : links) {
    for (int l = vkc.model.LinkIndex(name); l >= 0; l = vkc.model.parent[l]) {
      const int dof = vkc.model.dof_of_link[l];
      EXPECT_TRUE(dof < 0 || vkc.dofs[dof].part == VkcDof::Part::kBase)
          << name << " moves with " << vkc.model.dof_names[dof];
    }
  }
  for (const char* arm : {"panda_link1", "panda_link7", "panda_hand", "panda_leftfinger"}) {
    EXPECT_THAT(links, ::testing::Not(Contains(arm)));
  }
  for (const VkcObjectLink& o : vkc.object_links)
    EXPECT_THAT(links, ::testing::Not(Contains(vkc.model.link_names[o.link])));
  // A pushed (kPlanar) object's body slides on the floor: excused; carried
  // (kFree): not.
  ASSERT_OK_AND_ASSIGN(const Vkc planar,
                       VariantVkc(d.s, FrontCenterGrasp(d.s), ChainConstraint::kPlanar));
  EXPECT_THAT(FloorRestingLinks(planar), Contains(planar.model.link_names[planar.fixed_link]));
  ASSERT_OK_AND_ASSIGN(const Vkc carried,
                       VariantVkc(d.s, FrontCenterGrasp(d.s), ChainConstraint::kFree));
  EXPECT_THAT(FloorRestingLinks(carried),
              ::testing::Not(Contains(carried.model.link_names[carried.fixed_link])));
}

TEST(Validator, BaseSunkIntoTheFloorIsExcused) {
  // A floor named as floor_elements excuses the floor-resting links: the
  // wheels sunk 1 mm (which WheelsRestingOnTheFloor reports without the
  // option) pass, and only the base links are excused (checked below).
  const DoorFixture& d = Door();
  ValidationContextOptions o;
  o.check_self = false;
  o.floor_elements = {"floor"};
  const collision::CollisionWorld world = FloorWorld(0.001);
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(*d.s.vkc, &d.s.robot, &world, o));
  ASSERT_NE(ctx.floor_checker, nullptr);
  EXPECT_EQ(ctx.floor_excused_links, FloorRestingLinks(*d.s.vkc));
  const ValidationReport r = ValidateTrajectory(ctx, d.X, d.dt);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_TRUE(r.world_collision_checked);
  o.floor_elements = {"no_such_floor"};
  EXPECT_THAT(MakeValidationContext(*d.s.vkc, &d.s.robot, &world, o),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'no_such_floor'")));
}

// The door fixture's waypoint `k` with the arm stretched forward and down
// (panda_joint2 bisected) until the hand's lowest point (LowestPointZ over
// panda_hand and the fingers) is at z = hand_z, every other non-base link
// staying above z = 1 cm. nullopt when the scan finds no such pose.
std::optional<Eigen::VectorXd> HandDownAt(const DoorFixture& d, int k, double hand_z,
                                          const std::vector<double>& joint6 = {1.2, 1.6, 2.0,
                                                                               2.4}) {
  const Vkc& vkc = *d.s.vkc;
  const std::vector<std::string> resting = FloorRestingLinks(vkc);
  const std::set<std::string> hand = {"panda_hand", "panda_leftfinger", "panda_rightfinger"};
  Data data(vkc.model);
  Eigen::VectorXd x = d.X.col(k);
  x[Dof(vkc, "panda_joint1")] = 0.0;
  x[Dof(vkc, "panda_joint3")] = 0.0;
  x[Dof(vkc, "panda_joint5")] = 0.0;
  x[Dof(vkc, "panda_joint7")] = 0.785;
  const int j2 = Dof(vkc, "panda_joint2"), j4 = Dof(vkc, "panda_joint4"),
            j6 = Dof(vkc, "panda_joint6");
  // (lowest hand z, lowest other z).
  auto lowest = [&](const Eigen::VectorXd& q) {
    ForwardKinematics(vkc.model, data, q, vkc.X_W_robot_root);
    double h = std::numeric_limits<double>::infinity(), o = h;
    for (int l = 0; l < vkc.model.num_links; ++l) {
      const std::string& name = vkc.model.link_names[l];
      if (std::find(resting.begin(), resting.end(), name) != resting.end()) continue;
      if (vkc.ObjectLinkIndex(name) >= 0 || vkc.model.LinkIndex(name) == vkc.fixed_link) continue;
      (hand.contains(name) ? h : o) =
          std::min(hand.contains(name) ? h : o, LowestPointZ(vkc, data, l));
    }
    return std::pair{h, o};
  };
  for (const double q4 : {-0.6, -1.0, -1.4, -1.8}) {
    for (const double q6 : joint6) {
      x[j4] = q4;
      x[j6] = q6;
      double lo = 0.0;
      x[j2] = lo;
      if (lowest(x).first <= hand_z) continue;
      for (double hi = 0.05; hi <= vkc.model.upper[j2]; hi += 0.05) {
        x[j2] = hi;
        if (lowest(x).first > hand_z) {
          lo = hi;
          continue;
        }
        for (int it = 0; it < 60; ++it) {
          x[j2] = 0.5 * (lo + hi);
          (lowest(x).first > hand_z ? lo : hi) = x[j2];
        }
        x[j2] = hi;
        const auto [h, o] = lowest(x);
        if (std::abs(h - hand_z) < 1e-6 && o > 0.01) return x;
        break;
      }
    }
  }
  return std::nullopt;
}

TEST(Validator, HandTwoCentimetresBelowTheFloor) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  const int k = 7;
  const std::optional<Eigen::VectorXd> x = HandDownAt(d, k, -0.02);
  ASSERT_TRUE(x.has_value()) << "no arm pose puts the hand 2 cm below the floor";
  std::cout << "[ info ] hand 2 cm down: panda_joint2 = " << (*x)[Dof(vkc, "panda_joint2")]
            << ", joint4 = " << (*x)[Dof(vkc, "panda_joint4")]
            << ", joint6 = " << (*x)[Dof(vkc, "panda_joint6")] << "\n";
  Eigen::MatrixXd X = d.X;
  X.col(k) = *x;
  ValidationOptions vo;  // the pose also breaks the chain; collision is named first
  ValidationContextOptions o;
  o.check_self = false;
  o.floor_elements = {"floor"};
  const collision::CollisionWorld world = FloorWorld(0.0);
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(vkc, &d.s.robot, &world, o));
  EXPECT_TRUE(
      ValidateTrajectory(ctx, d.X, d.dt).valid);  // the untouched trajectory, base on the floor
  const ValidationReport r = ValidateTrajectory(ctx, X, 1000.0, vo);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
  EXPECT_EQ(r.waypoint, k);
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_THAT(r.links[0], ::testing::AnyOf("panda_hand", "panda_leftfinger", "panda_rightfinger"));
  EXPECT_EQ(r.links[1], "floor");
  EXPECT_NEAR(r.magnitude, 0.02, 2e-3);
  std::cout << "[ info ] " << r.message << "\n";
  // 1 cm above the floor the robot is free. (The open chain drags the door
  // and its handle along with the hand: excuse the object links here.)
  const std::optional<Eigen::VectorXd> above = HandDownAt(d, k, 0.01);
  ASSERT_TRUE(above.has_value());
  X.col(k) = *above;
  for (const VkcObjectLink& l : vkc.object_links)
    o.floor_excused_links.push_back(vkc.model.link_names[l.link]);
  ASSERT_OK_AND_ASSIGN(const ValidationContext robot_only,
                       MakeValidationContext(vkc, &d.s.robot, &world, o));
  const ValidationReport a = ValidateTrajectory(robot_only, X, 1000.0, vo);
  EXPECT_NE(a.kind, ViolationKind::kWorldCollision) << a.message;
}

TEST(Validator, HandSweepsThroughTheFloorBetweenFreeWaypoints) {
  // A dip pose P (hand 2 cm below the floor) where turning the wrist
  // (panda_joint6) by ±δ lifts the hand above the floor both ways: the
  // waypoints P ± δ e_6 are free, the straight segment between them passes
  // P (τ = ½). Found by a scan; the heights come from the lowest-point
  // reference, not from FCL.
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  const int k = 7, j6 = Dof(vkc, "panda_joint6");
  Data data(vkc.model);
  auto hand_low = [&](const Eigen::VectorXd& q) {
    ForwardKinematics(vkc.model, data, q, vkc.X_W_robot_root);
    double z = std::numeric_limits<double>::infinity();
    for (const char* h : {"panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
      z = std::min(z, LowestPointZ(vkc, data, vkc.model.LinkIndex(h)));
    }
    return z;
  };
  std::optional<Eigen::MatrixXd> X;
  for (double q6 = 0.0; q6 <= 3.7 && !X; q6 += 0.1) {
    const std::optional<Eigen::VectorXd> p = HandDownAt(d, k, -0.02, {q6});
    if (!p) continue;
    for (const double delta : {0.4, 0.6, 0.8}) {
      Eigen::VectorXd a = *p, b = *p;
      a[j6] -= delta;
      b[j6] += delta;
      if (a[j6] < vkc.model.lower[j6] || b[j6] > vkc.model.upper[j6]) continue;
      if (hand_low(a) > 0.01 && hand_low(b) > 0.01) {
        X = Eigen::MatrixXd(vkc.num_dofs(), 2);
        *X << a, b;
        std::cout << "[ info ] wrist sweep: joint6 " << a[j6] << " -> " << b[j6] << " through "
                  << (*p)[j6] << ", hand lowest " << hand_low(a) << " / " << hand_low(*p) << " / "
                  << hand_low(b) << " m\n";
        break;
      }
    }
  }
  ASSERT_TRUE(X.has_value()) << "no wrist sweep through the floor found";
  ValidationContextOptions o;
  o.check_self = false;
  o.floor_elements = {"floor"};
  // The open chain drags the door along with the hand: excuse the object
  // links, so only the robot meets the floor.
  for (const VkcObjectLink& l : vkc.object_links)
    o.floor_excused_links.push_back(vkc.model.link_names[l.link]);
  const collision::CollisionWorld world = FloorWorld(0.0);
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(vkc, &d.s.robot, &world, o));
  ValidationOptions vo;
  vo.max_position_drift = vo.max_rotation_drift = 1e3;  // the arm poses open the chain
  vo.check_limits = false;
  const ValidationReport r = ValidateTrajectory(ctx, *X, 1000.0, vo);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
  EXPECT_EQ(r.waypoint, 0);
  EXPECT_GT(r.tau, 0.0);
  EXPECT_LT(r.tau, 0.5 + 1e-9);
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_THAT(r.links[0], ::testing::AnyOf("panda_hand", "panda_leftfinger", "panda_rightfinger"));
  EXPECT_EQ(r.links[1], "floor");
  EXPECT_THAT(r.message, HasSubstr("between waypoints 0 and 1"));
  std::cout << "[ info ] " << r.message << "\n";
}

TEST(Validator, ContinuousYawWrapsInDifferences) {
  // base_yaw is continuous: adding 2π from waypoint 10 on is the same
  // motion (no velocity spike, same poses, the segment 9 → 10 is checked the
  // short way round).
  const DoorFixture& d = Door();
  const int yaw = Dof(*d.s.vkc, "base_yaw");
  ASSERT_EQ(d.s.vkc->model.dof_type[yaw], JointType::kContinuous);
  Eigen::MatrixXd X = d.X;
  X.row(yaw).rightCols(kWaypoints - 10).array() += 2 * std::numbers::pi;
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt, ValidationOptions::Strict());
  EXPECT_TRUE(r.valid) << r.message;
  // A prismatic DoF gets no such treatment: 2π on base_x is a jump.
  Eigen::MatrixXd Y = d.X;
  Y.row(Dof(*d.s.vkc, "base_x")).rightCols(kWaypoints - 10).array() += 2 * std::numbers::pi;
  const ValidationReport j = ValidateTrajectory(Context(), Y, d.dt, ValidationOptions::Strict());
  EXPECT_EQ(j.kind, ViolationKind::kVelocityLimit) << j.message;
  EXPECT_EQ(j.waypoint, 9);
}

TEST(Validator, UnknownLinksAreErrors) {
  const DoorFixture& d = Door();
  ValidationContextOptions o;
  o.world_excluded_links = {"no_such_link"};
  EXPECT_THAT(
      MakeValidationContext(*d.s.vkc, &d.s.robot, nullptr, o),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'no_such_link' is not a link")));
  ValidationContextOptions g;
  g.grasp_configuration = Eigen::VectorXd::Zero(3);
  EXPECT_THAT(MakeValidationContext(*d.s.vkc, &d.s.robot, nullptr, g),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("grasp_configuration")));
}

TEST(SceneCollisionWorld, KitchenBasic) {
  ASSERT_OK_AND_ASSIGN(
      const SceneDescription scene,
      LoadScene(::automoma::testing::ProjectFile("configs/scenes/kitchen_basic.yaml")));
  ASSERT_OK_AND_ASSIGN(const SceneCollisionWorld all, BuildCollisionWorld(scene));
  ASSERT_OK_AND_ASSIGN(const SceneCollisionWorld no_task,
                       BuildCollisionWorld(scene, {"wall_cabinet"}, {"floor"}));
  EXPECT_EQ(all.world.elements.size(), StaticShapes(scene).size());
  EXPECT_EQ(no_task.world.elements.size(), StaticShapes(scene, {"wall_cabinet", "floor"}).size());
  std::set<std::string> names;
  for (const collision::WorldElement& e : all.world.elements)
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
  EXPECT_TRUE(names.contains("floor"));
  EXPECT_TRUE(names.contains("table"));
  // The floor's world elements by tag (for floor_elements); none once excluded.
  EXPECT_EQ(all.ElementsTagged(scene, "floor"), std::vector<std::string>{"floor"});
  EXPECT_TRUE(no_task.ElementsTagged(scene, "floor").empty());
  ASSERT_EQ(all.scene_element.size(), all.world.elements.size());
  for (const collision::WorldElement& e : no_task.world.elements) {
    EXPECT_FALSE(e.name.starts_with("wall_cabinet")) << e.name;
    EXPECT_NE(e.name, "floor");
  }
  // The table cylinder where the file puts it.
  for (const collision::WorldElement& e : all.world.elements) {
    if (e.name != "table") continue;
    EXPECT_EQ(e.geometry.kind, Geometry::Kind::kCylinder);
    EXPECT_NEAR(e.geometry.radius, 0.4, 1e-12);
    EXPECT_LT((e.X_WG.translation() - Eigen::Vector3d(-1.2, -0.8, 0.375)).norm(), 1e-12);
  }
  EXPECT_THAT(BuildCollisionWorld(scene, {"no_such_element"}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no_such_element")));
}

// ---------------------------------------------------------------- issue #14

// 91 waypoints alternating base_x between ±1e6 m used to take 15 s of FCL
// sweeps (with a 1 s deadline): absurd coordinates are invalid input at
// once, whatever check_limits says, and nothing is swept.
TEST(Validator, AbsurdCoordinatesAreInvalidInputBeforeAnySweep) {
  const DoorFixture& d = Door();
  Eigen::MatrixXd X(d.X.rows(), 91);
  for (int t = 0; t < 91; ++t) {
    X.col(t) = d.X.col(0);
    X(0, t) = (t % 2 == 0 ? 1e6 : -1e6);
  }
  for (const bool check_limits : {true, false}) {
    ValidationOptions vo;
    vo.check_limits = check_limits;
    vo.max_position_drift = 1e7;  // the jumps open the chain: not the verdict wanted here
    vo.max_rotation_drift = 10;
    const ValidationReport r = ValidateTrajectory(Context(), X, d.dt, vo);
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.kind, ViolationKind::kInvalidInput) << r.message;
    EXPECT_EQ(r.waypoint, 0);
    EXPECT_EQ(r.dof, 0);
    EXPECT_EQ(r.poses_checked, 0);
    EXPECT_THAT(r.message, AllOf(HasSubstr("base_x"), HasSubstr("kMaxOutsideLimits")));
  }
  // Beyond a limit by less than the margin: an ordinary verdict (the
  // velocity into it, or the limit itself), not invalid input.
  X = d.X;
  X(0, 3) = d.s.vkc->model.upper[0] + 0.5 * limits::kMaxOutsideLimits;
  const ValidationReport near = ValidateTrajectory(Context(), X, d.dt);
  EXPECT_THAT(near.kind,
              ::testing::AnyOf(ViolationKind::kJointLimit, ViolationKind::kVelocityLimit))
      << near.message;
}

// With the scene's bounds in the context, a base standing more than
// kMaxOutsideBounds outside them is invalid input (a base within its own
// ±5 m limits, far from the scene).
TEST(Validator, ABaseFarOutsideTheSceneIsInvalidInput) {
  const DoorFixture& d = Door();
  const Vkc& vkc = *d.s.vkc;
  // The base DoFs live in the robot root frame R; the bounds are in W.
  Eigen::AlignedBox3d bounds_W;
  for (int t = 0; t < d.X.cols(); ++t) {
    bounds_W.extend(vkc.X_W_robot_root * Eigen::Vector3d(d.X(0, t), d.X(1, t), 0.0));
  }
  bounds_W.min() -= Eigen::Vector3d(0.5, 0.5, 0.05);
  bounds_W.max() += Eigen::Vector3d(0.5, 0.5, 2.5);
  ValidationContextOptions o;
  o.scene_bounds_W = bounds_W;
  static const collision::CollisionWorld world = FarBoxWorld();
  ASSERT_OK_AND_ASSIGN(const ValidationContext ctx,
                       MakeValidationContext(vkc, &d.s.robot, &world, o));
  const ValidationReport inside = ValidateTrajectory(ctx, d.X, d.dt);
  EXPECT_TRUE(inside.valid) << inside.message;  // inside: unchanged
  // The bounds as the validator sees them from R (their AABB there).
  Eigen::AlignedBox3d box_R;
  for (int c = 0; c < 8; ++c) {
    box_R.extend(vkc.X_W_robot_root.inverse() *
                 bounds_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  }
  Eigen::MatrixXd X = d.X;
  const double edge_R = box_R.max().y();
  X(1, 7) = edge_R + limits::kMaxOutsideBounds + 0.5;
  ASSERT_LE(X(1, 7), vkc.model.upper[1]);  // within the robot's own limits
  const ValidationReport r = ValidateTrajectory(ctx, X, d.dt);
  EXPECT_EQ(r.kind, ViolationKind::kInvalidInput) << r.message;
  EXPECT_EQ(r.waypoint, 7);
  EXPECT_EQ(r.dof, 1);
  EXPECT_THAT(r.message, AllOf(HasSubstr("base_y"), HasSubstr("kMaxOutsideBounds")));
  X(1, 7) = edge_R + 0.5 * limits::kMaxOutsideBounds;  // within the margin: a normal verdict
  EXPECT_NE(ValidateTrajectory(ctx, X, d.dt).kind, ViolationKind::kInvalidInput);
}

// A segment whose motion check would need more than kMaxMotionSubsteps
// poses is invalid input at its first waypoint; it was walked (100000 poses
// per checker, step-limited) before.
TEST(Validator, ASegmentNeedingTooManySubstepsIsInvalidInput) {
  const DoorFixture& d = Door();
  Eigen::MatrixXd X(d.X.rows(), 3);
  X.col(0) = X.col(1) = X.col(2) = d.X.col(0);
  X(0, 1) += 4.0;  // 4 m towards the cabinet (away from the far box), within ±5 m + margin
  ValidationOptions vo;
  vo.check_limits = false;
  vo.max_position_drift = vo.max_rotation_drift = 1e6;  // the chain opens: not this test
  vo.motion_resolution = 1e-5;                          // 4 m / 10 µm = 400000 poses
  const ValidationReport r = ValidateTrajectory(Context(), X, d.dt, vo);
  EXPECT_EQ(r.kind, ViolationKind::kInvalidInput) << r.message;
  EXPECT_EQ(r.waypoint, 0);
  EXPECT_THAT(r.message, HasSubstr("kMaxMotionSubsteps"));
  EXPECT_LT(r.poses_checked, 10);  // the two waypoints' static checks, no sweep
  vo.motion_resolution = 1e-2;     // 400 poses: swept as usual
  const ValidationReport swept = ValidateTrajectory(Context(), X, d.dt, vo);
  EXPECT_NE(swept.kind, ViolationKind::kInvalidInput) << swept.message;
  EXPECT_GT(swept.poses_checked, 400);
}

// The stop is polled inside a trajectory (per waypoint and segment): a long
// valid trajectory stops at its deadline with stop_reason set and no
// verdict; a cancelled stop before anything is checked; an unfired stop
// changes nothing.
TEST(Validator, TheStopIsPolledInsideATrajectory) {
  const DoorFixture& d = Door();
  const int T = static_cast<int>(d.X.cols());
  Eigen::MatrixXd X(d.X.rows(), 250 * (T - 1) + 1);  // the door opened and closed 125 times
  for (int c = 0; c < X.cols(); ++c) {
    const int k = c % (2 * (T - 1));
    X.col(c) = d.X.col(k < T ? k : 2 * (T - 1) - k);
  }
  ValidationOptions vo;
  vo.check_limits = false;  // the turnarounds spike the acceleration
  const auto t0 = std::chrono::steady_clock::now();
  const ValidationReport late =
      ValidateTrajectory(Context(), X, d.dt, vo, StopCondition{}.WithBudget(0.05));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(late.stop_reason, StopReason::kTimedOut) << late.message;
  EXPECT_FALSE(late.valid);
  EXPECT_EQ(late.kind, ViolationKind::kNone);
  EXPECT_LT(late.waypoint, X.cols() - 1);
  EXPECT_THAT(late.message, HasSubstr("deadline passed"));
  EXPECT_LT(elapsed, 2.0);  // 40× the deadline: generous, the full run takes seconds
  std::cout << "[ info ] " << late.message << " after " << elapsed << " s\n";

  const std::atomic<bool> cancelled{true};
  const ValidationReport stopped =
      ValidateTrajectory(Context(), X, d.dt, vo, StopCondition{}.WithFlag(&cancelled));
  EXPECT_EQ(stopped.stop_reason, StopReason::kCancelled);
  EXPECT_EQ(stopped.poses_checked, 0);

  const std::atomic<bool> never{false};
  const ValidationReport plain = ValidateTrajectory(Context(), d.X, d.dt);
  const ValidationReport watched = ValidateTrajectory(
      Context(), d.X, d.dt, {}, StopCondition{}.WithFlag(&never).WithBudget(600));
  EXPECT_EQ(watched.stop_reason, StopReason::kNone);
  EXPECT_EQ(watched.valid, plain.valid);
  EXPECT_EQ(watched.message, plain.message);
  EXPECT_EQ(watched.poses_checked, plain.poses_checked);
}

}  // namespace
}  // namespace automoma::validate
