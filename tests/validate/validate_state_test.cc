// validate::ValidateState and ValidateSegment on the project's summit_franka
// alone (a kFree VKC with a geometry-free payload on the TCP: the robot-only
// state [base x, y, yaw, 7 arm joints]) in a small room: a floor (named as a
// floor element, its top 1 mm above the wheels' bottom), a pillar and a thin
// wall. Each state and segment is checked three ways: by the function under
// test, by ValidateTrajectory on the same one- or two-column trajectory
// (same verdict, waypoint, magnitude, links, τ), and against an independent
// reference (FCL checkers built here from the world without the validator's
// context, joint limits read from the model, lowest points of the link
// geometry from FK alone).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "engine/ik/ik.h"
#include "engine/kinematics/robot.h"
#include "engine/validate/validator.h"
#include "engine/vkc/vkc.h"
#include "tests/common/assets.h"
#include "tests/common/lowest_point.h"
#include "tests/common/status_matchers.h"

namespace automoma::validate {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

struct Robot {
  std::shared_ptr<const RobotDescription> robot;
  std::shared_ptr<const Vkc> vkc;
  Eigen::VectorXd home;  // base at the origin, arm at retract
};

const Robot& Summit() {
  static const Robot* r = [] {
    auto robot = LoadRobotConfig(testing::ProjectFile("configs/robots/summit_franka.yaml"));
    EXPECT_TRUE(robot.ok()) << robot.status();
    if (!robot.ok()) return static_cast<Robot*>(nullptr);
    auto out = new Robot;
    out->robot = std::make_shared<const RobotDescription>(*std::move(robot));
    KinematicTree payload;
    payload.name = "payload";
    payload.root_link = "payload";
    payload.links.push_back(LinkDescription{"payload", {}, {}, std::nullopt});
    VkcTask task;
    task.grasp_link = "payload";
    task.constraint = ChainConstraint::kFree;
    VkcOptions vo;
    vo.object_prefix = "payload_";
    auto vkc = BuildVkc(MakeVkcRobot(*out->robot), payload, task, vo);
    EXPECT_TRUE(vkc.ok()) << vkc.status();
    out->vkc = std::make_shared<const Vkc>(*std::move(vkc));
    auto home = RobotVectorToVkc(*out->vkc, out->robot->model, out->robot->retract_config, 0.0);
    EXPECT_TRUE(home.ok()) << home.status();
    out->home = *home;
    return out;
  }();
  return *r;
}

int Dof(const std::string& name) {
  const int i = Summit().vkc->model.DofIndex(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

constexpr double kFloorTop = 0.001;  // wheels (radius 0.127 at z = 0.127) sunk 1 mm

collision::CollisionWorld Room(double floor_top = kFloorTop, double floor_thickness = 0.05) {
  collision::CollisionWorld w;
  w.AddBox("floor", {8.0, 8.0, floor_thickness}, At(0.0, 0.0, floor_top - 0.5 * floor_thickness));
  w.AddBox("pillar", {0.3, 0.3, 1.5}, At(2.0, 0.0, 0.75));
  w.AddBox("thin_wall", {0.05, 3.0, 1.5}, At(-2.0, 0.0, 0.75));
  return w;
}

absl::StatusOr<ValidationContext> RoomContext(const collision::CollisionWorld& world,
                                              bool floor_is_special = true) {
  ValidationContextOptions o;
  if (floor_is_special) o.floor_elements = {"floor"};
  return MakeValidationContext(*Summit().vkc, Summit().robot.get(), &world, o);
}

const ValidationContext& Context() {
  static const collision::CollisionWorld world = Room();
  static const ValidationContext* ctx = [] {
    auto c = RoomContext(world);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? new ValidationContext(*std::move(c)) : nullptr;
  }();
  return *ctx;
}

// The same verdict, field by field.
void ExpectSameVerdict(const ValidationReport& a, const ValidationReport& b) {
  EXPECT_EQ(a.valid, b.valid) << a.message << " | " << b.message;
  EXPECT_EQ(a.kind, b.kind) << a.message << " | " << b.message;
  EXPECT_EQ(a.waypoint, b.waypoint);
  EXPECT_EQ(a.magnitude, b.magnitude);
  EXPECT_EQ(a.dof, b.dof);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.links, b.links);
  EXPECT_EQ(a.world_collision_checked, b.world_collision_checked);
  EXPECT_EQ(a.self_collision_checked, b.self_collision_checked);
}

ValidationReport StateByTrajectory(const ValidationContext& ctx, const Eigen::VectorXd& x,
                                   const ValidationOptions& o = {}) {
  return ValidateTrajectory(ctx, Eigen::MatrixXd(x), 1.0, o);
}

// dt = 1000 s: no velocity or acceleration limit can matter.
ValidationReport SegmentByTrajectory(const ValidationContext& ctx, const Eigen::VectorXd& x0,
                                     const Eigen::VectorXd& x1, const ValidationOptions& o = {}) {
  Eigen::MatrixXd X(x0.size(), 2);
  X << x0, x1;
  return ValidateTrajectory(ctx, X, 1000.0, o);
}

// Independent FCL: every VKC link against `world` (no floor excuse, no
// exclusions), or self pairs under the given mask.
collision::ExactChecker WorldOnlyChecker(const collision::CollisionWorld& world) {
  collision::ExactCheckerOptions o;
  o.check_self = false;
  auto c =
      collision::ExactChecker::Create(Summit().vkc->tree, Summit().vkc->model, world, nullptr, o);
  EXPECT_TRUE(c.ok()) << c.status();
  return *std::move(c);
}

collision::CollisionWorld Only(const std::string& name, const collision::CollisionWorld& w) {
  collision::CollisionWorld out;
  for (const collision::WorldElement& e : w.elements) {
    if (e.name == name) out.elements.push_back(e);
  }
  return out;
}

TEST(ValidateState, FreeHomeAgreesWithTrajectory) {
  const ValidationContext& ctx = Context();
  Data data(Summit().vkc->model);
  const ValidationReport r = ValidateState(ctx, Summit().home, data);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.kind, ViolationKind::kNone);
  EXPECT_EQ(r.num_waypoints, 1);
  EXPECT_GE(r.poses_checked, 2);  // world, floor, self: each at least once
  EXPECT_THAT(r.message, HasSubstr("valid"));
  ExpectSameVerdict(r, StateByTrajectory(ctx, Summit().home));
  // The wheels are in the floor by 1 mm: FCL sees it, the floor rule excuses it.
  Data d2(Summit().vkc->model);
  const collision::CheckResult floor =
      WorldOnlyChecker(Only("floor", Room())).CheckWorld(Summit().home, d2);
  ASSERT_TRUE(floor.in_collision);
  EXPECT_THAT(ctx.floor_excused_links, Contains(floor.pair.link_a_name));
  // Without the floor rule the same state is a floor collision.
  const collision::CollisionWorld world = Room();
  ASSERT_OK_AND_ASSIGN(const ValidationContext plain, RoomContext(world, false));
  const ValidationReport p = ValidateState(plain, Summit().home, data);
  EXPECT_EQ(p.kind, ViolationKind::kWorldCollision) << p.message;
  EXPECT_THAT(p.links, Contains("floor"));
  EXPECT_NEAR(p.magnitude, kFloorTop, 2e-4);
  ExpectSameVerdict(p, StateByTrajectory(plain, Summit().home));
}

TEST(ValidateState, BaseInThePillar) {
  const ValidationContext& ctx = Context();
  Eigen::VectorXd x = Summit().home;
  x[Dof("base_x")] = 2.0;
  Data data(Summit().vkc->model);
  const collision::CheckResult ref = WorldOnlyChecker(Only("pillar", Room())).CheckWorld(x, data);
  ASSERT_TRUE(ref.in_collision);
  const ValidationReport r = ValidateState(ctx, x, data);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision);
  EXPECT_EQ(r.waypoint, 0);
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_EQ(r.links[1], "pillar");
  EXPECT_THAT(r.message, HasSubstr("pillar"));
  ExpectSameVerdict(r, StateByTrajectory(ctx, x));
  // check_collision off: only the limits are left, and the report says so.
  ValidationOptions o;
  o.check_collision = false;
  const ValidationReport off = ValidateState(ctx, x, data, o);
  EXPECT_TRUE(off.valid);
  EXPECT_FALSE(off.world_collision_checked);
  EXPECT_THAT(off.message, HasSubstr("not checked"));
  ExpectSameVerdict(off, StateByTrajectory(ctx, x, o));
}

