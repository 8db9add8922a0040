#include "server/wire_conversion.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"

namespace automoma::server {

absl::StatusOr<Eigen::Isometry3d> PoseFromWire(const v1::Pose& pose, const std::string& field) {
  const auto& p = pose.position();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".position has a non-finite component"));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.x(), p.y(), p.z());
  if (pose.has_orientation()) {
    const auto& q = pose.orientation();
    Eigen::Quaterniond quat(q.w(), q.x(), q.y(), q.z());
    if (!quat.coeffs().allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".orientation has a non-finite component"));
    }
    const double norm = quat.norm();
    if (norm < 0.9 || norm > 1.1) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".orientation (w, x, y, z) has norm ", norm, "; expected a unit quaternion"));
    }
    X.linear() = quat.normalized().toRotationMatrix();
  }
  return X;
}

void PoseToWire(const Eigen::Isometry3d& X, v1::Pose* pose) {
  pose->mutable_position()->set_x(X.translation().x());
  pose->mutable_position()->set_y(X.translation().y());
  pose->mutable_position()->set_z(X.translation().z());
  Eigen::Quaterniond q(X.linear());
  if (q.w() < 0) q.coeffs() *= -1;  // canonical hemisphere, w >= 0
  pose->mutable_orientation()->set_w(q.w());
  pose->mutable_orientation()->set_x(q.x());
  pose->mutable_orientation()->set_y(q.y());
  pose->mutable_orientation()->set_z(q.z());
}

absl::StatusOr<std::map<std::string, double>> JointMapFromWire(const v1::JointVector& joints, const std::string& field) {
  if (joints.names_size() != joints.values_size()) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", joints.names_size(), " names but ",
                                                   joints.values_size(), " values"));
  }
  std::map<std::string, double> out;
  for (int i = 0; i < joints.names_size(); ++i) {
    if (!std::isfinite(joints.values(i))) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": value of '", joints.names(i), "' is not finite"));
    }
    if (!out.emplace(joints.names(i), joints.values(i)).second) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": joint '", joints.names(i), "' is named twice"));
    }
  }
  return out;
}

absl::StatusOr<Eigen::VectorXd> StateFromWire(const v1::JointVector& joints, const std::vector<std::string>& dof_names,
                                              const std::string& field) {
  auto values = JointMapFromWire(joints, field);
  if (!values.ok()) return values.status();
  const size_t named = values->size();
  Eigen::VectorXd x(dof_names.size());
  for (size_t i = 0; i < dof_names.size(); ++i) {
    auto it = values->find(dof_names[i]);
    if (it == values->end()) {
      return absl::InvalidArgumentError(absl::StrCat(field, " names ", named, " joints but the model has ",
                                                     dof_names.size(), " DoF; '", dof_names[i], "' is missing"));
    }
    x[i] = it->second;
    values->erase(it);
  }
  if (!values->empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": '", values->begin()->first, "' is not a DoF of the model"));
  }
  return x;
}

void StateToWire(const Eigen::VectorXd& x, const std::vector<std::string>& dof_names, v1::JointVector* joints) {
  for (size_t i = 0; i < dof_names.size(); ++i) {
    joints->add_names(dof_names[i]);
    joints->add_values(x[i]);
  }
}

