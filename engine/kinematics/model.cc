#include "engine/kinematics/model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <thread>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"

namespace automoma {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLockTolerance = 1e-9;

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

bool IsActuated(JointType t) { return t != JointType::kFixed; }

// k when the unit axis is ±e_k exactly (the common URDF case), else -1.
inline int AlignedAxis(const Eigen::Vector3d& a) {
  if (a.y() == 0.0 && a.z() == 0.0) return 0;
  if (a.x() == 0.0 && a.z() == 0.0) return 1;
  if (a.x() == 0.0 && a.y() == 0.0) return 2;
  return -1;
}

// X_JC = M(axis, value) for a joint of `type`.
Eigen::Isometry3d JointMotion(JointType type, const Eigen::Vector3d& axis, double value) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (type == JointType::kPrismatic) M.translation() = axis * value;
  if (type == JointType::kRevolute || type == JointType::kContinuous) {
    M.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  }
  return M;
}

// How the value of one joint follows q: a DoF (master) with multiplier and
// offset, or a constant (locked, or mimicking a locked joint).
struct JointSource {
  bool constant = false;
  double value = 0.0;  // when constant
  std::string master;  // when not constant: the actuated joint it follows
  double multiplier = 1.0;
  double offset = 0.0;
};

// Runs `body(begin, end)` over [0, n) split into contiguous chunks, one per thread.
template <typename Body>
void ParallelChunks(int n, int num_threads, const Body& body) {
  const int threads = std::clamp(num_threads, 1, std::max(1, n));
  if (threads == 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  const int chunk = (n + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int begin = std::min(n, t * chunk);
    const int end = std::min(n, begin + chunk);
    if (begin < end) workers.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(0, std::min(n, chunk));
  for (std::thread& w : workers) w.join();
}

// Errors of one CompileModel call, prefixed with the call and the tree's name.
class CompileError {
 public:
  explicit CompileError(const KinematicTree& tree)
      : where_(tree.name.empty() ? "CompileModel"
                                 : absl::StrCat("CompileModel('", tree.name, "')")) {}
  template <typename... Parts>
  absl::Status operator()(const Parts&... parts) const {
    return absl::InvalidArgumentError(absl::StrCat(where_, ": ", parts...));
  }

 private:
  std::string where_;
};

// The tree's links and joints by name and how they connect.
struct TreeIndex {
  std::unordered_map<std::string, int> link_index, joint_index;
  std::vector<int> parent_joint;               // per tree link: the joint it is the child of, or -1
  std::vector<std::vector<int>> child_joints;  // per tree link, in joint order
  std::string root_name;
  int root = -1;           // tree link index
  std::vector<int> order;  // tree link indices, depth-first preorder from the root
};

// Indexes the tree and checks that names are unique, joints join known links
// and every link has at most one parent; finds the root.
absl::StatusOr<TreeIndex> IndexTree(const KinematicTree& tree, const CompileError& error) {
  if (tree.links.empty()) return error("the tree has no links");
  TreeIndex index;
  for (int i = 0; i < static_cast<int>(tree.links.size()); ++i) {
    if (!index.link_index.emplace(tree.links[i].name, i).second) {
      return error("duplicate link '", tree.links[i].name, "'");
    }
  }
  index.parent_joint.assign(tree.links.size(), -1);
  index.child_joints.resize(tree.links.size());
  for (int j = 0; j < static_cast<int>(tree.joints.size()); ++j) {
    const JointDescription& joint = tree.joints[j];
    if (!index.joint_index.emplace(joint.name, j).second)
      return error("duplicate joint '", joint.name, "'");
    auto p = index.link_index.find(joint.parent_link);
    auto c = index.link_index.find(joint.child_link);
    if (p == index.link_index.end()) {
      return error("joint '", joint.name, "': unknown parent link '", joint.parent_link, "'");
    }
    if (c == index.link_index.end()) {
      return error("joint '", joint.name, "': unknown child link '", joint.child_link, "'");
    }
    if (index.parent_joint[c->second] >= 0) {
      return error("link '", joint.child_link, "' is the child of joints '",
                   tree.joints[index.parent_joint[c->second]].name, "' and '", joint.name, "'");
    }
    index.parent_joint[c->second] = j;
    index.child_joints[p->second].push_back(j);
  }
  index.root_name = tree.root_link;
  if (index.root_name.empty()) {
    for (size_t i = 0; i < tree.links.size(); ++i) {
      if (index.parent_joint[i] < 0) {
        if (!index.root_name.empty())
          return error("no root_link given and several links have no parent");
        index.root_name = tree.links[i].name;
      }
    }
  }
  auto root_it = index.link_index.find(index.root_name);
  if (root_it == index.link_index.end())
    return error("root link '", index.root_name, "' is not a link of the tree");
  if (index.parent_joint[root_it->second] >= 0) {
    return error("root link '", index.root_name, "' is the child of joint '",
                 tree.joints[index.parent_joint[root_it->second]].name, "'");
  }
  index.root = root_it->second;
  return index;
}

// Depth-first preorder from the root, children in joint order, into
// index.order; every link must be reached (one tree, no cycle).
absl::Status OrderLinks(const KinematicTree& tree, const CompileError& error, TreeIndex& index) {
  std::vector<int>& order = index.order;
  order.reserve(tree.links.size());
  std::vector<int> stack = {index.root};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    order.push_back(l);
    const std::vector<int>& cj = index.child_joints[l];
    for (auto it = cj.rbegin(); it != cj.rend(); ++it) {
      stack.push_back(index.link_index.at(tree.joints[*it].child_link));
    }
  }
  if (order.size() != tree.links.size()) {
    std::vector<bool> reached(tree.links.size(), false);
    for (int l : order) reached[l] = true;
    for (size_t i = 0; i < tree.links.size(); ++i) {
      if (!reached[i]) {
        return error("link '", tree.links[i].name, "' is not connected to root '", index.root_name,
                     "' (or lies on a cycle)");
      }
    }
  }
  return absl::OkStatus();
}

// Origins, axes, limits and mimics of every joint.
absl::Status CheckJoints(const KinematicTree& tree, const TreeIndex& index,
                         const CompileError& error) {
  for (const JointDescription& joint : tree.joints) {
    if (!IsFinite(joint.X_PJ)) return error("joint '", joint.name, "': non-finite origin");
    if (!IsActuated(joint.type)) continue;
    if (!joint.axis.allFinite() || joint.axis.norm() < 1e-12) {
      return error("joint '", joint.name, "': zero or non-finite axis");
    }
    if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      if (!joint.limits) {
        return error("joint '", joint.name,
                     "': ", joint.type == JointType::kRevolute ? "revolute" : "prismatic",
                     " joint without limits");
      }
      if (std::isnan(joint.limits->lower) || std::isnan(joint.limits->upper) ||
          joint.limits->lower > joint.limits->upper) {
        return error("joint '", joint.name, "': invalid limits [", joint.limits->lower, ", ",
                     joint.limits->upper, "]");
      }
    }
    if (joint.limits && (std::isnan(joint.limits->velocity) || joint.limits->velocity < 0)) {
      return error("joint '", joint.name, "': invalid velocity limit ", joint.limits->velocity);
    }
    if (joint.mimic) {
      if (!std::isfinite(joint.mimic->multiplier) || !std::isfinite(joint.mimic->offset)) {
        return error("joint '", joint.name, "': non-finite mimic multiplier/offset");
      }
      auto m = index.joint_index.find(joint.mimic->joint);
      if (m == index.joint_index.end()) {
        return error("joint '", joint.name, "' mimics unknown joint '", joint.mimic->joint, "'");
      }
      if (!IsActuated(tree.joints[m->second].type)) {
        return error("joint '", joint.name, "' mimics fixed joint '", joint.mimic->joint, "'");
      }
    }
  }
  return absl::OkStatus();
}

