#pragma once
// Pieces shared by the Franka planning benches (bench_plan_franka.cc,
// bench_motion.cc): the cluttered-table scene, its joint-space problem
// generator, and the OMPL peer (RRTConnect + simplifySolution over the exact
// checker). Header-only: every bench is one executable (bench/CMakeLists.txt).
//
// The OMPL part needs AUTOMOMA_HAVE_OMPL (bench_plan_franka.cmake's support
// target defines it when Debian's libompl-dev is installed).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/collision/exact_checker.h"
#include "engine/kinematics/model.h"

#if AUTOMOMA_HAVE_OMPL
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#endif

namespace automoma::bench {

/// The p-quantile (0..1) of v, linearly interpolated between order
/// statistics; NaN for an empty v.
inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(idx);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

inline Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// The cluttered table around a Franka whose base is at the origin: a
/// floor, a pedestal under the robot, a table in front of it (x 0.35..1.05
/// m, top at z = 0.2 m) with boxes and cylinders on it, a shelf board above
/// it, a side wall, a pole and a crate around it.
inline collision::CollisionWorld FrankaTableScene() {
  collision::CollisionWorld w;
  w.AddBox("floor", {3.0, 3.0, 0.05}, At(0.0, 0.0, -0.425));
  w.AddBox("pedestal", {0.3, 0.3, 0.39}, At(0.0, 0.0, -0.205));
  w.AddBox("table_top", {0.7, 1.2, 0.04}, At(0.7, 0.0, 0.18));
  int leg = 0;
  for (const double x : {0.4, 1.0}) {
    for (const double y : {-0.55, 0.55}) {
      // One name per leg: a scene file needs unique element names; the
      // checker does not care.
      w.AddCylinder("table_leg" + std::to_string(leg++), 0.03, 0.56, At(x, y, -0.12));
    }
  }
  w.AddBox("box_tall", {0.1, 0.1, 0.25}, At(0.5, 0.2, 0.325));
  w.AddBox("box_flat", {0.15, 0.1, 0.12}, At(0.6, -0.25, 0.26));
  w.AddBox("box_wide", {0.2, 0.2, 0.1}, At(0.85, -0.05, 0.25));
  w.AddCylinder("bottle", 0.04, 0.3, At(0.45, -0.05, 0.35));
  w.AddCylinder("can", 0.05, 0.2, At(0.75, 0.35, 0.3));
  w.AddBox("shelf_board", {0.45, 0.8, 0.02}, At(0.75, 0.0, 0.75));
  w.AddBox("side_wall", {0.6, 0.02, 0.9}, At(0.7, -0.62, 0.65));
  w.AddCylinder("pole", 0.04, 1.2, At(0.1, 0.6, 0.2));
  w.AddBox("crate", {0.3, 0.3, 0.5}, At(-0.45, -0.45, -0.15));
  return w;
}

/// A joint-space planning problem (model DoF order).
struct JointProblem {
  Eigen::VectorXd start, goal;
};

/// `count` problems: configurations drawn uniformly within the model's
/// joint limits, kept when `checker` finds them free; a (start, goal) pair
/// is kept when the straight joint-space segment between them collides
/// (CheckMotion with `motion`), so no problem is trivial. Deterministic in
/// `seed`; *samples_drawn counts the configurations drawn.
inline std::vector<JointProblem> MakeFreeSegmentProblems(
    const collision::ExactChecker& checker, int count, unsigned seed,
    const collision::MotionCheckOptions& motion, int* samples_drawn) {
  const Model& m = checker.model();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Data data(m);
  auto free_config = [&]() {
    for (;;) {
      Eigen::VectorXd q(m.num_dofs);
      for (int d = 0; d < m.num_dofs; ++d) q[d] = m.lower[d] + (m.upper[d] - m.lower[d]) * u(rng);
      ++*samples_drawn;
      if (!checker.Check(q, data).in_collision) return q;
    }
  };
  std::vector<JointProblem> out;
  while (static_cast<int>(out.size()) < count) {
    JointProblem p{free_config(), free_config()};
    if (checker.CheckMotion(p.start, p.goal, data, motion).in_collision)
      out.push_back(std::move(p));
  }
  return out;
}

#if AUTOMOMA_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

/// OMPL edges checked by ExactChecker::CheckMotion (the validation's check).
class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const collision::ExactChecker* checker,
                       collision::MotionCheckOptions options)
      : ob::MotionValidator(si),
        checker_(checker),
        options_(options),
        data_(checker->model()),
        q0_(checker->model().num_dofs),
        q1_(checker->model().num_dofs) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const collision::MotionCheckResult r = Run(s1, s2);
    (r.in_collision ? invalid_ : valid_)++;
    return !r.in_collision;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const collision::MotionCheckResult r = Run(s1, s2);
    if (!r.in_collision) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // The sample before the first colliding one was free.
    const double tau = std::max(0.0, r.tau - 1.0 / std::max(1, r.num_steps));
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, tau, last_valid.first);
    last_valid.second = tau;
    return false;
  }

 private:
  collision::MotionCheckResult Run(const ob::State* s1, const ob::State* s2) const {
    const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
    const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
    for (int d = 0; d < q0_.size(); ++d) {
      q0_[d] = a->values[d];
      q1_[d] = b->values[d];
    }
    return checker_->CheckMotion(q0_, q1_, data_, options_);
  }
  const collision::ExactChecker* checker_;
  collision::MotionCheckOptions options_;
  // One validator per SimpleSetup, one SimpleSetup per thread.
  mutable Data data_;
  mutable Eigen::VectorXd q0_, q1_;
};