absl::StatusOr<IkGoal> IkGoalFromWire(const v1::IkGoal& wire, const ModelHandle& handle, int index) {
  const Model& model = *handle.model;
  const std::string field = absl::StrCat("goals[", index, "]");
  IkGoal goal;
  goal.stream_index = index;
  switch (wire.target_case()) {
    case v1::IkGoal::kLinkPose: {
      const v1::FramedPose& target = wire.link_pose();
      std::string frame = target.frame();
      if (frame.empty() && handle.robot) frame = handle.robot->end_effector_link;
      PoseTarget pose;
      pose.link = model.LinkIndex(frame);
      if (pose.link < 0) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".link_pose.frame: '", frame, "' is not a link of the model"));
      }
      if (!target.parent_frame().empty() && target.parent_frame() != "world") {
        return absl::InvalidArgumentError(absl::StrCat(field, ".link_pose.parent_frame: '", target.parent_frame(),
                                                       "' is not supported; targets are in 'world'"));
      }
      if (!target.has_pose()) return absl::InvalidArgumentError(absl::StrCat(field, ".link_pose.pose is missing"));
      auto X = PoseFromWire(target.pose(), absl::StrCat(field, ".link_pose.pose"));
      if (!X.ok()) return X.status();
      pose.X_WT = *X;
      if (!wire.axis_mask().empty()) {
        if (wire.axis_mask_size() != 6) {
          return absl::InvalidArgumentError(absl::StrCat(field, ".axis_mask has ", wire.axis_mask_size(),
                                                         " values; expected 6 (x, y, z, rx, ry, rz) or none"));
        }
        int rotations = 0;
        for (int k = 0; k < 6; ++k) {
          const double m = wire.axis_mask(k);
          if (m != 0.0 && m != 1.0) {
            return absl::InvalidArgumentError(absl::StrCat(field, ".axis_mask[", k, "] is ", m, "; expected 0 or 1"));
          }
          pose.mask[k] = m == 1.0;
          if (k >= 3 && pose.mask[k]) ++rotations;
        }
        if (rotations == 1) {
          return absl::InvalidArgumentError(absl::StrCat(
              field, ".axis_mask constrains one rotation axis, which does not define a set of orientations (use 0, 2 or 3)"));
        }
      }
      goal.poses.push_back(pose);
      break;
    }
    case v1::IkGoal::kObjectState: {
      if (handle.vkc == nullptr) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".object_state needs a VKC model (a vkc- id); this is a ", handle.kind));
      }
      if (!wire.axis_mask().empty()) {
        return absl::InvalidArgumentError(absl::StrCat(field, ".axis_mask applies to link_pose goals only"));
      }
      auto values = JointMapFromWire(wire.object_state(), absl::StrCat(field, ".object_state"));
      if (!values.ok()) return values.status();
      auto made = MakeVkcGoal(*handle.vkc, *values);
      if (!made.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(field, ".object_state: ", made.status().message()));
      }
      goal.fixed_dofs = std::move(made->fixed_dofs);
      break;
    }
    default:
      return absl::InvalidArgumentError(absl::StrCat(field, " has no target: set link_pose or object_state"));
  }
  if (wire.seeds_size() > 0) {
    goal.seeds.resize(model.num_dofs, wire.seeds_size());
    for (int k = 0; k < wire.seeds_size(); ++k) {
      auto q = StateFromWire(wire.seeds(k), model.dof_names, absl::StrCat(field, ".seeds[", k, "]"));
      if (!q.ok()) return q.status();
      goal.seeds.col(k) = *q;
    }
  }
  return goal;
}