// Every locked joint exists, moves, and is locked at a finite value within its limits.
absl::Status CheckLockedJoints(const KinematicTree& tree, const TreeIndex& index,
                               const CompileOptions& options, const CompileError& error) {
  for (const auto& [name, value] : options.locked_joints) {
    auto it = index.joint_index.find(name);
    if (it == index.joint_index.end())
      return error("locked joint '", name, "' is not a joint of the tree");
    const JointDescription& joint = tree.joints[it->second];
    if (!IsActuated(joint.type)) return error("locked joint '", name, "' is a fixed joint");
    if (!std::isfinite(value)) return error("locked joint '", name, "': non-finite value");
    if (joint.limits && (value < joint.limits->lower - kLockTolerance ||
                         value > joint.limits->upper + kLockTolerance)) {
      return error("locked joint '", name, "': value ", value, " outside its limits [",
                   joint.limits->lower, ", ", joint.limits->upper, "]");
    }
  }
  return absl::OkStatus();
}

// The source of actuated joint j: its own DoF, its lock, or (through a chain
// of mimics, `visiting` guarding against cycles) its master's.
absl::StatusOr<JointSource> ResolveJointSource(const KinematicTree& tree, const TreeIndex& index,
                                               const CompileOptions& options,
                                               const CompileError& error, int j,
                                               std::set<int>& visiting) {
  const JointDescription& joint = tree.joints[j];
  if (!joint.mimic) {
    JointSource s;
    if (auto lock = options.locked_joints.find(joint.name); lock != options.locked_joints.end()) {
      s.constant = true;
      s.value = lock->second;
    } else {
      s.master = joint.name;
    }
    return s;
  }
  if (!visiting.insert(j).second)
    return error("mimic joints form a cycle through '", joint.name, "'");
  const int master = index.joint_index.at(joint.mimic->joint);
  AUTOMOMA_ASSIGN_OR_RETURN(JointSource m,
                            ResolveJointSource(tree, index, options, error, master, visiting));
  JointSource s;
  const double a = joint.mimic->multiplier, b = joint.mimic->offset;
  if (m.constant) {
    s.constant = true;
    s.value = a * m.value + b;
  } else {
    s.master = m.master;
    s.multiplier = a * m.multiplier;
    s.offset = a * m.offset + b;
  }
  if (auto lock = options.locked_joints.find(joint.name); lock != options.locked_joints.end()) {
    if (!s.constant) {
      return error("locked joint '", joint.name, "' mimics '", s.master,
                   "', which is not locked; lock '", s.master, "' instead");
    }
    if (std::abs(lock->second - s.value) > kLockTolerance) {
      return error("locked joint '", joint.name, "': value ", lock->second,
                   " disagrees with its mimic value ", s.value);
    }
  }
  return s;
}