struct OmplPeerOptions {
  double time_s = 1.0;  // solve() limit
  /// "exact": edges by ExactMotionValidator at `motion`; "discrete": OMPL's
  /// DiscreteMotionValidator at `resolution` (a fraction of the extent).
  std::string motion_validator = "exact";
  double resolution = 0.005;
  collision::MotionCheckOptions motion;
};

struct OmplPeerResult {
  bool solved = false;   // EXACT_SOLUTION (then simplified)
  double ms = 0.0;       // solve + simplify
  Eigen::MatrixXd path;  // n × K waypoints after simplification
};

/// og::SimpleSetup on a RealVectorStateSpace with the model's joint limits,
/// RRTConnect (default range), ExactChecker::Check as the state validity
/// checker, edges as OmplPeerOptions says; Plan = solve(time_s) then
/// simplifySolution() (shortcutting, vertex reduction, smoothing). One
/// planner per thread; `checker` must outlive it.
class OmplPeer {
 public:
  OmplPeer(const collision::ExactChecker& checker, OmplPeerOptions options)
      : checker_(checker),
        options_(std::move(options)),
        data_(checker.model()),
        q_(checker.model().num_dofs) {
    const Model& m = checker.model();
    const int n = m.num_dofs;
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (int d = 0; d < n; ++d) {
      bounds.setLow(d, m.lower[d]);
      bounds.setHigh(d, m.upper[d]);
    }
    space->setBounds(bounds);
    ss_ = std::make_unique<og::SimpleSetup>(space);
    ss_->setStateValidityChecker([this](const ob::State* st) {
      const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
      for (int d = 0; d < q_.size(); ++d) q_[d] = v->values[d];
      return !checker_.Check(q_, data_).in_collision;
    });
    const ob::SpaceInformationPtr& si = ss_->getSpaceInformation();
    if (options_.motion_validator == "exact") {
      si->setMotionValidator(
          std::make_shared<ExactMotionValidator>(si, &checker_, options_.motion));
    } else {
      si->setStateValidityCheckingResolution(options_.resolution);
    }
    ss_->setPlanner(std::make_shared<og::RRTConnect>(si));
    ss_->setup();
  }

  OmplPeerResult Plan(const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal) {
    const int n = static_cast<int>(q_start.size());
    ob::ScopedState<> start(ss_->getStateSpace()), goal(ss_->getStateSpace());
    for (int d = 0; d < n; ++d) {
      start[d] = q_start[d];
      goal[d] = q_goal[d];
    }
    OmplPeerResult r;
    const auto t0 = std::chrono::steady_clock::now();
    ss_->clear();
    ss_->setStartAndGoalStates(start, goal);
    const ob::PlannerStatus st = ss_->solve(options_.time_s);
    if (st == ob::PlannerStatus::EXACT_SOLUTION) {
      ss_->simplifySolution();
      r.solved = true;
    }
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r.solved) {
      const og::PathGeometric& path = ss_->getSolutionPath();
      r.path.resize(n, static_cast<Eigen::Index>(path.getStateCount()));
      for (size_t k = 0; k < path.getStateCount(); ++k) {
        const auto* v = path.getState(k)->as<ob::RealVectorStateSpace::StateType>();
        for (int d = 0; d < n; ++d) r.path(d, static_cast<Eigen::Index>(k)) = v->values[d];
      }
    }
    return r;
  }

 private:
  const collision::ExactChecker& checker_;
  OmplPeerOptions options_;
  Data data_;
  Eigen::VectorXd q_;
  std::unique_ptr<og::SimpleSetup> ss_;
};
#endif

}  // namespace automoma::bench
