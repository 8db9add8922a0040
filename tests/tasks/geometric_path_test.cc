// tasks::PlanGeometricPath, ResamplePath and DensifyPath. The planner runs
// on the project's summit_franka alone (BuildFreeHandVkc: base x, y, yaw +
// 7 arm joints) around a wall that the straight segment hits, and on the
// shared Franka at the cluttered table (skipped without the assets). Every
// returned path is re-checked by collision::ExactChecker::CheckMotion on
// checkers built here from the world (not the planner's context), at a
// resolution 4× finer than the planner's, plus the joint limits read from
// the model. Resample and densify are checked against the polyline itself
// (vertices kept in order, points on segments, step bounds).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "engine/ik/ik.h"
#include "engine/tasks/free_hand_motion.h"
#include "engine/tasks/geometric_path.h"
#include "engine/validate/validator.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/ik/cluttered_table.h"
#include "tests/tasks/tasks_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kPlannerResolution = 0.01;  // m, the validation default
constexpr double kCheckResolution = 0.0025;  // m, the independent re-check

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A floor (top at z = 0: the wheels are tangent) and a 2 m wide wall across
// the base's straight way from x = 0 to x = 3.
collision::CollisionWorld WallWorld() {
  collision::CollisionWorld w;
  w.AddBox("floor", {12.0, 12.0, 0.05}, At(0.0, 0.0, -0.025));
  w.AddBox("wall", {0.2, 2.0, 1.5}, At(1.5, 0.0, 0.75));
  return w;
}

collision::CollisionWorld Without(const std::string& name, const collision::CollisionWorld& w,
                                  bool keep_only = false) {
  collision::CollisionWorld out;
  for (const collision::WorldElement& e : w.elements) {
    if ((e.name == name) == keep_only) out.elements.push_back(e);
  }
  return out;
}

// The independent re-check of a path: vertices within the limits (to the
// validator's tolerance), no continuous DoF turning by π or more in one
// segment (so the raw straight segment is the one the validator checks),
// and every segment free by CheckMotion at kCheckResolution on checkers
// built from `world` here: everything but the floor against every link
// plus self pairs under the context's mask, and the floor (when there is
// one) against every link but the floor-resting ones.
struct IndependentCheck {
  const Vkc* vkc = nullptr;
  std::unique_ptr<collision::ExactChecker> world_and_self, floor;

  static IndependentCheck Make(const Vkc& vkc, const collision::CollisionWorld& world,
                               const validate::ValidationContext& ctx, bool has_floor) {
    IndependentCheck c;
    c.vkc = &vkc;
    auto ws = collision::ExactChecker::Create(
        vkc.tree, vkc.model, has_floor ? Without("floor", world) : world, &ctx.self_mask);
    EXPECT_TRUE(ws.ok()) << ws.status();
    c.world_and_self = std::make_unique<collision::ExactChecker>(*std::move(ws));
    if (has_floor) {
      collision::ExactCheckerOptions o;
      o.check_self = false;
      o.exclude_links = validate::FloorRestingLinks(vkc);
      auto f = collision::ExactChecker::Create(vkc.tree, vkc.model, Without("floor", world, true),
                                               nullptr, o);
      EXPECT_TRUE(f.ok()) << f.status();
      c.floor = std::make_unique<collision::ExactChecker>(*std::move(f));
    }
    return c;
  }

  // "" when valid, else what is wrong.
  std::string Check(const Eigen::MatrixXd& path) const {
    const Model& m = vkc->model;
    if (path.rows() != m.num_dofs || path.cols() < 2) return "bad shape";
    for (int k = 0; k < path.cols(); ++k) {
      for (int d = 0; d < m.num_dofs; ++d) {
        if (path(d, k) < m.lower[d] - 1e-6 || path(d, k) > m.upper[d] + 1e-6) {
          return "vertex " + std::to_string(k) + " beyond the limits of " + m.dof_names[d];
        }
      }
    }
    Data data(m);
    collision::MotionCheckOptions mo;
    mo.resolution = kCheckResolution;
    for (int k = 0; k + 1 < path.cols(); ++k) {
      for (int d = 0; d < m.num_dofs; ++d) {
        if (m.dof_type[d] == JointType::kContinuous &&
            std::abs(path(d, k + 1) - path(d, k)) >= kPi) {
          return "segment " + std::to_string(k) + " turns " + m.dof_names[d] + " by ≥ π";
        }
      }
      for (const collision::ExactChecker* c : {world_and_self.get(), floor.get()}) {
        if (c == nullptr) continue;
        const collision::MotionCheckResult r =
            c->CheckMotion(path.col(k), path.col(k + 1), data, mo);
        if (r.step_limited) return "segment " + std::to_string(k) + " step-limited";
        if (r.in_collision) {
          return "segment " + std::to_string(k) + " collides at tau " + std::to_string(r.tau) +
                 ": " + r.contact.pair.link_a_name + " vs " + r.contact.pair.name_b;
        }
      }
    }
    return "";
  }
};

