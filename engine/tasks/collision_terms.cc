#include "engine/tasks/collision_terms.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/collision/sphere_cost.h"
#include "engine/sdf/esdf_query.h"
#include "engine/validate/validator.h"

namespace automoma::tasks {
namespace {

struct CollisionScratch final : trajopt::TermScratch {
  CollisionScratch(const Vkc& vkc, int num_spheres)
      : c0(3 * static_cast<size_t>(num_spheres)),
        c1(3 * static_cast<size_t>(num_spheres)),
        J(6, vkc.num_dofs()) {}
  std::vector<double> c0, c1;  // sphere centres at the block's waypoints (3S)
  Matrix6Xd J;                 // point Jacobian scratch
};

// row(0, col .. col+n) += uᵀ J_s, J_s the linear rows of the world point
// Jacobian of sphere s at `data`.
void AddSphereRow(const Vkc& vkc, const collision::SphereModel& spheres, const Data& data, int s,
                  const Eigen::Vector3d& u, Matrix6Xd& J, Eigen::MatrixXd& jacobian, int row,
                  int col) {
  const Eigen::Vector3d p_LoS_L(spheres.center_L[3 * s], spheres.center_L[3 * s + 1],
                                spheres.center_L[3 * s + 2]);
  PointJacobian(vkc.model, data, spheres.link[s], p_LoS_L, J);
  jacobian.block(row, col, 1, vkc.num_dofs()).noalias() += u.transpose() * J.topRows<3>();
}

// One hinge row per active sphere s of `indices` against a clearance d(c)
// with gradient ∇d at the sphere centre c (the ESDF; the floor plane):
// r_s = W ρ(r_s + η − d), ∂r_s/∂x = −W ρ' ∇dᵀ J_s. The world and floor terms.
template <typename Clearance>
int EvaluateSphereClearance(const trajopt::BlockInput& in, CollisionScratch& ws,
                            const collision::SphereModel& sp, const std::vector<int>& indices,
                            const CollisionTermOptions& options, Clearance clearance,
                            Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                            double* violation) {
  const Data& data = in.data(0);
  collision::ComputeSphereCenters(sp, data, ws.c0.data());
  const double eta = options.activation_distance, W = options.weight;
  const int n = in.vkc->num_dofs();
  double worst = -std::numeric_limits<double>::infinity();
  int m = 0;
  for (const int s : indices) {
    Eigen::Vector3d g;
    const double d = clearance(ws.c0.data() + 3 * s, g);
    worst = std::max(worst, sp.radius[s] - d);
    double drho = 0.0;
    const double rho = collision::HingeResidual(sp.radius[s] + eta - d, eta, &drho);
    if (drho == 0.0) continue;
    residual[m] = W * rho;
    if (jacobian != nullptr) {
      jacobian->block(m, 0, 1, n).setZero();
      AddSphereRow(*in.vkc, sp, data, s, -W * drho * g, ws.J, *jacobian, m, 0);
    }
    ++m;
  }
  *violation = worst;
  return m;
}

// The world terms' default sphere set: every sphere of the model.
std::vector<int> AllSpheres(const collision::SphereModel& spheres) {
  std::vector<int> all(spheres.num_spheres);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace

std::vector<int> WorldSphereIndices(const Vkc& vkc, const collision::SphereModel& spheres) {
  const Model& model = vkc.model;
  std::vector<char> fixed(model.num_links, 0);
  if (vkc.fixed_link >= 0 && vkc.constraint == ChainConstraint::kFixed) {
    fixed[vkc.fixed_link] = 1;
    // parent[i] < i: one pass marks the whole subtree of O'.
    for (int l = vkc.fixed_link + 1; l < model.num_links; ++l) {
      if (model.parent[l] >= 0 && fixed[model.parent[l]] &&
          model.joint_type[l] == JointType::kFixed)
        fixed[l] = 1;
    }
  }
  std::vector<int> out;
  out.reserve(spheres.num_spheres);
  for (int s = 0; s < spheres.num_spheres; ++s) {
    if (!fixed[spheres.link[s]]) out.push_back(s);
  }
  return out;
}

// ---------------------------------------------------------------------------

WorldCollisionTerm::WorldCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                                       std::shared_ptr<const sdf::Esdf> esdf,
                                       std::vector<int> world_spheres,
                                       const CollisionTermOptions& options)
    : spheres_(std::move(spheres)),
      esdf_(std::move(esdf)),
      view_(esdf_->view()),
      world_(std::move(world_spheres)),
      options_(options) {
  if (world_.empty()) world_ = AllSpheres(*spheres_);
}

std::unique_ptr<trajopt::TermScratch> WorldCollisionTerm::MakeScratch(const Vkc& vkc) const {
  return std::make_unique<CollisionScratch>(vkc, spheres_->num_spheres);
}

int WorldCollisionTerm::Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
                                 Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                 double* violation) const {
  auto esdf = [this](const double* c, Eigen::Vector3d& g) {
    return sdf::EsdfDistance(view_, c[0], c[1], c[2], g.data());
  };
  return EvaluateSphereClearance(in, *static_cast<CollisionScratch*>(scratch), *spheres_, world_,
                                 options_, esdf, residual, jacobian, violation);
}

// ---------------------------------------------------------------------------

SweptCollisionTerm::SweptCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                                       std::shared_ptr<const sdf::Esdf> esdf,
                                       std::vector<int> world_spheres,
                                       const CollisionTermOptions& options)
    : spheres_(std::move(spheres)),
      esdf_(std::move(esdf)),
      view_(esdf_->view()),
      world_(std::move(world_spheres)),
      options_(options) {
  options_.swept_samples = std::max(1, options_.swept_samples);
  if (world_.empty()) world_ = AllSpheres(*spheres_);
}