using JointSources = std::unordered_map<std::string, JointSource>;  // by actuated joint name

// Mimic chains and locks resolved into a JointSource per actuated joint.
absl::StatusOr<JointSources> ResolveJointSources(const KinematicTree& tree, const TreeIndex& index,
                                                 const CompileOptions& options,
                                                 const CompileError& error) {
  JointSources source;
  for (int j = 0; j < static_cast<int>(tree.joints.size()); ++j) {
    if (!IsActuated(tree.joints[j].type)) continue;
    std::set<int> visiting;
    AUTOMOMA_ASSIGN_OR_RETURN(JointSource s,
                              ResolveJointSource(tree, index, options, error, j, visiting));
    source.emplace(tree.joints[j].name, std::move(s));
  }
  return source;
}

// DoF joint names: the joints that are their own master, in link order, or
// options.dof_order when given (which must list exactly those).
absl::StatusOr<std::vector<std::string>> DofOrder(const KinematicTree& tree, const TreeIndex& index,
                                                  const JointSources& source,
                                                  const CompileOptions& options,
                                                  const CompileError& error) {
  std::vector<std::string> dofs;
  for (int l : index.order) {
    const int j = index.parent_joint[l];
    if (j < 0 || !IsActuated(tree.joints[j].type)) continue;
    const JointSource& s = source.at(tree.joints[j].name);
    if (!s.constant && s.master == tree.joints[j].name) dofs.push_back(s.master);
  }
  if (options.dof_order.empty()) return dofs;
  std::set<std::string> expected(dofs.begin(), dofs.end());
  std::set<std::string> given;
  for (const std::string& name : options.dof_order) {
    if (!expected.contains(name)) {
      return error("dof_order entry '", name, "' is not an actuated, unlocked, non-mimic joint");
    }
    if (!given.insert(name).second) return error("dof_order lists '", name, "' twice");
  }
  if (given.size() != expected.size()) {
    std::vector<std::string> missing;
    for (const std::string& name : dofs) {
      if (!given.contains(name)) missing.push_back(name);
    }
    return error("dof_order misses ", absl::StrJoin(missing, ", "));
  }
  return options.dof_order;
}