struct WallProblem {
  std::shared_ptr<const RobotDescription> robot;
  std::shared_ptr<const Vkc> vkc;
  collision::CollisionWorld world;
  validate::ValidationContext ctx;
  Eigen::VectorXd start, goal;
};

absl::StatusOr<validate::ValidationContext> FloorContext(
    const Vkc& vkc, const RobotDescription& robot, const collision::CollisionWorld& world,
    std::optional<Eigen::AlignedBox3d> bounds = {}) {
  validate::ValidationContextOptions o;
  o.floor_elements = {"floor"};
  o.scene_bounds_W = bounds;
  return validate::MakeValidationContext(vkc, &robot, &world, o);
}

const WallProblem& Wall() {
  static const WallProblem* p = [] {
    auto* out = new WallProblem;
    out->robot = test_util::SummitFranka();
    EXPECT_NE(out->robot, nullptr);
    auto vkc = BuildFreeHandVkc(*out->robot, Eigen::Isometry3d::Identity());
    EXPECT_TRUE(vkc.ok()) << vkc.status();
    out->vkc = *vkc;
    out->world = WallWorld();
    auto ctx = FloorContext(*out->vkc, *out->robot, out->world);
    EXPECT_TRUE(ctx.ok()) << ctx.status();
    out->ctx = *std::move(ctx);
    auto home = RobotVectorToVkc(*out->vkc, out->robot->model, out->robot->retract_config, 0.0);
    EXPECT_TRUE(home.ok()) << home.status();
    out->start = *home;
    out->goal = *home;
    out->goal[out->vkc->model.DofIndex("base_x")] = 3.0;
    return out;
  }();
  return *p;
}

GeometricPathOptions Options(uint64_t seed = 1) {
  GeometricPathOptions o;
  o.time_budget_s = 30.0;  // generous: the tests pin behaviour, not speed
  o.seed = seed;
  o.validation.motion_resolution = kPlannerResolution;
  return o;
}