std::unique_ptr<trajopt::TermScratch> SweptCollisionTerm::MakeScratch(const Vkc& vkc) const {
  return std::make_unique<CollisionScratch>(vkc, spheres_->num_spheres);
}

int SweptCollisionTerm::Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
                                 Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                 double* violation) const {
  auto& ws = *static_cast<CollisionScratch*>(scratch);
  const collision::SphereModel& sp = *spheres_;
  collision::ComputeSphereCenters(sp, in.data(0), ws.c0.data());
  collision::ComputeSphereCenters(sp, in.data(1), ws.c1.data());
  const double eta = options_.activation_distance, W = options_.weight;
  const int k = options_.swept_samples;
  const int n = in.vkc->num_dofs();
  double worst = -std::numeric_limits<double>::infinity();
  int m = 0;
  for (const int s : world_) {
    const double* a = ws.c0.data() + 3 * s;
    const double* b = ws.c1.data() + 3 * s;
    for (int j = 1; j <= k; ++j) {
      const double tau = static_cast<double>(j) / (k + 1);
      const double p[3] = {(1 - tau) * a[0] + tau * b[0], (1 - tau) * a[1] + tau * b[1],
                           (1 - tau) * a[2] + tau * b[2]};
      double g[3];
      const double phi = sdf::EsdfDistance(view_, p[0], p[1], p[2], g);
      worst = std::max(worst, sp.radius[s] - phi);
      double drho = 0.0;
      const double rho = collision::HingeResidual(sp.radius[s] + eta - phi, eta, &drho);
      if (drho == 0.0) continue;
      residual[m] = W * rho;
      if (jacobian != nullptr) {
        jacobian->block(m, 0, 1, 2 * n).setZero();
        const Eigen::Vector3d u = -W * drho * Eigen::Vector3d(g[0], g[1], g[2]);
        AddSphereRow(*in.vkc, sp, in.data(0), s, (1 - tau) * u, ws.J, *jacobian, m, 0);
        AddSphereRow(*in.vkc, sp, in.data(1), s, tau * u, ws.J, *jacobian, m, n);
      }
      ++m;
    }
  }
  *violation = worst;
  return m;
}

// ---------------------------------------------------------------------------

std::vector<int> FloorSphereIndices(const Vkc& vkc, const collision::SphereModel& spheres,
                                    const std::vector<int>& world_spheres) {
  std::vector<char> resting(vkc.model.num_links, 0);
  for (const std::string& name : validate::FloorRestingLinks(vkc))
    resting[vkc.model.LinkIndex(name)] = 1;
  if (vkc.constraint == ChainConstraint::kFixed) {
    // A door or drawer of an object standing on the floor moves by q_O
    // alone, along the task's path: its covering spheres overshoot its
    // bottom edge (a fridge door 2 cm above the floor) into the floor at
    // every state. The exact validator checks those links against the floor.
    for (const VkcObjectLink& l : vkc.object_links) {
      if (l.link >= 0) resting[l.link] = 1;
    }
  }
  std::vector<int> out;
  for (const int s : world_spheres) {
    if (!resting[spheres.link[s]]) out.push_back(s);
  }
  return out;
}

FloorCollisionTerm::FloorCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                                       double floor_z, std::vector<int> floor_spheres,
                                       const CollisionTermOptions& options)
    : spheres_(std::move(spheres)),
      floor_z_(floor_z),
      floor_(std::move(floor_spheres)),
      options_(options) {}

std::unique_ptr<trajopt::TermScratch> FloorCollisionTerm::MakeScratch(const Vkc& vkc) const {
  return std::make_unique<CollisionScratch>(vkc, spheres_->num_spheres);
}