// Per-link tables of the model, in index.order: names, parents, joint
// origins (locked joints folded in), axes and DoF mapping.
void FillLinks(const KinematicTree& tree, const TreeIndex& index, const JointSources& source,
               const std::vector<std::string>& dofs, Model& model) {
  std::unordered_map<std::string, int> dof_index;
  for (int d = 0; d < static_cast<int>(dofs.size()); ++d) dof_index[dofs[d]] = d;
  const std::vector<int>& order = index.order;
  const int n = model.num_links;
  model.link_names.resize(n);
  model.joint_names.resize(n);
  model.parent.assign(n, -1);
  model.joint_type.assign(n, JointType::kFixed);
  model.X_PJ.assign(n, Eigen::Isometry3d::Identity());
  model.axis.assign(n, Eigen::Vector3d::UnitZ());
  model.dof_of_link.assign(n, -1);
  model.dof_multiplier.assign(n, 1.0);
  model.dof_offset.assign(n, 0.0);
  std::vector<int> model_index_of_tree_link(tree.links.size(), -1);
  for (int i = 0; i < n; ++i) model_index_of_tree_link[order[i]] = i;
  for (int i = 0; i < n; ++i) {
    const int l = order[i];
    model.link_names[i] = tree.links[l].name;
    const int j = index.parent_joint[l];
    if (j < 0) continue;
    const JointDescription& joint = tree.joints[j];
    model.joint_names[i] = joint.name;
    model.parent[i] = model_index_of_tree_link[index.link_index.at(joint.parent_link)];
    assert(model.parent[i] < i);
    model.X_PJ[i] = joint.X_PJ;
    if (!IsActuated(joint.type)) continue;
    const Eigen::Vector3d axis = joint.axis.normalized();
    const JointSource& s = source.at(joint.name);
    if (s.constant) {
      model.X_PJ[i] = joint.X_PJ * JointMotion(joint.type, axis, s.value);
      model.X_PJ[i].makeAffine();
      continue;
    }
    model.joint_type[i] = joint.type;
    model.axis[i] = axis;
    model.dof_of_link[i] = dof_index.at(s.master);
    model.dof_multiplier[i] = s.multiplier;
    model.dof_offset[i] = s.offset;
  }
}

// Per-DoF tables: names, types, position limits (±∞ for continuous joints)
// and velocity limits (∞ where none is given).
void FillDofs(const KinematicTree& tree, const TreeIndex& index,
              const std::vector<std::string>& dofs, Model& model) {
  model.dof_names = dofs;
  model.lower.resize(model.num_dofs);
  model.upper.resize(model.num_dofs);
  model.velocity_limit.resize(model.num_dofs);
  model.dof_type.resize(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    const JointDescription& joint = tree.joints[index.joint_index.at(dofs[d])];
    model.dof_type[d] = joint.type;
    if (joint.type == JointType::kContinuous) {
      model.lower[d] = -kInf;
      model.upper[d] = kInf;
    } else {
      model.lower[d] = joint.limits->lower;
      model.upper[d] = joint.limits->upper;
    }
    const double v = joint.limits ? joint.limits->velocity : 0.0;
    model.velocity_limit[d] = v > 0.0 ? v : kInf;
  }
}

}  // namespace