TEST(PlanGeometricPath, AroundTheWall) {
  const WallProblem& w = Wall();
  Data data(w.vkc->model);
  // The problem: both ends free, the straight segment hits the wall.
  ASSERT_TRUE(validate::ValidateState(w.ctx, w.start, data).valid);
  ASSERT_TRUE(validate::ValidateState(w.ctx, w.goal, data).valid);
  const validate::ValidationReport straight =
      validate::ValidateSegment(w.ctx, w.start, w.goal, data);
  ASSERT_EQ(straight.kind, validate::ViolationKind::kWorldCollision) << straight.message;
  const IndependentCheck check = IndependentCheck::Make(*w.vkc, w.world, w.ctx, true);
  Eigen::MatrixXd line(w.start.size(), 2);
  line << w.start, w.goal;
  ASSERT_THAT(check.Check(line), HasSubstr("wall"));

  ASSERT_OK_AND_ASSIGN(const GeometricPath p, PlanGeometricPath(w.ctx, w.start, w.goal, Options()));
  std::cout << "[ info ] " << p.message << "\n";
  ASSERT_TRUE(p.ok) << p.message;
  ASSERT_GE(p.path.cols(), 3);        // not the straight line
  EXPECT_EQ(p.path.col(0), w.start);  // bit for bit
  EXPECT_EQ(p.path.col(p.path.cols() - 1), w.goal);
  EXPECT_EQ(check.Check(p.path), "");
  // It goes round the wall: some vertex has the base beyond the wall's end.
  const int y = w.vkc->model.DofIndex("base_y");
  EXPECT_GT(p.path.row(y).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT(p.solve_s, 0.0);
  EXPECT_GT(p.simplify_s, 0.0);
  // The path as waypoints passes the validator's own collision checks.
  validate::ValidationOptions vo;
  vo.check_limits = false;  // no timing here: velocities mean nothing
  EXPECT_TRUE(validate::ValidateTrajectory(w.ctx, p.path, 1.0, vo).valid);
}

TEST(PlanGeometricPath, UnsimplifiedPathIsValidAndLonger) {
  const WallProblem& w = Wall();
  GeometricPathOptions o = Options();
  o.simplify = false;
  ASSERT_OK_AND_ASSIGN(const GeometricPath raw, PlanGeometricPath(w.ctx, w.start, w.goal, o));
  ASSERT_OK_AND_ASSIGN(const GeometricPath simplified,
                       PlanGeometricPath(w.ctx, w.start, w.goal, Options()));
  ASSERT_TRUE(raw.ok && simplified.ok);
  EXPECT_EQ(raw.simplify_s, 0.0);
  const IndependentCheck check = IndependentCheck::Make(*w.vkc, w.world, w.ctx, true);
  EXPECT_EQ(check.Check(raw.path), "");
  auto length = [](const Eigen::MatrixXd& P) {
    double s = 0.0;
    for (int k = 0; k + 1 < P.cols(); ++k) s += (P.col(k + 1) - P.col(k)).norm();
    return s;
  };
  std::cout << "[ info ] length raw " << length(raw.path) << " (" << raw.path.cols()
            << " vertices), simplified " << length(simplified.path) << " ("
            << simplified.path.cols() << ")\n";
  EXPECT_LT(length(simplified.path), length(raw.path));
}

TEST(PlanGeometricPath, DeterministicPerSeedAndAcrossThreads) {
  const WallProblem& w = Wall();
  ASSERT_OK_AND_ASSIGN(const GeometricPath a,
                       PlanGeometricPath(w.ctx, w.start, w.goal, Options(5)));
  ASSERT_TRUE(a.ok) << a.message;
  // The same seed in two threads at once, and another seed.
  std::vector<absl::StatusOr<GeometricPath>> out(3, absl::UnknownError("not run"));
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back(
        [&, t] { out[t] = PlanGeometricPath(w.ctx, w.start, w.goal, Options(t < 2 ? 5 : 6)); });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < 3; ++t) {
    ASSERT_TRUE(out[t].ok()) << out[t].status();
    ASSERT_TRUE(out[t]->ok) << out[t]->message;
  }
  EXPECT_EQ(out[0]->path, a.path);
  EXPECT_EQ(out[1]->path, a.path);
  const bool same_shape = out[2]->path.cols() == a.path.cols();
  EXPECT_FALSE(same_shape && out[2]->path == a.path) << "seed 6 gave seed 5's path";
}

TEST(PlanGeometricPath, InvalidStartOrGoal) {
  const WallProblem& w = Wall();
  Eigen::VectorXd in_wall = w.start;
  in_wall[w.vkc->model.DofIndex("base_x")] = 1.5;
  ASSERT_OK_AND_ASSIGN(const GeometricPath s, PlanGeometricPath(w.ctx, in_wall, w.goal, Options()));
  EXPECT_FALSE(s.ok);
  EXPECT_THAT(s.message, HasSubstr("start invalid"));
  EXPECT_THAT(s.message, HasSubstr("world_collision"));
  EXPECT_THAT(s.message, HasSubstr("wall"));
  EXPECT_EQ(s.path.cols(), 0);
  ASSERT_OK_AND_ASSIGN(const GeometricPath g,
                       PlanGeometricPath(w.ctx, w.start, in_wall, Options()));
  EXPECT_FALSE(g.ok);
  EXPECT_THAT(g.message, HasSubstr("goal invalid"));
  Eigen::VectorXd beyond = w.goal;
  const int j4 = w.vkc->model.DofIndex("panda_joint4");
  beyond[j4] = w.vkc->model.upper[j4] + 0.1;
  ASSERT_OK_AND_ASSIGN(const GeometricPath l, PlanGeometricPath(w.ctx, w.start, beyond, Options()));
  EXPECT_FALSE(l.ok);
  EXPECT_THAT(l.message, HasSubstr("joint_limit"));
}