TEST(ValidateState, JointLimits) {
  const ValidationContext& ctx = Context();
  const Model& model = Summit().vkc->model;
  const int j4 = Dof("panda_joint4");
  Data data(model);
  for (const double beyond : {0.1, -0.05}) {
    Eigen::VectorXd x = Summit().home;
    x[j4] = beyond > 0 ? model.upper[j4] + beyond : model.lower[j4] + beyond;
    const ValidationReport r = ValidateState(ctx, x, data);
    EXPECT_EQ(r.kind, ViolationKind::kJointLimit) << r.message;
    EXPECT_EQ(r.dof, j4);
    EXPECT_THAT(r.links, Contains("panda_joint4"));
    EXPECT_NEAR(r.magnitude, std::abs(beyond), 1e-12);
    ExpectSameVerdict(r, StateByTrajectory(ctx, x));
    ValidationOptions o;
    o.check_limits = false;  // the pose itself is free
    const ValidationReport off = ValidateState(ctx, x, data, o);
    EXPECT_NE(off.kind, ViolationKind::kJointLimit) << off.message;
    ExpectSameVerdict(off, StateByTrajectory(ctx, x, o));
  }
  // Within limit_tolerance of a limit: valid.
  Eigen::VectorXd x = Summit().home;
  x[j4] = model.upper[j4] + 0.5e-6;
  EXPECT_NE(ValidateState(ctx, x, data).kind, ViolationKind::kJointLimit);
}