int Model::LinkIndex(std::string_view link_name) const {
  for (int i = 0; i < num_links; ++i) {
    if (link_names[i] == link_name) return i;
  }
  return -1;
}

int Model::DofIndex(std::string_view dof_name) const {
  for (int i = 0; i < num_dofs; ++i) {
    if (dof_names[i] == dof_name) return i;
  }
  return -1;
}

absl::StatusOr<Model> CompileModel(const KinematicTree& tree, const CompileOptions& options) {
  const CompileError error(tree);
  AUTOMOMA_ASSIGN_OR_RETURN(TreeIndex index, IndexTree(tree, error));
  AUTOMOMA_RETURN_IF_ERROR(OrderLinks(tree, error, index));
  AUTOMOMA_RETURN_IF_ERROR(CheckJoints(tree, index, error));
  AUTOMOMA_RETURN_IF_ERROR(CheckLockedJoints(tree, index, options, error));
  AUTOMOMA_ASSIGN_OR_RETURN(const JointSources source,
                            ResolveJointSources(tree, index, options, error));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<std::string> dofs,
                            DofOrder(tree, index, source, options, error));
  Model model;
  model.name = tree.name;
  model.num_links = static_cast<int>(index.order.size());
  model.num_dofs = static_cast<int>(dofs.size());
  FillLinks(tree, index, source, dofs, model);
  FillDofs(tree, index, dofs, model);
  return model;
}

Data::Data(const Model& model)
    : X_WL(model.num_links, Eigen::Isometry3d::Identity()),
      joint_value(Eigen::VectorXd::Zero(model.num_links)) {}

void ForwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Isometry3d& X_WB) {
  assert(q.size() == model.num_dofs);
  assert(static_cast<int>(data.X_WL.size()) == model.num_links);
  const int n = model.num_links;
  if (n == 0) return;
  data.X_WL[0] = X_WB * model.X_PJ[0];
  data.joint_value[0] = 0.0;
  for (int i = 1; i < n; ++i) {
    const Eigen::Isometry3d& X_WP = data.X_WL[model.parent[i]];
    const Eigen::Isometry3d& X_PJ = model.X_PJ[i];
    Eigen::Isometry3d& X_WC = data.X_WL[i];
    const int d = model.dof_of_link[i];
    if (d < 0) {
      data.joint_value[i] = 0.0;
      X_WC.linear().noalias() = X_WP.linear() * X_PJ.linear();
      X_WC.translation().noalias() = X_WP.linear() * X_PJ.translation();
      X_WC.translation() += X_WP.translation();
      continue;
    }
    const double v = model.dof_multiplier[i] * q[d] + model.dof_offset[i];
    data.joint_value[i] = v;
    const Eigen::Vector3d& a = model.axis[i];
    if (model.joint_type[i] == JointType::kPrismatic) {
      X_WC.linear().noalias() = X_WP.linear() * X_PJ.linear();
      X_WC.translation().noalias() = X_WP.linear() * X_PJ.translation();
      X_WC.translation().noalias() += X_WC.linear() * (v * a);
      X_WC.translation() += X_WP.translation();
      continue;
    }
    X_WC.translation().noalias() = X_WP.linear() * X_PJ.translation();
    X_WC.translation() += X_WP.translation();
    double s = std::sin(v);
    const double c = std::cos(v);
    if (const int k = AlignedAxis(a); k >= 0) {
      // R_WC = R_WJ · R_k(±v): rotate two columns of R_WJ in place.
      X_WC.linear().noalias() = X_WP.linear() * X_PJ.linear();
      if (a[k] < 0) s = -s;
      const int ci = (k + 1) % 3, cj = (k + 2) % 3;
      const Eigen::Vector3d ri = X_WC.linear().col(ci), rj = X_WC.linear().col(cj);
      X_WC.linear().col(ci) = c * ri + s * rj;
      X_WC.linear().col(cj) = c * rj - s * ri;
    } else {
      // Rodrigues: R_JC = c·I + s·[a]× + (1 − c)·a·aᵀ.
      const double t = 1.0 - c;
      Eigen::Matrix3d R_JC;
      R_JC << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
          t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
          t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
      const Eigen::Matrix3d R_WJ = X_WP.linear() * X_PJ.linear();
      X_WC.linear().noalias() = R_WJ * R_JC;
    }
  }
}