TEST(PlanGeometricPath, StopAlreadyFiredAnswersAtOnce) {
  const WallProblem& w = Wall();
  std::atomic<bool> cancelled{true};
  StopCondition stop;
  stop.flag = &cancelled;
  ASSERT_OK_AND_ASSIGN(const GeometricPath p,
                       PlanGeometricPath(w.ctx, w.start, w.goal, Options(), stop));
  EXPECT_FALSE(p.ok);
  EXPECT_THAT(p.message, HasSubstr("cancelled"));
  EXPECT_EQ(p.solve_s, 0.0);  // nothing was planned
  StopCondition past;
  past.deadline = StopCondition::Clock::now() - std::chrono::seconds(1);
  ASSERT_OK_AND_ASSIGN(const GeometricPath d,
                       PlanGeometricPath(w.ctx, w.start, w.goal, Options(), past));
  EXPECT_FALSE(d.ok);
  EXPECT_THAT(d.message, HasSubstr("deadline"));
}

TEST(PlanGeometricPath, StopDuringTheSearch) {
  // The goal is inside a closed pen of four walls: valid, unreachable.
  // RRT-Connect would search forever; a stop that fires at its 200th poll
  // (no clock involved) ends it, and so does a short budget.
  const WallProblem& w = Wall();
  collision::CollisionWorld pen = WallWorld();
  for (const auto& [x, y, sx, sy] : std::vector<std::array<double, 4>>{{3.0, 1.2, 2.6, 0.1},
                                                                       {3.0, -1.2, 2.6, 0.1},
                                                                       {1.75, 0.0, 0.1, 2.5},
                                                                       {4.25, 0.0, 0.1, 2.5}}) {
    pen.AddBox("pen", {sx, sy, 1.5}, At(x, y, 0.75));
  }
  ASSERT_OK_AND_ASSIGN(const validate::ValidationContext ctx, FloorContext(*w.vkc, *w.robot, pen));
  std::atomic<int> polls{0};
  const StopCondition stop =
      StopCondition{}.WithCallback([&polls] { return polls.fetch_add(1) >= 200; });
  ASSERT_OK_AND_ASSIGN(const GeometricPath p,
                       PlanGeometricPath(ctx, w.start, w.goal, Options(), stop));
  EXPECT_FALSE(p.ok);
  EXPECT_THAT(p.message, HasSubstr("cancelled"));
  EXPECT_GE(polls.load(), 200);
  GeometricPathOptions o = Options();
  o.time_budget_s = 0.3;
  ASSERT_OK_AND_ASSIGN(const GeometricPath b, PlanGeometricPath(ctx, w.start, w.goal, o));
  EXPECT_FALSE(b.ok);
  EXPECT_THAT(b.message, HasSubstr("no path within 0.3 s"));
  std::cout << "[ info ] " << b.message << "\n";
}

TEST(PlanGeometricPath, StraightSegmentWhenFree) {
  const WallProblem& w = Wall();
  Eigen::VectorXd goal = w.start;
  goal[w.vkc->model.DofIndex("base_x")] = -1.0;
  goal[w.vkc->model.DofIndex("panda_joint1")] += 0.5;
  ASSERT_OK_AND_ASSIGN(const GeometricPath p, PlanGeometricPath(w.ctx, w.start, goal, Options()));
  ASSERT_TRUE(p.ok) << p.message;
  ASSERT_EQ(p.path.cols(), 2);
  EXPECT_EQ(p.path.col(0), w.start);
  EXPECT_EQ(p.path.col(1), goal);
  EXPECT_THAT(p.message, HasSubstr("straight"));
}

TEST(PlanGeometricPath, ContinuousYawEndsAtTheUnwrappedGoal) {
  // Yaw 3.0 → −3.0 (0.28 rad the short way, through π), around the wall.
  const WallProblem& w = Wall();
  const int yaw = w.vkc->model.DofIndex("base_yaw");
  ASSERT_EQ(w.vkc->model.dof_type[yaw], JointType::kContinuous);
  Eigen::VectorXd start = w.start, goal = w.goal;
  start[yaw] = 3.0;
  goal[yaw] = -3.0;
  ASSERT_OK_AND_ASSIGN(const GeometricPath p, PlanGeometricPath(w.ctx, start, goal, Options()));
  ASSERT_TRUE(p.ok) << p.message;
  const Eigen::VectorXd end = p.path.col(p.path.cols() - 1);
  EXPECT_EQ(end[yaw], 3.0 + std::remainder(-6.0, 2 * kPi));
  EXPECT_NEAR(std::cos(end[yaw]), std::cos(-3.0), 1e-12);
  EXPECT_NEAR(std::sin(end[yaw]), std::sin(-3.0), 1e-12);
  for (int d = 0; d < end.size(); ++d) {
    if (d != yaw) EXPECT_EQ(end[d], goal[d]) << d;
  }
  // Within start ± π all along.
  EXPECT_LE((p.path.row(yaw).array() - 3.0).abs().maxCoeff(), kPi + 1e-12);
  const IndependentCheck check = IndependentCheck::Make(*w.vkc, w.world, w.ctx, true);
  EXPECT_EQ(check.Check(p.path), "");
}