TEST(ValidateState, SelfCollisionFoundByScan) {
  // Random arm poses (base at the origin, seeded) until an independent self
  // checker under the context's mask finds a contact and the world checker
  // none; the validator must name the same kind.
  const ValidationContext& ctx = Context();
  const Model& model = Summit().vkc->model;
  auto self = collision::ExactChecker::Create(Summit().vkc->tree, model, {}, &ctx.self_mask);
  ASSERT_TRUE(self.ok()) << self.status();
  const collision::ExactChecker world = WorldOnlyChecker(Only("pillar", Room()));
  std::mt19937_64 rng(11);
  Data data(model);
  int found = 0;
  for (int s = 0; s < 2000 && found < 5; ++s) {
    Eigen::VectorXd x = Summit().home;
    for (int d = 3; d < model.num_dofs; ++d) {
      x[d] = std::uniform_real_distribution<double>(model.lower[d], model.upper[d])(rng);
    }
    const collision::CheckResult ref = self->CheckSelf(x, data);
    if (!ref.in_collision || world.CheckWorld(x, data).in_collision) continue;
    const ValidationReport r = ValidateState(ctx, x, data);
    if (r.kind == ViolationKind::kWorldCollision) continue;  // an arm link in the floor first
    ++found;
    EXPECT_EQ(r.kind, ViolationKind::kSelfCollision) << r.message;
    ExpectSameVerdict(r, StateByTrajectory(ctx, x));
  }
  EXPECT_EQ(found, 5);
}

TEST(ValidateState, FloorExcusesOnlyTheBaseLinks) {
  // A floor raised to 1 cm above the lowest point of every link that is NOT
  // floor-resting (FK + geometry, no FCL): the base body is deep inside it
  // (excused), the lowest arm link is 1 cm in (reported, against the floor).
  const Vkc& vkc = *Summit().vkc;
  const std::vector<std::string> resting = FloorRestingLinks(vkc);
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, Summit().home, vkc.X_W_robot_root);
  double lowest = std::numeric_limits<double>::infinity();
  std::string lowest_link;
  for (int l = 0; l < vkc.model.num_links; ++l) {
    if (std::find(resting.begin(), resting.end(), vkc.model.link_names[l]) != resting.end())
      continue;
    const double z = testing::LowestPointZ(vkc, data, l, testing::MeshGeometry::kFail);
    if (z < lowest) {
      lowest = z;
      lowest_link = vkc.model.link_names[l];
    }
  }
  ASSERT_TRUE(std::isfinite(lowest));
  std::cout << "[ info ] lowest non-resting link " << lowest_link << " at z = " << lowest << "\n";
  for (const double depth : {0.01, -0.01}) {
    const collision::CollisionWorld world = Room(lowest + depth, 1.0);  // down to below the wheels
    ASSERT_OK_AND_ASSIGN(const ValidationContext ctx, RoomContext(world));
    const ValidationReport r = ValidateState(ctx, Summit().home, data);
    ExpectSameVerdict(r, StateByTrajectory(ctx, Summit().home));
    // Independently, the base is inside the raised floor either way.
    const collision::CheckResult base =
        WorldOnlyChecker(Only("floor", world)).CheckWorld(Summit().home, data);
    ASSERT_TRUE(base.in_collision);
    if (depth < 0) EXPECT_THAT(resting, Contains(base.pair.link_a_name));
    if (depth > 0) {
      EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
      ASSERT_EQ(r.links.size(), 2u);
      EXPECT_EQ(r.links[1], "floor");
      EXPECT_THAT(resting, Not(Contains(r.links[0])));
      EXPECT_NEAR(r.magnitude, depth, 2e-3);
    } else {
      EXPECT_TRUE(r.valid) << r.message;
    }
  }
}