int FloorCollisionTerm::Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
                                 Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                 double* violation) const {
  auto plane = [this](const double* c, Eigen::Vector3d& g) {
    g = Eigen::Vector3d::UnitZ();
    return c[2] - floor_z_;  // signed distance of the centre to the plane
  };
  return EvaluateSphereClearance(in, *static_cast<CollisionScratch*>(scratch), *spheres_, floor_,
                                 options_, plane, residual, jacobian, violation);
}

// ---------------------------------------------------------------------------

SelfCollisionTerm::SelfCollisionTerm(std::shared_ptr<const collision::SphereModel> spheres,
                                     std::shared_ptr<const collision::SelfCollisionModel> self,
                                     const CollisionTermOptions& options)
    : spheres_(std::move(spheres)), self_(std::move(self)), options_(options) {}

std::unique_ptr<trajopt::TermScratch> SelfCollisionTerm::MakeScratch(const Vkc& vkc) const {
  return std::make_unique<CollisionScratch>(vkc, spheres_->num_spheres);
}

int SelfCollisionTerm::Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
                                Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                double* violation) const {
  auto& ws = *static_cast<CollisionScratch*>(scratch);
  const collision::SphereModel& sp = *spheres_;
  const collision::SelfCollisionModel& self = *self_;
  const Data& data = in.data(0);
  collision::ComputeSphereCenters(sp, data, ws.c0.data());
  const double eta = options_.activation_distance, W = options_.weight;
  const int n = in.vkc->num_dofs();
  const double* c = ws.c0.data();
  double worst = -std::numeric_limits<double>::infinity();
  int m = 0;
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int i = self.pair_a[p], j = self.pair_b[p];
    const Eigen::Vector3d delta(c[3 * i] - c[3 * j], c[3 * i + 1] - c[3 * j + 1],
                                c[3 * i + 2] - c[3 * j + 2]);
    const double dist = delta.norm();
    const double d = sp.radius[i] + sp.radius[j] + self.pair_buffer[p] - dist;
    worst = std::max(worst, d);
    double drho = 0.0;
    const double rho = collision::HingeResidual(d, eta, &drho);
    if (drho == 0.0) continue;
    residual[m] = W * rho;
    if (jacobian != nullptr) {
      jacobian->block(m, 0, 1, n).setZero();
      if (dist >= 1e-12) {
        // ∂d/∂c_i = −n, ∂d/∂c_j = +n.
        const Eigen::Vector3d u = W * drho * delta / dist;
        AddSphereRow(*in.vkc, sp, data, i, -u, ws.J, *jacobian, m, 0);
        AddSphereRow(*in.vkc, sp, data, j, u, ws.J, *jacobian, m, 0);
      }
    }
    ++m;
  }
  *violation = self.num_pairs() > 0 ? worst : -std::numeric_limits<double>::infinity();
  return m;
}

RampedCollisionTerm::RampedCollisionTerm(std::shared_ptr<const trajopt::ResidualTerm> inner,
                                         int ramp_start, double allowance_start, int ramp_goal,
                                         double allowance_goal)
    : inner_(std::move(inner)),
      ramp_start_(std::max(ramp_start, 0)),
      ramp_goal_(std::max(ramp_goal, 0)),
      allowance_start_(std::max(allowance_start, 0.0)),
      allowance_goal_(std::max(allowance_goal, 0.0)),
      name_(std::string(inner_->name()) + "_ramped") {}

std::pair<double, double> RampedCollisionTerm::Ramp(int first, int num_waypoints) const {
  double s = 1.0, allowance = 0.0;
  for (int t = first; t < first + inner_->span(); ++t) {
    const double s_start =
        ramp_start_ > 0 ? std::min(1.0, static_cast<double>(t) / ramp_start_) : 1.0;
    const double s_goal =
        ramp_goal_ > 0 ? std::min(1.0, static_cast<double>(num_waypoints - 1 - t) / ramp_goal_)
                       : 1.0;
    const double s_t = std::min(s_start, s_goal);
    if (s_t < s) {
      s = s_t;
      allowance = std::max((1.0 - s_start) * allowance_start_, (1.0 - s_goal) * allowance_goal_);
    }
  }
  return {std::max(s, 0.0), allowance};
}

int RampedCollisionTerm::Evaluate(const trajopt::BlockInput& in, trajopt::TermScratch* scratch,
                                  Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian,
                                  double* violation) const {
  const int m = inner_->Evaluate(in, scratch, residual, jacobian, violation);
  const auto [s, allowance] = Ramp(in.first, in.num_waypoints);
  if (s < 1.0) {
    residual.head(m) *= s;
    if (jacobian != nullptr) jacobian->topRows(m) *= s;
  }
  *violation -= allowance;
  return m;
}

}  // namespace automoma::tasks
