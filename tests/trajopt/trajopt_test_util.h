#pragma once
// Scenarios for the trajopt tests and benchmark: summit_franka + one of the
// project's articulated objects (configs/), a VKC, and closed-chain start /
// goal configurations from a small Levenberg–Marquardt IK on the VKC itself
// (object DoFs held at φ, robot DoFs free within their limits). The goal is
// reached by continuation in φ from the start, so start and goal belong to
// the same IK branch.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/so3.h"
#include "engine/vkc/vkc.h"
#include "tests/common/vkc_tasks.h"

namespace automoma::testing {

/// LM on h_chain(x) over the non-object DoFs, object DoFs fixed at their
/// values in x. Converges when ‖h‖∞ < 1e-10. Weighted damping diag(w²)
/// (heavier DoFs move less). Returns false when it does not converge.
inline bool VkcChainIk(const Vkc& vkc, const Eigen::VectorXd& weights, Eigen::VectorXd& x,
                       int max_iterations = 200) {
  const int n = vkc.num_dofs(), m = vkc.num_residuals();
  const int free = n - vkc.num_object_dofs;
  ChainWorkspace ws(vkc);
  Eigen::VectorXd h(m), h_new(m);
  Eigen::MatrixXd J(m, n);
  double lambda = 1e-3;
  ChainResidual(vkc, ws, x, h, J);
  for (int it = 0; it < max_iterations; ++it) {
    if (h.cwiseAbs().maxCoeff() < 1e-10) return true;
    const Eigen::MatrixXd A = J.leftCols(free);
    Eigen::MatrixXd H = A.transpose() * A;
    for (int i = 0; i < free; ++i) H(i, i) += lambda * weights[i] * weights[i];
    const Eigen::VectorXd dx = -H.ldlt().solve(A.transpose() * h);
    Eigen::VectorXd x_new = x;
    x_new.head(free) = (x.head(free) + dx)
                           .cwiseMax(vkc.model.lower.head(free))
                           .cwiseMin(vkc.model.upper.head(free));
    ChainResidual(vkc, ws, x_new, h_new);
    if (h_new.norm() < h.norm()) {
      x = x_new;
      ChainResidual(vkc, ws, x, h, J);
      lambda = std::max(1e-9, lambda * 0.3);
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) return false;
    }
  }
  return h.cwiseAbs().maxCoeff() < 1e-10;
}

struct Scenario {
  RobotDescription robot;
  ObjectDescription object;
  std::shared_ptr<const Vkc> vkc;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::string task_joint;
  Eigen::VectorXd weights;  // VKC joint weights
  Eigen::VectorXd start, goal;
  double phi_start = 0.0, phi_goal = 0.0;
};

/// Where the project's objects stand in the tests: facing the robot (their
/// +x toward the world origin), 1.1 m in front of it.
inline Eigen::Isometry3d DefaultPlacement(const std::string& object_name) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(1.1, 0.0, object_name == "wall_cabinet" ? 0.9 : 0.0);
  return X;
}