TEST(ValidateState, InvalidInput) {
  const ValidationContext& ctx = Context();
  Data data(Summit().vkc->model);
  const ValidationReport size = ValidateState(ctx, Eigen::VectorXd::Zero(3), data);
  EXPECT_EQ(size.kind, ViolationKind::kInvalidInput);
  EXPECT_FALSE(size.valid);
  Eigen::VectorXd x = Summit().home;
  x[4] = std::numeric_limits<double>::quiet_NaN();
  const ValidationReport nan = ValidateState(ctx, x, data);
  EXPECT_EQ(nan.kind, ViolationKind::kInvalidInput);
  EXPECT_EQ(nan.dof, 4);
  // FK scratch of another model.
  Data other(Summit().robot->model);
  ASSERT_NE(Summit().robot->model.num_links, Summit().vkc->model.num_links);
  const ValidationReport bad = ValidateState(ctx, Summit().home, other);
  EXPECT_EQ(bad.kind, ViolationKind::kInvalidInput);
  EXPECT_THAT(bad.message, HasSubstr("Data"));
  ValidationOptions o;
  o.motion_resolution = 0.0;
  EXPECT_EQ(ValidateSegment(ctx, Summit().home, Summit().home, data, o).kind,
            ViolationKind::kInvalidInput);
  EXPECT_EQ(ValidateSegment(ctx, Summit().home, Eigen::VectorXd::Zero(2), data).kind,
            ViolationKind::kInvalidInput);
}

TEST(ValidateSegment, FreeSegment) {
  const ValidationContext& ctx = Context();
  Eigen::VectorXd x0 = Summit().home, x1 = Summit().home;
  x1[Dof("base_x")] = 0.5;
  x1[Dof("base_yaw")] = 0.3;
  x1[Dof("panda_joint1")] += 0.4;
  Data data(Summit().vkc->model);
  const ValidationReport r = ValidateSegment(ctx, x0, x1, data);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.num_waypoints, 2);
  EXPECT_GT(r.poses_checked, 6);  // the motion check walked samples between the ends
  ExpectSameVerdict(r, SegmentByTrajectory(ctx, x0, x1));
}

TEST(ValidateSegment, ThroughTheThinWallBetweenFreeEnds) {
  const ValidationContext& ctx = Context();
  Eigen::VectorXd x0 = Summit().home, x1 = Summit().home;
  x0[Dof("base_x")] = -1.2;
  x1[Dof("base_x")] = -3.2;
  Data data(Summit().vkc->model);
  ASSERT_TRUE(ValidateState(ctx, x0, data).valid);
  ASSERT_TRUE(ValidateState(ctx, x1, data).valid);
  collision::MotionCheckOptions mo;
  mo.resolution = 0.005;
  const collision::MotionCheckResult ref =
      WorldOnlyChecker(Only("thin_wall", Room())).CheckMotion(x0, x1, data, mo);
  ASSERT_TRUE(ref.in_collision);
  const ValidationReport r = ValidateSegment(ctx, x0, x1, data);
  EXPECT_EQ(r.kind, ViolationKind::kWorldCollision) << r.message;
  EXPECT_EQ(r.waypoint, 0);
  EXPECT_GT(r.tau, 0.0);
  EXPECT_LT(r.tau, 1.0);
  EXPECT_NEAR(r.tau, ref.tau, 0.02);  // two resolutions of the same first contact
  ASSERT_EQ(r.links.size(), 2u);
  EXPECT_EQ(r.links[1], "thin_wall");
  ExpectSameVerdict(r, SegmentByTrajectory(ctx, x0, x1));
}