void PointJacobian(const Model& model, const Data& data, int link, const Eigen::Vector3d& p_LQ,
                   Eigen::Ref<Matrix6Xd> J) {
  assert(link >= 0 && link < model.num_links);
  assert(J.cols() == model.num_dofs);
  J.setZero();
  const Eigen::Vector3d p_WQ = data.X_WL[link] * p_LQ;
  for (int k = link; k >= 0; k = model.parent[k]) {
    const int d = model.dof_of_link[k];
    if (d < 0) continue;
    const Eigen::Isometry3d& X_WC = data.X_WL[k];
    const Eigen::Vector3d a_W = model.dof_multiplier[k] * (X_WC.linear() * model.axis[k]);
    if (model.joint_type[k] == JointType::kPrismatic) {
      J.col(d).head<3>() += a_W;
    } else {
      J.col(d).head<3>() += a_W.cross(p_WQ - X_WC.translation());
      J.col(d).tail<3>() += a_W;
    }
  }
}

void ForwardKinematicsBatch(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            int link, std::vector<Eigen::Isometry3d>& X_WL_out, int num_threads) {
  assert(Q.rows() == model.num_dofs);
  assert(link >= 0 && link < model.num_links);
  const int N = static_cast<int>(Q.cols());
  X_WL_out.resize(N);
  ParallelChunks(N, num_threads, [&](int begin, int end) {
    Data data(model);
    for (int k = begin; k < end; ++k) {
      ForwardKinematics(model, data, Q.col(k));
      X_WL_out[k] = data.X_WL[link];
    }
  });
}

Eigen::VectorXd NeutralConfiguration(const Model& model) {
  return Eigen::VectorXd::Zero(model.num_dofs).cwiseMax(model.lower).cwiseMin(model.upper);
}

void LinkJacobian(const Model& model, const Data& data, int link, JacobianFrame frame,
                  Eigen::Ref<Matrix6Xd> J) {
  PointJacobian(model, data, link, Eigen::Vector3d::Zero(), J);
  if (frame == JacobianFrame::kLocal) {
    const Eigen::Matrix3d R_LW = data.X_WL[link].linear().transpose();
    for (int d = 0; d < J.cols(); ++d) {
      const Eigen::Vector3d v = R_LW * J.col(d).head<3>();
      const Eigen::Vector3d w = R_LW * J.col(d).tail<3>();
      J.col(d).head<3>() = v;
      J.col(d).tail<3>() = w;
    }
  }
}

void ForwardKinematicsJacobianBatch(const Model& model, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    int link, const Eigen::Vector3d& p_LQ,
                                    std::vector<Eigen::Isometry3d>& X_WL_out,
                                    Eigen::MatrixXd& J_out, int num_threads) {
  assert(Q.rows() == model.num_dofs);
  assert(link >= 0 && link < model.num_links);
  const int N = static_cast<int>(Q.cols());
  const int nv = model.num_dofs;
  X_WL_out.resize(N);
  J_out.resize(6, static_cast<Eigen::Index>(N) * nv);
  ParallelChunks(N, num_threads, [&](int begin, int end) {
    Data data(model);
    for (int k = begin; k < end; ++k) {
      ForwardKinematics(model, data, Q.col(k));
      X_WL_out[k] = data.X_WL[link];
      PointJacobian(model, data, link, p_LQ,
                    J_out.middleCols(static_cast<Eigen::Index>(k) * nv, nv));
    }
  });
}

}  // namespace automoma
