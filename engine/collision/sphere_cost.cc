#include "engine/collision/sphere_cost.h"

#include <algorithm>
#include <cassert>
#include <limits>

namespace automoma::collision {
namespace {

// Subtree accumulation (header comment of sphere_cost.h). wrench: 6 per link
// scratch [F; M]; grad is added to.
void BackpropKernel(int num_links, const int* parent, const int* dof_of_link,
                    const double* multiplier, const JointType* joint_type, const double* axis_L,
                    const double* X_WL, const int* sphere_link, const double* centers,
                    const double* dcost_dc, int num_spheres, double* wrench, double* grad) {
  std::fill(wrench, wrench + 6 * num_links, 0.0);
  for (int s = 0; s < num_spheres; ++s) {
    const double* g = dcost_dc + 3 * s;
    if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) continue;
    const double* c = centers + 3 * s;
    double* w = wrench + 6 * sphere_link[s];
    w[0] += g[0], w[1] += g[1], w[2] += g[2];
    w[3] += c[1] * g[2] - c[2] * g[1];
    w[4] += c[2] * g[0] - c[0] * g[2];
    w[5] += c[0] * g[1] - c[1] * g[0];
  }
  for (int i = num_links - 1; i >= 0; --i) {
    double* w = wrench + 6 * i;
    const int d = dof_of_link[i];
    if (d >= 0) {
      const double* X = X_WL + 16 * i;
      const double* ax = axis_L + 3 * i;
      double a[3];  // a_W = R_WL axis
      for (int r = 0; r < 3; ++r) a[r] = X[r] * ax[0] + X[4 + r] * ax[1] + X[8 + r] * ax[2];
      double v;
      if (joint_type[i] == JointType::kPrismatic) {
        v = a[0] * w[0] + a[1] * w[1] + a[2] * w[2];
      } else {
        const double* o = X + 12;
        const double m0 = w[3] - (o[1] * w[2] - o[2] * w[1]);
        const double m1 = w[4] - (o[2] * w[0] - o[0] * w[2]);
        const double m2 = w[5] - (o[0] * w[1] - o[1] * w[0]);
        v = a[0] * m0 + a[1] * m1 + a[2] * m2;
      }
      grad[d] += multiplier[i] * v;
    }
    if (i > 0) {
      double* wp = wrench + 6 * parent[i];
      for (int k = 0; k < 6; ++k) wp[k] += w[k];
    }
  }
}

// J.row(row) += uᵀ J_s for sphere s (centre c on `link`), walking its
// ancestors. O(depth).
template <typename Row>
void AddSphereRow(const Model& model, const Data& data, int link, const Eigen::Vector3d& c,
                  const Eigen::Vector3d& u, Row&& row) {
  for (int k = link; k >= 0; k = model.parent[k]) {
    const int d = model.dof_of_link[k];
    if (d < 0) continue;
    const Eigen::Isometry3d& X = data.X_WL[k];
    const Eigen::Vector3d a = model.dof_multiplier[k] * (X.linear() * model.axis[k]);
    row(d) += model.joint_type[k] == JointType::kPrismatic ? a.dot(u)
                                                           : a.dot((c - X.translation()).cross(u));
  }
}

void Zero(std::vector<double>& v) { std::fill(v.begin(), v.end(), 0.0); }

}  // namespace

void AccumulateSphereGradient(const Model& model, const SphereModel& spheres, SphereWorkspace& ws,
                              Eigen::Ref<Eigen::VectorXd> grad) {
  assert(grad.size() == model.num_dofs);
  assert(static_cast<int>(ws.centers_W.size()) == 3 * spheres.num_spheres);
  if (model.num_links == 0) return;
  BackpropKernel(model.num_links, model.parent.data(), model.dof_of_link.data(),
                 model.dof_multiplier.data(), model.joint_type.data(), model.axis[0].data(),
                 ws.data.X_WL[0].data(), spheres.link.data(), ws.centers_W.data(),
                 ws.dcost_dc.data(), spheres.num_spheres, ws.link_wrench.data(), grad.data());
}

double SphereEsdfCost(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                      const SphereCostOptions& options, const Eigen::Ref<const Eigen::VectorXd>& q,
                      SphereWorkspace& ws) {
  UpdateSpheres(model, spheres, q, ws);
  return SphereEsdfCostKernel(esdf, ws.centers_W.data(), spheres.radius.data(), spheres.num_spheres,
                              options.activation_distance, nullptr, nullptr);
}