TEST(PlanGeometricPath, UnboundedBaseIsBoxedBySceneOrMargin) {
  // The same robot with base x/y limits removed (±∞): the planner boxes
  // them by the scene bounds when the context has them, else by start/goal
  // ± kUnboundedMargin.
  const WallProblem& w = Wall();
  Vkc unbounded = *w.vkc;
  for (int d = 0; d < 2; ++d) {
    unbounded.model.lower[d] = -std::numeric_limits<double>::infinity();
    unbounded.model.upper[d] = std::numeric_limits<double>::infinity();
  }
  const Eigen::AlignedBox3d scene(Eigen::Vector3d(-1.0, -2.0, -0.1),
                                  Eigen::Vector3d(4.0, 2.0, 2.0));
  for (const bool with_scene : {true, false}) {
    SCOPED_TRACE(with_scene ? "scene bounds" : "margin");
    ASSERT_OK_AND_ASSIGN(
        const validate::ValidationContext ctx,
        FloorContext(unbounded, *w.robot, w.world,
                     with_scene ? std::optional<Eigen::AlignedBox3d>(scene) : std::nullopt));
    ASSERT_OK_AND_ASSIGN(const GeometricPath p,
                         PlanGeometricPath(ctx, w.start, w.goal, Options(3)));
    ASSERT_TRUE(p.ok) << p.message;
    const Eigen::Vector2d lo = with_scene
                                   ? Eigen::Vector2d(-1.0, -2.0)
                                   : Eigen::Vector2d(0.0 - kUnboundedMargin, -kUnboundedMargin);
    const Eigen::Vector2d hi = with_scene
                                   ? Eigen::Vector2d(4.0, 2.0)
                                   : Eigen::Vector2d(3.0 + kUnboundedMargin, kUnboundedMargin);
    for (int k = 0; k < p.path.cols(); ++k) {
      for (int d = 0; d < 2; ++d) {
        EXPECT_GE(p.path(d, k), lo[d]) << "vertex " << k;
        EXPECT_LE(p.path(d, k), hi[d]) << "vertex " << k;
      }
    }
    EXPECT_EQ(IndependentCheck::Make(unbounded, w.world, ctx, true).Check(p.path), "");
  }
}

TEST(PlanGeometricPath, BadInputs) {
  const WallProblem& w = Wall();
  const auto invalid = [](const absl::StatusOr<GeometricPath>& r) {
    return r.status().code() == absl::StatusCode::kInvalidArgument;
  };
  EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, Eigen::VectorXd::Zero(3), w.goal, Options())));
  EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, w.start, Eigen::VectorXd::Zero(11), Options())));
  Eigen::VectorXd nan = w.goal;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, w.start, nan, Options())));
  for (const double budget : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    GeometricPathOptions o = Options();
    o.time_budget_s = budget;
    EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, w.start, w.goal, o))) << budget;
  }
  GeometricPathOptions o = Options();
  o.range = -0.1;
  EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, w.start, w.goal, o)));
  o = Options();
  o.validation.motion_resolution = 0.0;
  EXPECT_TRUE(invalid(PlanGeometricPath(w.ctx, w.start, w.goal, o)));
  EXPECT_THAT(PlanGeometricPath(validate::ValidationContext{}, w.start, w.goal, Options()),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no VKC")));
}

// ---- The shared Franka at the cluttered table.

