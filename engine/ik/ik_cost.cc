#include "engine/ik/ik_cost.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace automoma {
namespace {

class ScalarCostTerm final : public IkCostTerm {
 public:
  struct Scratch : Workspace {
    explicit Scratch(int n) : gradient(n), empty(0) {}
    Eigen::VectorXd gradient;
    Eigen::VectorXd empty;
  };

  ScalarCostTerm(std::string name, IkScalarCost cost, double tolerance)
      : name_(std::move(name)), cost_(std::move(cost)), tolerance_(tolerance) {}

  std::string_view name() const override { return name_; }
  int num_residuals(const Model&) const override { return 1; }
  double tolerance() const override { return tolerance_; }
  std::unique_ptr<Workspace> NewWorkspace(const Model& model) const override {
    return std::make_unique<Scratch>(model.num_dofs);
  }

  void Evaluate(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                Workspace* workspace, Eigen::Ref<Eigen::VectorXd> residual,
                Eigen::Ref<Eigen::MatrixXd>* jacobian) const override {
    auto& scratch = *static_cast<Scratch*>(workspace);
    if (jacobian == nullptr) {
      const double c = cost_(model, data, x, scratch.empty);
      residual[0] = std::sqrt(2.0 * std::max(0.0, c));
      return;
    }
    const double c = cost_(model, data, x, scratch.gradient);
    const double r = std::sqrt(2.0 * std::max(0.0, c));
    residual[0] = r;
    if (r > 0.0) {
      jacobian->row(0) = scratch.gradient.transpose() / r;
    } else {
      jacobian->row(0).setZero();
    }
  }

 private:
  std::string name_;
  IkScalarCost cost_;
  double tolerance_;
};

struct HalfSpaceScratch : IkCostTerm::Workspace {
  explicit HalfSpaceScratch(int n) : J(6, n) {}
  Matrix6Xd J;
};

}  // namespace

std::shared_ptr<const IkCostTerm> MakeScalarCostTerm(std::string name, IkScalarCost cost,
                                                     double tolerance) {
  return std::make_shared<ScalarCostTerm>(std::move(name), std::move(cost), tolerance);
}

HalfSpaceCost::HalfSpaceCost(int link, const Eigen::Vector3d& p_LQ, const Eigen::Vector3d& n_W,
                             double c, double weight, double tolerance)
    : link_(link),
      p_LQ_(p_LQ),
      n_W_(n_W.normalized()),
      c_(c),
      weight_(weight),
      tolerance_(tolerance) {}

std::unique_ptr<IkCostTerm::Workspace> HalfSpaceCost::NewWorkspace(const Model& model) const {
  return std::make_unique<HalfSpaceScratch>(model.num_dofs);
}

void HalfSpaceCost::Evaluate(const Model& model, const Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>&, Workspace* workspace,
                             Eigen::Ref<Eigen::VectorXd> residual,
                             Eigen::Ref<Eigen::MatrixXd>* jacobian) const {
  assert(link_ >= 0 && link_ < model.num_links);
  const Eigen::Vector3d p_WQ = data.X_WL[link_] * p_LQ_;
  const double violation = c_ - n_W_.dot(p_WQ);
  residual[0] = weight_ * std::max(0.0, violation);
  if (jacobian == nullptr) return;
  if (violation <= 0.0) {
    jacobian->row(0).setZero();
    return;
  }
  auto& scratch = *static_cast<HalfSpaceScratch*>(workspace);
  PointJacobian(model, data, link_, p_LQ_, scratch.J);
  jacobian->row(0).noalias() = -weight_ * n_W_.transpose() * scratch.J.topRows<3>();
}

}  // namespace automoma