double SphereEsdfCost(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                      const SphereCostOptions& options, const Eigen::Ref<const Eigen::VectorXd>& q,
                      SphereWorkspace& ws, Eigen::Ref<Eigen::VectorXd> grad) {
  UpdateSpheres(model, spheres, q, ws);
  Zero(ws.dcost_dc);
  const double cost =
      SphereEsdfCostKernel(esdf, ws.centers_W.data(), spheres.radius.data(), spheres.num_spheres,
                           options.activation_distance, nullptr, ws.dcost_dc.data());
  grad.setZero();
  AccumulateSphereGradient(model, spheres, ws, grad);
  return cost;
}

double SweptSphereEsdfCost(const Model& model, const SphereModel& spheres,
                           const sdf::EsdfView& esdf, const SphereCostOptions& options,
                           const Eigen::Ref<const Eigen::VectorXd>& q0,
                           const Eigen::Ref<const Eigen::VectorXd>& q1, SphereWorkspace& ws0,
                           SphereWorkspace& ws1, Eigen::Ref<Eigen::VectorXd> grad0,
                           Eigen::Ref<Eigen::VectorXd> grad1) {
  UpdateSpheres(model, spheres, q0, ws0);
  UpdateSpheres(model, spheres, q1, ws1);
  Zero(ws0.dcost_dc);
  Zero(ws1.dcost_dc);
  const double cost = SweptSphereEsdfCostKernel(
      esdf, ws0.centers_W.data(), ws1.centers_W.data(), spheres.radius.data(), spheres.num_spheres,
      options.activation_distance, std::max(1, options.swept_samples), ws0.dcost_dc.data(),
      ws1.dcost_dc.data());
  grad0.setZero();
  grad1.setZero();
  AccumulateSphereGradient(model, spheres, ws0, grad0);
  AccumulateSphereGradient(model, spheres, ws1, grad1);
  return cost;
}

double SelfCollisionCost(const Model& model, const SphereModel& spheres,
                         const SelfCollisionModel& self, const SphereCostOptions& options,
                         const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                         Eigen::Ref<Eigen::VectorXd> grad) {
  UpdateSpheres(model, spheres, q, ws);
  Zero(ws.dcost_dc);
  const double cost = SelfCollisionCostKernel(
      self.pair_a.data(), self.pair_b.data(), self.pair_buffer.data(), self.num_pairs(),
      ws.centers_W.data(), spheres.radius.data(), options.activation_distance, ws.dcost_dc.data());
  grad.setZero();
  AccumulateSphereGradient(model, spheres, ws, grad);
  return cost;
}

double MaxSelfPenetration(const SphereModel& spheres, const SelfCollisionModel& self,
                          const SphereWorkspace& ws, int* pair) {
  double best = -std::numeric_limits<double>::infinity();
  int best_p = -1;
  const double* c = ws.centers_W.data();
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int i = self.pair_a[p], j = self.pair_b[p];
    const Eigen::Map<const Eigen::Vector3d> ci(c + 3 * i), cj(c + 3 * j);
    const double d = spheres.radius[i] + spheres.radius[j] + self.pair_buffer[p] - (ci - cj).norm();
    if (d > best) best = d, best_p = p;
  }
  if (pair != nullptr) *pair = best_p;
  return best;
}

double MinSphereClearance(const SphereModel& spheres, const sdf::EsdfView& esdf,
                          const SphereWorkspace& ws, int* sphere) {
  double best = std::numeric_limits<double>::infinity();
  int best_s = -1;
  for (int s = 0; s < spheres.num_spheres; ++s) {
    const double* c = ws.centers_W.data() + 3 * s;
    const double v = sdf::EsdfDistance(esdf, c[0], c[1], c[2], nullptr) - spheres.radius[s];
    if (v < best) best = v, best_s = s;
  }
  if (sphere != nullptr) *sphere = best_s;
  return best;
}