/// Loads robot + object, builds the VKC for `grasp` and finds closed-chain
/// start (φ_start) and goal (φ_goal) configurations. `seed` varies the IK
/// seeds (and so the start configuration).
inline absl::StatusOr<Scenario> MakeScenario(
    const std::string& source_dir, const std::string& object_name, const std::string& grasp_name,
    double phi_start, double phi_goal, unsigned seed = 1,
    std::optional<Eigen::Isometry3d> placement = std::nullopt) {
  Scenario s;
  auto robot = LoadRobotConfig(source_dir + "/configs/robots/summit_franka.yaml");
  if (!robot.ok()) return robot.status();
  s.robot = *std::move(robot);
  auto object = LoadObjectConfig(source_dir + "/configs/objects/" + object_name + ".yaml");
  if (!object.ok()) return object.status();
  s.object = *std::move(object);
  if (s.object.task_joints.size() != 1)
    return absl::InvalidArgumentError("expected one task joint");
  s.task_joint = s.object.task_joints[0];
  const Grasp* grasp = nullptr;
  for (const Grasp& g : s.object.grasps) {
    if (g.name == grasp_name) grasp = &g;
  }
  if (grasp == nullptr) return absl::NotFoundError("no grasp " + grasp_name);
  s.X_WO = placement.value_or(DefaultPlacement(object_name));
  auto vkc = BuildObjectVkc(s.robot, s.object, *grasp,
                            {.X_W_root = s.X_WO, .joint_values = {{s.task_joint, phi_start}}});
  if (!vkc.ok()) return vkc.status();
  s.vkc = std::make_shared<const Vkc>(*std::move(vkc));
  const Vkc& v = *s.vkc;
  const int n = v.num_dofs();
  s.weights = Eigen::VectorXd::Ones(n);
  for (int i = 0; i < n; ++i) {
    const int r = s.robot.model.DofIndex(v.model.dof_names[i]);
    if (r >= 0) s.weights[i] = s.robot.joint_weights[r];
  }
  s.phi_start = phi_start;
  s.phi_goal = phi_goal;
  auto q_O = [&](double phi) { return ObjectValuesToVkc(v, {{s.task_joint, phi}}); };
  auto qs = q_O(phi_start);
  if (!qs.ok()) return qs.status();

  // Start: seeds around the retract pose, base 0.75 m in front of the handle.
  ChainWorkspace ws(v);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x0(n);
  x0.setZero();
  x0.tail(v.num_object_dofs) = *qs;
  ForwardKinematics(v.model, ws.data, x0, v.X_W_robot_root);
  const Eigen::Isometry3d X_W_handle = ObjectLinkPose(v, ws.data, v.ObjectLinkIndex(grasp->link));
  const Eigen::Isometry3d X_W_tcp = X_W_handle * grasp->X_HG;
  Eigen::Vector3d approach = X_W_tcp.linear().col(2);
  approach.z() = 0.0;
  approach = approach.norm() > 1e-3 ? approach.normalized() : Eigen::Vector3d::UnitX();
  bool found = false;
  for (int attempt = 0; attempt < 50 && !found; ++attempt) {
    Eigen::VectorXd x = x0;
    for (int i = 0; i < s.robot.model.num_dofs; ++i) {
      const int k = v.model.DofIndex(s.robot.model.dof_names[i]);
      if (k >= 0) x[k] = s.robot.retract_config[i];
    }
    for (int i = 3; i < n - v.num_object_dofs; ++i) x[i] += 0.2 * u(rng);
    const Eigen::Vector3d base = X_W_tcp.translation() - (0.75 + 0.1 * u(rng)) * approach;
    x[0] = base.x();
    x[1] = base.y();
    x[2] = std::atan2(approach.y(), approach.x()) + 0.3 * u(rng);
    x.head(n - v.num_object_dofs) = x.head(n - v.num_object_dofs)
                                        .cwiseMax(v.model.lower.head(n - v.num_object_dofs))
                                        .cwiseMin(v.model.upper.head(n - v.num_object_dofs));
    if (VkcChainIk(v, s.weights, x)) {
      s.start = x;
      found = true;
    }
  }
  if (!found) return absl::NotFoundError("no start configuration");
  // Goal: continuation in φ.
  Eigen::VectorXd x = s.start;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(phi_goal - phi_start) / 0.05)));
  for (int k = 1; k <= steps; ++k) {
    auto q = q_O(phi_start + (phi_goal - phi_start) * k / steps);
    if (!q.ok()) return q.status();
    x.tail(v.num_object_dofs) = *q;
    if (!VkcChainIk(v, s.weights, x)) {
      return absl::NotFoundError(
          absl::StrFormat("goal continuation failed at step %d of %d", k, steps));
    }
  }
  s.goal = x;
  return s;
}

}  // namespace automoma::testing