TEST(PlanGeometricPath, FrankaClutteredTable) {
  SKIP_WITHOUT_SHARED_ASSETS();
  if (!std::filesystem::exists(testing::SharedAsset("franka_panda_curobo/franka_panda.urdf")))
    GTEST_SKIP() << "franka_panda_curobo not in the shared assets";
  ASSERT_OK_AND_ASSIGN(const RobotDescription franka,
                       testing::AssembleFranka(testing::SharedAssetsDir().string()));
  ASSERT_OK_AND_ASSIGN(const std::shared_ptr<const Vkc> vkc,
                       BuildFreeHandVkc(franka, Eigen::Isometry3d::Identity()));
  const collision::CollisionWorld world = testing::ClutteredTable();
  ASSERT_OK_AND_ASSIGN(const validate::ValidationContext ctx,
                       validate::MakeValidationContext(*vkc, &franka, &world));
  const IndependentCheck check = IndependentCheck::Make(*vkc, world, ctx, false);
  // Problems as bench_plan_franka draws them: free ends, colliding segment.
  const Model& m = vkc->model;
  std::mt19937_64 rng(3);
  Data data(m);
  auto free_config = [&] {
    for (;;) {
      Eigen::VectorXd q(m.num_dofs);
      for (int d = 0; d < m.num_dofs; ++d)
        q[d] = std::uniform_real_distribution<double>(m.lower[d], m.upper[d])(rng);
      if (validate::ValidateState(ctx, q, data).valid) return q;
    }
  };
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd start = free_config(), goal = free_config();
    while (validate::ValidateSegment(ctx, start, goal, data).valid) goal = free_config();
    ASSERT_OK_AND_ASSIGN(const GeometricPath p, PlanGeometricPath(ctx, start, goal, Options(i)));
    std::cout << "[ info ] problem " << i << ": " << p.message << "\n";
    ASSERT_TRUE(p.ok) << p.message;
    EXPECT_EQ(p.path.col(0), start);
    EXPECT_EQ(p.path.col(p.path.cols() - 1), goal);
    EXPECT_EQ(check.Check(p.path), "") << "problem " << i;
  }
}

// ---- ResamplePath and DensifyPath.

Eigen::MatrixXd RandomPolyline(int n, int vertices, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd P(n, vertices);
  for (int k = 0; k < vertices; ++k)
    for (int i = 0; i < n; ++i) P(i, k) = u(rng) * (1.0 + k % 3);  // uneven segment lengths
  return P;
}

// Distance of q from the segment a → b.
double SegmentDistance(const Eigen::VectorXd& q, const Eigen::VectorXd& a,
                       const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - q).norm();
}

// Checks that R walks P's polyline: R's columns match P's vertices in order
// (bit for bit), every other column lies on the segment between the
// vertices around it (1e-12), and returns the count inside each segment.
std::vector<int> OnPolylineKeepingVertices(const Eigen::MatrixXd& P, const Eigen::MatrixXd& R) {
  std::vector<int> inside(P.cols() - 1, 0);
  int k = 0;  // the next vertex of P to meet
  for (int c = 0; c < R.cols(); ++c) {
    if (k < P.cols() && R.col(c) == P.col(k)) {
      ++k;
      continue;
    }
    EXPECT_GE(k, 1) << "column " << c << " before the first vertex";
    if (k < 1 || k >= P.cols()) return inside;
    EXPECT_LE(SegmentDistance(R.col(c), P.col(k - 1), P.col(k)), 1e-12) << "column " << c;
    ++inside[k - 1];
  }
  EXPECT_EQ(k, P.cols()) << "not every vertex was kept";
  return inside;
}

TEST(ResamplePath, KeepsVerticesAndSpreadsTheRestByLength) {
  const Eigen::MatrixXd P = RandomPolyline(4, 6, 1);
  const Eigen::VectorXd w = (Eigen::VectorXd(4) << 1.0, 2.0, 0.5, 1.5).finished();
  for (const int T : {6, 7, 20, 61}) {
    SCOPED_TRACE(T);
    ASSERT_OK_AND_ASSIGN(const Eigen::MatrixXd R, ResamplePath(P, T, w));
    ASSERT_EQ(R.cols(), T);
    ASSERT_EQ(R.rows(), 4);
    const std::vector<int> m = OnPolylineKeepingVertices(P, R);
    int extra = 0;
    for (const int c : m) extra += c;
    EXPECT_EQ(extra, T - 6);
    // The greedy allocation's invariant: no segment would have spread its
    // columns wider than another's before that one got its last column.
    std::vector<double> L(5);
    for (int k = 0; k < 5; ++k)
      L[k] = (w.array() * (P.col(k + 1) - P.col(k)).array()).matrix().norm();
    for (int a = 0; a < 5; ++a) {
      for (int b = 0; b < 5; ++b) {
        if (m[b] >= 1) EXPECT_LE(L[a] / (m[a] + 1), L[b] / m[b] + 1e-12) << a << " vs " << b;
      }
    }
    // Within a segment the columns are equally spaced.
    int c = 0;
    for (int k = 0; k < 5; ++k) {
      for (int j = 0; j <= m[k]; ++j, ++c) {
        EXPECT_NEAR((R.col(c + 1) - R.col(c)).norm(), (P.col(k + 1) - P.col(k)).norm() / (m[k] + 1),
                    1e-12);
      }
    }
  }
  ASSERT_OK_AND_ASSIGN(const Eigen::MatrixXd same, ResamplePath(P, 6));
  EXPECT_EQ(same, P);
}