int SphereEsdfResiduals(const Model& model, const SphereModel& spheres, const sdf::EsdfView& esdf,
                        const SphereCostOptions& options,
                        const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                        Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> J,
                        int* index) {
  assert(J.rows() >= residual.size() && J.cols() == model.num_dofs);
  UpdateSpheres(model, spheres, q, ws);
  const double eta = options.activation_distance;
  const int capacity = static_cast<int>(residual.size());
  int m = 0;
  for (int s = 0; s < spheres.num_spheres; ++s) {
    const Eigen::Map<const Eigen::Vector3d> c(ws.centers_W.data() + 3 * s);
    Eigen::Vector3d g;
    const double phi = sdf::EsdfDistance(esdf, c[0], c[1], c[2], g.data());
    double drho = 0.0;
    const double rho = HingeResidual(spheres.radius[s] + eta - phi, eta, &drho);
    if (drho == 0.0) continue;
    if (m < capacity) {
      residual[m] = rho;
      J.row(m).setZero();
      AddSphereRow(model, ws.data, spheres.link[s], c, -drho * g,
                   [&](int d) -> double& { return J(m, d); });
      if (index != nullptr) index[m] = s;
    }
    ++m;
  }
  return m;
}

int SweptSphereEsdfResiduals(const Model& model, const SphereModel& spheres,
                             const sdf::EsdfView& esdf, const SphereCostOptions& options,
                             const Eigen::Ref<const Eigen::VectorXd>& q0,
                             const Eigen::Ref<const Eigen::VectorXd>& q1, SphereWorkspace& ws0,
                             SphereWorkspace& ws1, Eigen::Ref<Eigen::VectorXd> residual,
                             Eigen::Ref<Eigen::MatrixXd> J0, Eigen::Ref<Eigen::MatrixXd> J1,
                             int* index) {
  assert(J0.rows() >= residual.size() && J1.rows() >= residual.size());
  UpdateSpheres(model, spheres, q0, ws0);
  UpdateSpheres(model, spheres, q1, ws1);
  const double eta = options.activation_distance;
  const int k = std::max(1, options.swept_samples);
  const int capacity = static_cast<int>(residual.size());
  int m = 0;
  for (int s = 0; s < spheres.num_spheres; ++s) {
    const Eigen::Map<const Eigen::Vector3d> c0(ws0.centers_W.data() + 3 * s),
        c1(ws1.centers_W.data() + 3 * s);
    for (int j = 1; j <= k; ++j) {
      const double tau = static_cast<double>(j) / (k + 1);
      const Eigen::Vector3d p = (1.0 - tau) * c0 + tau * c1;
      Eigen::Vector3d g;
      const double phi = sdf::EsdfDistance(esdf, p[0], p[1], p[2], g.data());
      double drho = 0.0;
      const double rho = HingeResidual(spheres.radius[s] + eta - phi, eta, &drho);
      if (drho == 0.0) continue;
      if (m < capacity) {
        residual[m] = rho;
        J0.row(m).setZero();
        J1.row(m).setZero();
        const Eigen::Vector3d u = -drho * g;
        AddSphereRow(model, ws0.data, spheres.link[s], c0, (1.0 - tau) * u,
                     [&](int d) -> double& { return J0(m, d); });
        AddSphereRow(model, ws1.data, spheres.link[s], c1, tau * u,
                     [&](int d) -> double& { return J1(m, d); });
        if (index != nullptr) index[m] = s * k + (j - 1);
      }
      ++m;
    }
  }
  return m;
}

int SelfCollisionResiduals(const Model& model, const SphereModel& spheres,
                           const SelfCollisionModel& self, const SphereCostOptions& options,
                           const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws,
                           Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> J,
                           int* index) {
  assert(J.rows() >= residual.size() && J.cols() == model.num_dofs);
  UpdateSpheres(model, spheres, q, ws);
  const double eta = options.activation_distance;
  const int capacity = static_cast<int>(residual.size());
  const double* c = ws.centers_W.data();
  int m = 0;
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int i = self.pair_a[p], j = self.pair_b[p];
    const Eigen::Map<const Eigen::Vector3d> ci(c + 3 * i), cj(c + 3 * j);
    const Eigen::Vector3d delta = ci - cj;
    const double dist = delta.norm();
    double drho = 0.0;
    const double rho = HingeResidual(
        spheres.radius[i] + spheres.radius[j] + self.pair_buffer[p] - dist, eta, &drho);
    if (drho == 0.0) continue;
    if (m < capacity) {
      residual[m] = rho;
      J.row(m).setZero();
      if (dist >= 1e-12) {
        const Eigen::Vector3d n = delta / dist;
        auto row = [&](int d) -> double& { return J(m, d); };
        AddSphereRow(model, ws.data, spheres.link[i], ci, -drho * n, row);
        AddSphereRow(model, ws.data, spheres.link[j], cj, drho * n, row);
      }
      if (index != nullptr) index[m] = p;
    }
    ++m;
  }
  return m;
}

}  // namespace automoma::collision
