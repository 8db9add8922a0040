#pragma once
// Random robot configurations for tests: every DoF uniform within its
// limits; a DoF without a finite bound takes that bound from
// UnboundedDofRange (by joint type). Header-only; any uniform random bit
// generator (std::mt19937, std::mt19937_64, ...). For the same generator
// state the numbers are those of
//   q[d] = std::uniform_real_distribution<double>(lo, hi)(rng)
// DoF by DoF in index order, so a test's expected values stay put when its
// own copy is replaced by this one.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/kinematics/model.h"

namespace automoma::testing {

/// The bounds a DoF without a finite lower/upper limit samples from.
struct UnboundedDofRange {
  double revolute_lo = -std::numbers::pi;
  double revolute_hi = std::numbers::pi;
  double prismatic_lo = -1.0;
  double prismatic_hi = 1.0;
};

/// Uniform in [lower, upper] per DoF; a missing (non-finite) bound is taken
/// from `unbounded` (prismatic DoFs: prismatic_lo/hi; others: revolute_lo/hi).
template <class Urbg>
Eigen::VectorXd RandomConfiguration(const Model& model, Urbg& rng,
                                    const UnboundedDofRange& unbounded) {
  Eigen::VectorXd q(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    const bool prismatic = model.dof_type[d] == JointType::kPrismatic;
    const double lo = std::isfinite(model.lower[d])
                          ? model.lower[d]
                          : (prismatic ? unbounded.prismatic_lo : unbounded.revolute_lo);
    const double hi = std::isfinite(model.upper[d])
                          ? model.upper[d]
                          : (prismatic ? unbounded.prismatic_hi : unbounded.revolute_hi);
    q[d] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace automoma::testing