TEST(ResamplePath, FewerColumnsThanVerticesAreUniformInArcLength) {
  const Eigen::MatrixXd P = RandomPolyline(3, 12, 2);
  ASSERT_OK_AND_ASSIGN(const Eigen::MatrixXd R, ResamplePath(P, 5));
  ASSERT_EQ(R.cols(), 5);
  EXPECT_EQ(R.col(0), P.col(0));
  EXPECT_EQ(R.col(4), P.col(11));
  // Arc length of each column along P (it lies on P: distance to P 1e-12).
  std::vector<double> cum(12, 0.0);
  for (int k = 1; k < 12; ++k) cum[k] = cum[k - 1] + (P.col(k) - P.col(k - 1)).norm();
  for (int j = 0; j < 5; ++j) {
    double best = std::numeric_limits<double>::infinity(), s = 0.0;
    for (int k = 0; k + 1 < 12; ++k) {
      const double d = SegmentDistance(R.col(j), P.col(k), P.col(k + 1));
      if (d < best) {
        best = d;
        s = cum[k] + (R.col(j) - P.col(k)).norm();
      }
    }
    EXPECT_LE(best, 1e-12) << j;
    EXPECT_NEAR(s, cum[11] * j / 4.0, 1e-9) << j;
  }
}

TEST(ResamplePath, BadInputs) {
  const Eigen::MatrixXd P = RandomPolyline(3, 4, 3);
  EXPECT_THAT(ResamplePath(P, 1), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("T = 1")));
  EXPECT_THAT(ResamplePath(Eigen::MatrixXd(3, 0), 5),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("empty")));
  EXPECT_THAT(ResamplePath(P, 5, Eigen::VectorXd::Ones(2)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("weights")));
  EXPECT_THAT(ResamplePath(P, 5, Eigen::Vector3d(1.0, 0.0, 1.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("weight 1")));
  Eigen::MatrixXd nan = P;
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ResamplePath(nan, 5),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-finite")));
  // One point: T copies.
  ASSERT_OK_AND_ASSIGN(const Eigen::MatrixXd one, ResamplePath(P.col(0), 3));
  EXPECT_EQ(one, P.col(0).replicate(1, 3));
}

TEST(DensifyPath, StepBoundOnTheSameCurve) {
  const Eigen::MatrixXd P = RandomPolyline(5, 7, 4);
  const double max_step = 0.05;
  const Eigen::MatrixXd D = DensifyPath(P, max_step);
  for (int c = 0; c + 1 < D.cols(); ++c) {
    EXPECT_LE((D.col(c + 1) - D.col(c)).cwiseAbs().maxCoeff(), max_step * (1 + 1e-12)) << c;
  }
  const std::vector<int> inside = OnPolylineKeepingVertices(P, D);
  int64_t expected = P.cols();
  for (int k = 0; k + 1 < P.cols(); ++k) {
    const int pieces =
        static_cast<int>(std::ceil((P.col(k + 1) - P.col(k)).cwiseAbs().maxCoeff() / max_step));
    EXPECT_EQ(inside[k], pieces - 1) << k;  // as few as the bound allows
    expected += pieces - 1;
  }
  EXPECT_EQ(D.cols(), expected);
  // A path already finer than the bound comes back unchanged.
  EXPECT_EQ(DensifyPath(P, 100.0), P);
}

TEST(DensifyPath, BadInputsGiveAnEmptyPath) {
  const Eigen::MatrixXd P = RandomPolyline(3, 4, 5);
  for (const double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), 1e-12}) {
    const Eigen::MatrixXd D = DensifyPath(P, s);
    EXPECT_EQ(D.cols(), 0) << s;  // 1e-12: more than kMaxTrajectorySamples columns
    EXPECT_EQ(D.rows(), 3);
  }
}

}  // namespace
}  // namespace automoma::tasks