absl::StatusOr<IkOptions> IkOptionsFromWire(const v1::IkOptions& wire, const ModelHandle& handle) {
  constexpr uint32_t kMaxSeeds = 1 << 20, kMaxIterations = 100000;
  IkOptions o;
  if (wire.num_seeds() > kMaxSeeds) {
    return absl::InvalidArgumentError(absl::StrCat("options.num_seeds ", wire.num_seeds(), " exceeds ", kMaxSeeds));
  }
  if (wire.max_iterations() > kMaxIterations) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.max_iterations ", wire.max_iterations(), " exceeds ", kMaxIterations));
  }
  if (wire.max_clusters() > kMaxSeeds) {
    return absl::InvalidArgumentError(absl::StrCat("options.max_clusters ", wire.max_clusters(), " exceeds ", kMaxSeeds));
  }
  if (wire.num_seeds() > 0) o.num_seeds = static_cast<int>(wire.num_seeds());
  o.enough_solutions = wire.max_solutions() > 0 ? static_cast<int>(std::min(wire.max_solutions(), kMaxSeeds)) : 1;
  o.max_clusters = static_cast<int>(wire.max_clusters());
  if (wire.max_iterations() > 0) o.max_iterations = static_cast<int>(wire.max_iterations());
  auto tolerance = [](double value, double fallback, const char* name, const char* unit) -> absl::StatusOr<double> {
    if (value == 0.0) return fallback;
    if (!(value > 0.0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.", name, " must be positive and finite (", unit, "; 0 = default), got ", value));
    }
    return value;
  };
  auto position = tolerance(wire.position_tolerance(), 0.005, "position_tolerance", "m");
  if (!position.ok()) return position.status();
  auto rotation = tolerance(wire.rotation_tolerance(), 0.05, "rotation_tolerance", "rad");
  if (!rotation.ok()) return rotation.status();
  o.tolerance = {*position, *rotation};
  if (wire.time_budget_s() != 0.0) {
    if (!(wire.time_budget_s() > 0.0) || !std::isfinite(wire.time_budget_s())) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.time_budget_s must be positive and finite (s; 0 = none), got ", wire.time_budget_s()));
    }
    o.time_budget_s = wire.time_budget_s();
  }
  if (wire.check_collision()) {
    return absl::UnimplementedError("options.check_collision is not served by this build yet (IK without collision costs)");
  }
  o.random_seed = wire.random_seed();
  o.num_threads = 1;
  if (handle.robot) {
    if (handle.vkc != nullptr) {
      auto weights = RobotVectorToVkc(*handle.vkc, handle.robot->model, handle.robot->joint_weights, 1.0);
      if (weights.ok()) o.joint_weights = *weights;
    } else if (handle.robot->joint_weights.size() == handle.model->num_dofs) {
      o.joint_weights = handle.robot->joint_weights;
    }
  }
  return o;
}

v1::ItemStatus IkOutcomeToWire(IkOutcome outcome) {
  switch (outcome) {
    case IkOutcome::kSuccess: return v1::SUCCESS;
    case IkOutcome::kIkFail: return v1::IK_FAIL;
    case IkOutcome::kTimedOut: return v1::TIMED_OUT;
    case IkOutcome::kCancelled: return v1::CANCELLED;
    case IkOutcome::kInvalid: return v1::INVALID_ITEM;
  }
  return v1::ITEM_STATUS_UNSPECIFIED;
}

void IkResultToWire(const IkResult& result, const std::vector<std::string>& dof_names, v1::IkResult* out) {
  out->set_status(IkOutcomeToWire(result.outcome));
  for (const IkSolution& s : result.solutions) {
    StateToWire(s.q, dof_names, out->add_solutions());
    out->add_position_errors(s.position_error);
    out->add_rotation_errors(s.rotation_error);
  }
  out->set_solve_time_s(result.solve_time_s);
  if (!result.message.empty()) {
    out->set_message(result.message);
  } else if (result.outcome == IkOutcome::kIkFail) {
    out->set_message(absl::StrCat("no solution within tolerance from ", result.seeds_tried, " seeds"));
  } else if (result.outcome == IkOutcome::kTimedOut) {
    out->set_message(absl::StrCat("time budget ran out after ", result.seeds_tried, " seeds"));
  }
}

absl::StatusOr<AssetRequest> AssetFromWire(const v1::AssetSource& source, const std::string& field) {
  AssetRequest request;
  switch (source.source_case()) {
    case v1::AssetSource::kPath: request.path = source.path(); break;
    case v1::AssetSource::kInlineText: request.inline_text = source.inline_text(); break;
    default: return absl::InvalidArgumentError(absl::StrCat(field, " is empty: give a path or inline_text"));
  }
  if (!source.attachments().empty()) {
    return absl::UnimplementedError(absl::StrCat(field, ".attachments are not supported yet; use server paths"));
  }
  for (const auto& [name, dir] : source.package_roots()) request.package_roots[name] = dir;
  return request;
}

}  // namespace automoma::server