TEST(ValidateSegment, EndpointViolationsAreNamedAtTheirEnd) {
  const ValidationContext& ctx = Context();
  const Model& model = Summit().vkc->model;
  Data data(model);
  const int j4 = Dof("panda_joint4");
  Eigen::VectorXd free = Summit().home, in_pillar = Summit().home, beyond = Summit().home;
  free[Dof("base_x")] = 1.0;
  in_pillar[Dof("base_x")] = 2.0;
  beyond[j4] = model.upper[j4] + 0.02;
  struct Case {
    const char* what;
    Eigen::VectorXd x0, x1;
    ViolationKind kind;
    int waypoint;
  };
  const std::vector<Case> cases = {
      {"end in the pillar", free, in_pillar, ViolationKind::kWorldCollision, 1},
      {"start in the pillar", in_pillar, free, ViolationKind::kWorldCollision, 0},
      {"end beyond a limit", Summit().home, beyond, ViolationKind::kJointLimit, 1},
      {"start beyond a limit", beyond, Summit().home, ViolationKind::kJointLimit, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const ValidationReport r = ValidateSegment(ctx, c.x0, c.x1, data);
    EXPECT_EQ(r.kind, c.kind) << r.message;
    EXPECT_EQ(r.waypoint, c.waypoint);
    EXPECT_EQ(r.tau, -1.0);  // not a motion violation
    ExpectSameVerdict(r, SegmentByTrajectory(ctx, c.x0, c.x1));
  }
}

TEST(ValidateSegment, ContinuousYawTurnsTheShortWay) {
  // Yaw 3.1 → −3.1 is 0.083 rad through ±π, not 6.2 rad the other way round:
  // the motion check walks as few poses as the raw short segment needs.
  const ValidationContext& ctx = Context();
  const int yaw = Dof("base_yaw");
  ASSERT_EQ(Summit().vkc->model.dof_type[yaw], JointType::kContinuous);
  Eigen::VectorXd x0 = Summit().home, x1 = Summit().home;
  x0[yaw] = 3.1;
  x1[yaw] = -3.1;
  Eigen::VectorXd x1_short = x0;
  x1_short[yaw] = 3.1 + std::remainder(-6.2, 2 * std::numbers::pi);
  Data data(Summit().vkc->model);
  const ValidationReport wrapped = ValidateSegment(ctx, x0, x1, data);
  const ValidationReport raw_short = ValidateSegment(ctx, x0, x1_short, data);
  // ExactChecker::CheckMotion itself is linear in the raw values: 6.2 rad.
  const collision::MotionCheckResult long_way = Context().checker->CheckMotion(x0, x1, data, {});
  EXPECT_TRUE(wrapped.valid) << wrapped.message;
  EXPECT_TRUE(raw_short.valid) << raw_short.message;
  EXPECT_EQ(wrapped.poses_checked, raw_short.poses_checked);
  EXPECT_LT(wrapped.poses_checked, long_way.num_steps);
  ExpectSameVerdict(wrapped, SegmentByTrajectory(ctx, x0, x1));
}

TEST(ValidateState, ConcurrentCallsAgree) {
  // One context, several threads, each with its own Data.
  const ValidationContext& ctx = Context();
  Eigen::VectorXd hit = Summit().home;
  hit[Dof("base_x")] = 2.0;
  std::vector<ValidationReport> out(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Data data(Summit().vkc->model);
      out[2 * t] = ValidateState(ctx, hit, data);
      out[2 * t + 1] = ValidateSegment(ctx, Summit().home, hit, data);
    });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 1; t < 4; ++t) {
    ExpectSameVerdict(out[0], out[2 * t]);
    ExpectSameVerdict(out[1], out[2 * t + 1]);
  }
  EXPECT_EQ(out[0].kind, ViolationKind::kWorldCollision);
  EXPECT_EQ(out[1].waypoint, 1);
}

}  // namespace
}  // namespace automoma::validate
