#pragma once
// Small SO(3) helpers used by the chain constraint: hat map, logarithm and the
// inverse of the right Jacobian. Header-only, allocation-free, O(1).
//
// Conventions: for φ ∈ R³ with θ = |φ| < π, Exp(φ) is the rotation by θ about
// φ/θ and Log = Exp⁻¹ (θ ∈ [0, π]). The right Jacobian J_r(φ) satisfies
//   Exp(φ + δ) ≈ Exp(φ) · Exp(J_r(φ) δ),
// hence   Log(R · Exp(δ)) ≈ Log(R) + J_r⁻¹(Log R) δ   for small δ.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace automoma::so3 {

/// [v]×, the skew matrix with [v]× w = v × w.
inline Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// Log(R) ∈ R³ (axis × angle, angle in [0, π]). Computed from the unit
/// quaternion with atan2, accurate near 0 and near π (where the axis sign is
/// ambiguous: either of ±π·axis may be returned).
inline Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-8) return (2.0 / q.w()) * v;  // atan2(n, w)/n = 1/w + O(n²)
  return (2.0 * std::atan2(n, q.w()) / n) * v;
}

/// J_r⁻¹(φ) = I + ½[φ]× + (1/θ² − (1 + cos θ)/(2θ sin θ)) [φ]×², θ = |φ| < π
/// (Taylor series 1/12 + θ²/720 + θ⁴/30240 for the coefficient near 0).
inline Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  double c;
  if (theta < 1e-3) {
    c = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0;
  } else {
    c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  const Eigen::Matrix3d S = Hat(phi);
  return Eigen::Matrix3d::Identity() + 0.5 * S + c * S * S;
}

}  // namespace automoma::so3
