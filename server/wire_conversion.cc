#include "server/wire_conversion.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "engine/common/limits.h"  // automoma::limits (not server::limits, config ranges)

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
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".orientation has a non-finite component"));
    }
    const double norm = quat.norm();
    if (norm < 0.9 || norm > 1.1) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".orientation (w, x, y, z) has norm ",
                                                     norm, "; expected a unit quaternion"));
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

absl::StatusOr<std::map<std::string, double>> JointMapFromWire(const v1::JointVector& joints,
                                                               const std::string& field) {
  if (joints.names_size() != joints.values_size()) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", joints.names_size(),
                                                   " names but ", joints.values_size(), " values"));
  }
  std::map<std::string, double> out;
  for (int i = 0; i < joints.names_size(); ++i) {
    if (!std::isfinite(joints.values(i))) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": value of '", joints.names(i), "' is not finite"));
    }
    if (!out.emplace(joints.names(i), joints.values(i)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": joint '", joints.names(i), "' is named twice"));
    }
  }
  return out;
}

absl::StatusOr<Eigen::VectorXd> StateFromWire(const v1::JointVector& joints,
                                              const std::vector<std::string>& dof_names,
                                              const std::string& field) {
  auto values = JointMapFromWire(joints, field);
  if (!values.ok()) return values.status();
  const size_t named = values->size();
  Eigen::VectorXd x(dof_names.size());
  for (size_t i = 0; i < dof_names.size(); ++i) {
    auto it = values->find(dof_names[i]);
    if (it == values->end()) {
      return absl::InvalidArgumentError(absl::StrCat(field, " names ", named,
                                                     " joints but the model has ", dof_names.size(),
                                                     " DoF; '", dof_names[i], "' is missing"));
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

void StateToWire(const Eigen::VectorXd& x, const std::vector<std::string>& dof_names,
                 v1::JointVector* joints) {
  for (size_t i = 0; i < dof_names.size(); ++i) {
    joints->add_names(dof_names[i]);
    joints->add_values(x[i]);
  }
}

absl::StatusOr<IkGoal> IkGoalFromWire(const v1::IkGoal& wire, const ModelHandle& handle,
                                      int index) {
  const Model& model = handle.model();
  const std::string field = absl::StrCat("goals[", index, "]");
  IkGoal goal;
  goal.stream_index = index;
  switch (wire.target_case()) {
    case v1::IkGoal::kLinkPose: {
      const v1::FramedPose& target = wire.link_pose();
      std::string frame = target.frame();
      if (frame.empty()) frame = handle.robot().end_effector_link;
      PoseTarget pose;
      pose.link = model.LinkIndex(frame);
      if (pose.link < 0) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".link_pose.frame: '", frame, "' is not a link of the model"));
      }
      if (!target.parent_frame().empty() && target.parent_frame() != "world") {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".link_pose.parent_frame: '", target.parent_frame(),
                         "' is not supported; targets are in 'world'"));
      }
      if (!target.has_pose())
        return absl::InvalidArgumentError(absl::StrCat(field, ".link_pose.pose is missing"));
      auto X = PoseFromWire(target.pose(), absl::StrCat(field, ".link_pose.pose"));
      if (!X.ok()) return X.status();
      pose.X_WT = *X;
      if (!wire.axis_mask().empty()) {
        if (wire.axis_mask_size() != 6) {
          return absl::InvalidArgumentError(
              absl::StrCat(field, ".axis_mask has ", wire.axis_mask_size(),
                           " values; expected 6 (x, y, z, rx, ry, rz) or none"));
        }
        int rotations = 0;
        for (int k = 0; k < 6; ++k) {
          const double m = wire.axis_mask(k);
          if (m != 0.0 && m != 1.0) {
            return absl::InvalidArgumentError(
                absl::StrCat(field, ".axis_mask[", k, "] is ", m, "; expected 0 or 1"));
          }
          pose.mask[k] = m == 1.0;
          if (k >= 3 && pose.mask[k]) ++rotations;
        }
        if (rotations == 1) {
          return absl::InvalidArgumentError(
              absl::StrCat(field,
                           ".axis_mask constrains one rotation axis, which does not define a set "
                           "of orientations (use 0, 2 or 3)"));
        }
      }
      goal.poses.push_back(pose);
      break;
    }
    case v1::IkGoal::kObjectState: {
      if (handle.vkc() == nullptr) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".object_state needs a VKC model (a vkc- id); this is a ",
                         std::string(handle.kind())));
      }
      if (!wire.axis_mask().empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".axis_mask applies to link_pose goals only"));
      }
      auto values = JointMapFromWire(wire.object_state(), absl::StrCat(field, ".object_state"));
      if (!values.ok()) return values.status();
      auto made = MakeVkcGoal(*handle.vkc(), *values);
      if (!made.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".object_state: ", made.status().message()));
      }
      goal.fixed_dofs = std::move(made->fixed_dofs);
      break;
    }
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(field, " has no target: set link_pose or object_state"));
  }
  if (wire.seeds_size() > 0) {
    goal.seeds.resize(model.num_dofs, wire.seeds_size());
    for (int k = 0; k < wire.seeds_size(); ++k) {
      auto q =
          StateFromWire(wire.seeds(k), model.dof_names, absl::StrCat(field, ".seeds[", k, "]"));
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
    return absl::InvalidArgumentError(
        absl::StrCat("options.num_seeds ", wire.num_seeds(), " exceeds ", kMaxSeeds));
  }
  if (wire.max_iterations() > kMaxIterations) {
    return absl::InvalidArgumentError(absl::StrCat("options.max_iterations ", wire.max_iterations(),
                                                   " exceeds ", kMaxIterations));
  }
  if (wire.max_clusters() > kMaxSeeds) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.max_clusters ", wire.max_clusters(), " exceeds ", kMaxSeeds));
  }
  if (wire.num_seeds() > 0) o.num_seeds = static_cast<int>(wire.num_seeds());
  o.enough_solutions =
      wire.max_solutions() > 0 ? static_cast<int>(std::min(wire.max_solutions(), kMaxSeeds)) : 1;
  o.max_clusters = static_cast<int>(wire.max_clusters());
  if (wire.max_iterations() > 0) o.max_iterations = static_cast<int>(wire.max_iterations());
  auto tolerance = [](double value, double fallback, const char* name,
                      const char* unit) -> absl::StatusOr<double> {
    if (value == 0.0) return fallback;
    if (!(value > 0.0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "options.", name, " must be positive and finite (", unit, "; 0 = default), got ", value));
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
          absl::StrCat("options.time_budget_s must be positive and finite (s; 0 = none), got ",
                       wire.time_budget_s()));
    }
    o.time_budget_s = wire.time_budget_s();
  }
  // check_collision and scene_id select the collision model (IkCall), not
  // engine options; the handler copies them.
  o.random_seed = wire.random_seed();
  o.num_threads = 1;
  const RobotDescription& robot = handle.robot();
  if (handle.vkc() != nullptr) {
    auto weights = RobotVectorToVkc(*handle.vkc(), robot.model, robot.joint_weights, 1.0);
    if (weights.ok()) o.joint_weights = *weights;
  } else if (robot.joint_weights.size() == handle.model().num_dofs) {
    o.joint_weights = robot.joint_weights;
  }
  return o;
}

v1::ItemStatus IkOutcomeToWire(IkOutcome outcome) {
  switch (outcome) {
    case IkOutcome::kSuccess:
      return v1::SUCCESS;
    case IkOutcome::kIkFail:
      return v1::IK_FAIL;
    case IkOutcome::kTimedOut:
      return v1::TIMED_OUT;
    case IkOutcome::kCancelled:
      return v1::CANCELLED;
    case IkOutcome::kInvalid:
      return v1::INVALID_ITEM;
  }
  return v1::ITEM_STATUS_UNSPECIFIED;
}

void IkResultToWire(const IkResult& result, const std::vector<std::string>& dof_names,
                    v1::IkResult* out) {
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
    out->set_message(
        absl::StrCat("no solution within tolerance from ", result.seeds_tried, " seeds"));
  } else if (result.outcome == IkOutcome::kTimedOut) {
    out->set_message(absl::StrCat("time budget ran out after ", result.seeds_tried, " seeds"));
  }
}

absl::StatusOr<validate::ValidationOptions> ValidationOptionsFromWire(
    const v1::ValidationOptions& wire, const std::string& field) {
  validate::ValidationOptions o =
      wire.strict() ? validate::ValidationOptions::Strict() : validate::ValidationOptions();
  auto threshold = [&](double value, double& out, const char* name,
                       const char* unit) -> absl::Status {
    if (value == 0.0) return absl::OkStatus();
    if (!(value > 0.0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".", name, " must be positive and finite (", unit, "; 0 = default), got ", value));
    }
    out = value;
    return absl::OkStatus();
  };
  if (auto s =
          threshold(wire.max_position_drift(), o.max_position_drift, "max_position_drift", "m");
      !s.ok())
    return s;
  if (auto s =
          threshold(wire.max_rotation_drift(), o.max_rotation_drift, "max_rotation_drift", "rad");
      !s.ok())
    return s;
  o.check_collision = wire.check_collision();
  o.check_limits = wire.check_limits();
  return o;
}

absl::StatusOr<std::pair<Eigen::MatrixXd, double>> TrajectoryFromWire(
    const v1::Trajectory& wire, const std::vector<std::string>& dof_names,
    const std::string& field) {
  const int n = static_cast<int>(dof_names.size());
  const int64_t T = wire.num_waypoints();
  if (T < 1)
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".num_waypoints is 0; give at least one waypoint"));
  if (wire.joint_names_size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".joint_names has ",
                                                   wire.joint_names_size(),
                                                   " names but the model has ", n, " DoF"));
  }
  if (static_cast<int64_t>(wire.positions_size()) != T * n) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".positions has ", wire.positions_size(),
                                                   " values; expected ", T, " waypoints × ", n,
                                                   " joints = ", T * n));
  }
  if (!(wire.dt() > 0.0) || !std::isfinite(wire.dt())) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".dt must be positive and finite (s), got ", wire.dt()));
  }
  std::vector<int> column_of(n, -1);  // model DoF → column in the wire rows
  for (int c = 0; c < n; ++c) {
    const auto it = std::find(dof_names.begin(), dof_names.end(), wire.joint_names(c));
    if (it == dof_names.end()) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".joint_names: '", wire.joint_names(c),
                                                     "' is not a DoF of the model"));
    }
    const int dof = static_cast<int>(it - dof_names.begin());
    if (column_of[dof] >= 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".joint_names: '", wire.joint_names(c), "' is named twice"));
    }
    column_of[dof] = c;
  }
  Eigen::MatrixXd X(n, T);
  for (int64_t t = 0; t < T; ++t) {
    for (int i = 0; i < n; ++i) {
      const double v = wire.positions(t * n + column_of[i]);
      if (!std::isfinite(v)) {
        return absl::InvalidArgumentError(absl::StrCat(
            field, ".positions: waypoint ", t, ", joint '", dof_names[i], "' is not finite"));
      }
      X(i, t) = v;
    }
  }
  return std::make_pair(std::move(X), wire.dt());
}

void TrajectoryToWire(const Eigen::MatrixXd& X, double dt,
                      const std::vector<std::string>& dof_names, v1::Trajectory* out) {
  for (const auto& name : dof_names) out->add_joint_names(name);
  out->set_num_waypoints(X.cols());
  out->set_dt(dt);
  for (Eigen::Index t = 0; t < X.cols(); ++t) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) out->add_positions(X(i, t));
  }
}

v1::ItemStatus ViolationToWire(validate::ViolationKind kind) {
  using validate::ViolationKind;
  switch (kind) {
    case ViolationKind::kNone:
      return v1::SUCCESS;
    case ViolationKind::kInvalidInput:
      return v1::INVALID_ITEM;
    case ViolationKind::kChainDrift:
    case ViolationKind::kPlanarDrift:
      return v1::CONSTRAINT_VIOLATED;
    case ViolationKind::kJointLimit:
      return v1::JOINT_LIMIT_VIOLATED;
    case ViolationKind::kVelocityLimit:
      return v1::VELOCITY_LIMIT_VIOLATED;
    case ViolationKind::kAccelerationLimit:
      return v1::ACCELERATION_LIMIT_VIOLATED;
    case ViolationKind::kWorldCollision:
      return v1::WORLD_COLLISION;
    case ViolationKind::kSelfCollision:
      return v1::SELF_COLLISION;
  }
  return v1::ITEM_STATUS_UNSPECIFIED;
}

void ValidationReportToWire(const validate::ValidationReport& report, v1::ValidationReport* out) {
  out->set_verdict(report.valid ? v1::SUCCESS : ViolationToWire(report.kind));
  out->set_first_violation_waypoint(report.valid ? -1 : report.waypoint);
  out->set_violation_magnitude(report.magnitude);
  for (const auto& link : report.links) out->add_links_involved(link);
  out->set_max_position_drift(report.max_position_drift);
  out->set_max_rotation_drift(report.max_rotation_drift);
  out->set_max_grasp_position_drift(report.max_grasp_position_drift);
  out->set_max_grasp_rotation_drift(report.max_grasp_rotation_drift);
  out->set_message(report.message);
}

namespace {

absl::StatusOr<Eigen::VectorXd> ObjectVectorFromWire(const v1::JointVector& joints, const Vkc& vkc,
                                                     const std::string& field) {
  auto values = JointMapFromWire(joints, field);
  if (!values.ok()) return values.status();
  auto q_O = ObjectValuesToVkc(vkc, *values);
  if (!q_O.ok())
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", q_O.status().message()));
  // Limits are checked here, where the field can be named.
  auto goal = MakeVkcGoal(vkc, *q_O);
  if (!goal.ok())
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", goal.status().message()));
  return *q_O;
}

}  // namespace

// g++ 12 reports the disengaged std::optional<Eigen::VectorXd> members of
// PlanItem as "maybe uninitialized" when the item is moved into the StatusOr
// (a known false positive with optional + Eigen's DenseStorage).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
absl::StatusOr<tasks::PlanItem> PlanItemFromWire(const v1::PlanItem& wire, const Vkc& vkc,
                                                 int index) {
  const std::string field = absl::StrCat("items[", index, "]");
  tasks::PlanItem item;
  switch (wire.start_case()) {
    case v1::PlanItem::kStartState: {
      auto x = StateFromWire(wire.start_state(), vkc.model.dof_names, field + ".start_state");
      if (!x.ok()) return x.status();
      item.start_state = *x;
      break;
    }
    case v1::PlanItem::kStartObject: {
      auto q = ObjectVectorFromWire(wire.start_object(), vkc, field + ".start_object");
      if (!q.ok()) return q.status();
      item.start_object = *q;
      break;
    }
    default:
      // An object-pose item starts at the VKC's placement.
      if (wire.goal_case() == v1::PlanItem::kGoalObjectPose) break;
      return absl::InvalidArgumentError(
          absl::StrCat(field, " has no start: set start_state or start_object"));
  }
  switch (wire.goal_case()) {
    case v1::PlanItem::kGoalState: {
      auto x = StateFromWire(wire.goal_state(), vkc.model.dof_names, field + ".goal_state");
      if (!x.ok()) return x.status();
      item.goal_state = *x;
      break;
    }
    case v1::PlanItem::kGoalObject: {
      auto q = ObjectVectorFromWire(wire.goal_object(), vkc, field + ".goal_object");
      if (!q.ok()) return q.status();
      item.goal_object = *q;
      break;
    }
    case v1::PlanItem::kGoalObjectPose: {
      const v1::FramedPose& target = wire.goal_object_pose();
      const std::string where = field + ".goal_object_pose";
      if (vkc.constraint == ChainConstraint::kFixed) {
        return absl::InvalidArgumentError(absl::StrCat(
            where,
            " needs a VKC built with constraint planar or free; this VKC holds its object fixed "
            "(set goal_object for its joints)"));
      }
      if (!target.frame().empty()) {
        const int l = vkc.ObjectLinkIndex(target.frame());
        if (l < 0 || vkc.object_links[l].link != vkc.fixed_link) {
          return absl::InvalidArgumentError(
              absl::StrCat(where, ".frame: '", target.frame(),
                           "' is not the object's world-fixed link (leave it empty)"));
        }
      }
      if (!target.parent_frame().empty() && target.parent_frame() != "world") {
        return absl::InvalidArgumentError(
            absl::StrCat(where, ".parent_frame: '", target.parent_frame(),
                         "' is not supported; targets are in 'world'"));
      }
      if (!target.has_pose())
        return absl::InvalidArgumentError(absl::StrCat(where, ".pose is missing"));
      auto X = PoseFromWire(target.pose(), where + ".pose");
      if (!X.ok()) return X.status();
      item.goal_object_pose = *X;
      break;
    }
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(field, " has no goal: set goal_state, goal_object or goal_object_pose"));
  }
  if (wire.has_initial_trajectory()) {
    if (wire.initial_trajectory().num_waypoints() > automoma::limits::kMaxPlanWaypoints) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".initial_trajectory has ", wire.initial_trajectory().num_waypoints(),
                       " waypoints, above the limit of ", automoma::limits::kMaxPlanWaypoints,
                       " (kMaxPlanWaypoints)"));
    }
    v1::Trajectory warm = wire.initial_trajectory();
    warm.set_dt(1.0);  // not used: the optimizer's spacing is options.dt
    auto X = TrajectoryFromWire(warm, vkc.model.dof_names, field + ".initial_trajectory");
    if (!X.ok()) return X.status();
    item.initial_trajectory = std::move(X->first);
  }
  return item;
}
#pragma GCC diagnostic pop

absl::StatusOr<tasks::PlanOptions> PlanOptionsFromWire(const v1::PlanOptions& wire) {
  tasks::PlanOptions o;
  auto bad = [](auto&&... parts) {
    return absl::InvalidArgumentError(absl::StrCat("options.", parts...));
  };
  if (wire.num_waypoints() != 0) {
    if (wire.num_waypoints() < 2 || wire.num_waypoints() > automoma::limits::kMaxPlanWaypoints)
      return bad("num_waypoints ", wire.num_waypoints(), " is outside [2, ",
                 automoma::limits::kMaxPlanWaypoints, "] (kMaxPlanWaypoints)");
    o.num_waypoints = static_cast<int>(wire.num_waypoints());
  }
  if (wire.dt() != 0.0) {
    if (!(wire.dt() > 0.0) || !std::isfinite(wire.dt()))
      return bad("dt must be positive and finite (s; 0 = 0.15), got ", wire.dt());
    o.dt = wire.dt();
  }
  if (wire.num_seeds() > static_cast<uint32_t>(automoma::limits::kMaxPlanIkSeeds))
    return bad("num_seeds ", wire.num_seeds(), " exceeds the limit of ",
               automoma::limits::kMaxPlanIkSeeds, " (kMaxPlanIkSeeds)");
  if (wire.num_seeds() != 0) o.ik_seeds = static_cast<int>(wire.num_seeds());
  if (wire.max_iterations() > 100000)
    return bad("max_iterations ", wire.max_iterations(), " exceeds 100000");
  if (wire.max_iterations() != 0) o.trajopt_iterations = static_cast<int>(wire.max_iterations());
  if (!(wire.interpolation_dt() >= 0.0) || !std::isfinite(wire.interpolation_dt())) {
    return bad("interpolation_dt must be >= 0 and finite (s), got ", wire.interpolation_dt());
  }
  // Every trajectory is resampled at this spacing: duration / dt samples.
  if (wire.interpolation_dt() > 0.0 &&
      wire.interpolation_dt() < automoma::limits::kMinInterpolationDt) {
    return bad("interpolation_dt ", wire.interpolation_dt(), " s is below the limit of ",
               automoma::limits::kMinInterpolationDt,
               " s (kMinInterpolationDt; 0 = the default 0.02 s)");
  }
  o.interpolation_dt = wire.interpolation_dt();
  o.random_seed = wire.random_seed();
  o.fixed_base = wire.fixed_base();
  if (wire.time_budget_s() != 0.0) {
    if (!(wire.time_budget_s() > 0.0) || !std::isfinite(wire.time_budget_s())) {
      return bad("time_budget_s must be positive and finite (s; 0 = none), got ",
                 wire.time_budget_s());
    }
    o.time_budget_s = wire.time_budget_s();
  }
  if (wire.trajopt_seeds() > static_cast<uint32_t>(automoma::limits::kMaxTrajoptSeeds))
    return bad("trajopt_seeds ", wire.trajopt_seeds(), " exceeds the limit of ",
               automoma::limits::kMaxTrajoptSeeds, " (kMaxTrajoptSeeds)");
  if (wire.trajopt_seeds() != 0) o.trajopt_seeds = static_cast<int>(wire.trajopt_seeds());
  if (wire.has_validation()) {
    auto v = ValidationOptionsFromWire(wire.validation(), "options.validation");
    if (!v.ok()) return v.status();
    o.validation = *v;
  }
  o.num_threads = 1;
  return o;
}

absl::StatusOr<tasks::RobotMotionOptions> MotionOptionsFromWire(const v1::PlanOptions& wire) {
  tasks::RobotMotionOptions o;
  o.geometric_seeds = !wire.disable_geometric_seeds();
  const double budget = wire.geometric_time_budget_s();
  if (budget != 0.0) {
    if (!(budget > 0.0) || !std::isfinite(budget) ||
        budget > automoma::limits::kMaxGeometricTimeBudgetS) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.geometric_time_budget_s must be in (0, ",
                       automoma::limits::kMaxGeometricTimeBudgetS,
                       "] s (kMaxGeometricTimeBudgetS; 0 = the default ", o.geometric_time_budget_s,
                       " s), got ", budget));
    }
    o.geometric_time_budget_s = budget;
  }
  return o;
}

namespace {

// A link-pose goal's axis mask: empty = all six; else 6 values of 0/1, not
// exactly one rotation flag (no set of orientations) and not all zero.
absl::StatusOr<Eigen::Matrix<double, 6, 1>> AxisMaskFromWire(
    const google::protobuf::RepeatedField<double>& wire, const std::string& field) {
  Eigen::Matrix<double, 6, 1> mask = Eigen::Matrix<double, 6, 1>::Ones();
  if (wire.empty()) return mask;
  if (wire.size() != 6) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, " has ", wire.size(), " values; expected 6 (x, y, z, rx, ry, rz) or none"));
  }
  int rotations = 0;
  for (int k = 0; k < 6; ++k) {
    const double m = wire.Get(k);
    if (m != 0.0 && m != 1.0) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, "[", k, "] is ", m, "; expected 0 or 1"));
    }
    mask[k] = m;
    if (k >= 3 && m == 1.0) ++rotations;
  }
  if (rotations == 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(field,
                     " constrains one rotation axis, which does not define a set of orientations "
                     "(use 0, 2 or 3)"));
  }
  if (mask.isZero()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " is all zero: it constrains nothing (give a joint goal instead)"));
  }
  return mask;
}

}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
absl::StatusOr<MotionCallItem> MotionItemFromWire(const v1::MotionItem& wire,
                                                  const RobotDescription& robot, int num_waypoints,
                                                  int index) {
  const std::string field = absl::StrCat("items[", index, "]");
  const std::vector<std::string>& dofs = robot.model.dof_names;
  MotionCallItem item;
  if (!wire.has_start())
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".start is missing: name every DoF of the robot"));
  {
    auto x = StateFromWire(wire.start(), dofs, field + ".start");
    if (!x.ok()) return x.status();
    item.motion.start = *std::move(x);
  }
  if (!wire.has_goal())
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".goal is missing: set joints, link_pose or grasp"));
  const v1::MotionGoal& goal = wire.goal();
  const std::string where = field + ".goal";
  if (goal.target_case() != v1::MotionGoal::kLinkPose && !goal.axis_mask().empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ".axis_mask applies to link_pose goals only"));
  }
  switch (goal.target_case()) {
    case v1::MotionGoal::kJoints: {
      auto x = StateFromWire(goal.joints(), dofs, where + ".joints");
      if (!x.ok()) return x.status();
      item.motion.goal.kind = tasks::RobotMotionGoal::Kind::kJoints;
      item.motion.goal.joints = *std::move(x);
      break;
    }
    case v1::MotionGoal::kLinkPose: {
      const v1::FramedPose& target = goal.link_pose();
      const std::string link = target.frame().empty() ? robot.end_effector_link : target.frame();
      if (robot.model.LinkIndex(link) < 0) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ".link_pose.frame: '", link, "' is not a link of robot '", robot.name, "'"));
      }
      if (!target.parent_frame().empty() && target.parent_frame() != "world") {
        return absl::InvalidArgumentError(
            absl::StrCat(where, ".link_pose.parent_frame: '", target.parent_frame(),
                         "' is not supported; targets are in 'world'"));
      }
      if (!target.has_pose())
        return absl::InvalidArgumentError(absl::StrCat(where, ".link_pose.pose is missing"));
      auto X = PoseFromWire(target.pose(), where + ".link_pose.pose");
      if (!X.ok()) return X.status();
      auto mask = AxisMaskFromWire(goal.axis_mask(), where + ".axis_mask");
      if (!mask.ok()) return mask.status();
      item.motion.goal.kind = tasks::RobotMotionGoal::Kind::kLinkPose;
      item.motion.goal.link = target.frame();  // empty: the end effector
      item.motion.goal.X_WL = *X;
      item.motion.goal.axis_mask = *mask;
      break;
    }
    case v1::MotionGoal::kGrasp: {
      const v1::GraspGoal& g = goal.grasp();
      const std::string gw = where + ".grasp";
      MotionGraspGoal grasp;
      if (g.object_id().empty())
        return absl::InvalidArgumentError(
            absl::StrCat(gw, ".object_id is empty: give a LoadObject id"));
      grasp.object_id = g.object_id();
      if (g.has_grasp_pose()) {
        Grasp explicit_grasp;
        explicit_grasp.name = g.grasp_pose().name();
        explicit_grasp.link = g.grasp_pose().link();
        auto X_HG = PoseFromWire(g.grasp_pose().x_hg(), gw + ".grasp_pose.X_HG");
        if (!X_HG.ok()) return X_HG.status();
        explicit_grasp.X_HG = *X_HG;
        grasp.grasp = explicit_grasp;
      } else {
        grasp.grasp_index = static_cast<int>(std::min<uint32_t>(g.grasp_index(), 1u << 30));
      }
      if (g.has_x_wo()) {
        auto X_WO = PoseFromWire(g.x_wo(), gw + ".X_WO");
        if (!X_WO.ok()) return X_WO.status();
        grasp.X_WO = *X_WO;
      }
      auto state = JointMapFromWire(g.object_state(), gw + ".object_state");
      if (!state.ok()) return state.status();
      grasp.object_state = *std::move(state);
      if (g.pre_grasp_distance() != 0.0) {
        if (!(g.pre_grasp_distance() > 0.0) || g.pre_grasp_distance() > 1.0) {
          return absl::InvalidArgumentError(
              absl::StrCat(gw, ".pre_grasp_distance must be in (0, 1] m (0 = 0.08), got ",
                           g.pre_grasp_distance()));
        }
        grasp.pre_grasp_distance = g.pre_grasp_distance();
      }
      item.grasp = std::move(grasp);
      break;
    }
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(where, " has no target: set joints, link_pose or grasp"));
  }
  if (wire.has_initial_trajectory()) {
    const v1::Trajectory& warm = wire.initial_trajectory();
    if (item.grasp) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".initial_trajectory is not used with grasp goals (leave it empty)"));
    }
    if (warm.num_waypoints() != static_cast<uint32_t>(num_waypoints)) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".initial_trajectory has ", warm.num_waypoints(),
                       " waypoints; it must have options.num_waypoints = ", num_waypoints));
    }
    v1::Trajectory copy = warm;
    copy.set_dt(1.0);  // not used: the optimizer's spacing is options.dt
    auto X = TrajectoryFromWire(copy, dofs, field + ".initial_trajectory");
    if (!X.ok()) return X.status();
    item.motion.initial_trajectory = std::move(X->first);
  }
  return item;
}
#pragma GCC diagnostic pop

v1::PlanSource PlanSourceToWire(tasks::PlanSource source) {
  switch (source) {
    case tasks::PlanSource::kNone:
      return v1::PLAN_SOURCE_UNSPECIFIED;
    case tasks::PlanSource::kTrajopt:
      return v1::TRAJOPT;
    case tasks::PlanSource::kTrajoptGeometricSeed:
      return v1::TRAJOPT_GEOMETRIC_SEED;
    case tasks::PlanSource::kGeometricPath:
      return v1::GEOMETRIC_PATH;
  }
  return v1::PLAN_SOURCE_UNSPECIFIED;
}

v1::ItemStatus PlanStatusToWire(tasks::PlanStatus status) {
  using tasks::PlanStatus;
  switch (status) {
    case PlanStatus::kSuccess:
      return v1::SUCCESS;
    case PlanStatus::kIkFail:
      return v1::IK_FAIL;
    case PlanStatus::kStartInCollision:
      return v1::START_IN_COLLISION;
    case PlanStatus::kGoalInCollision:
      return v1::GOAL_IN_COLLISION;
    case PlanStatus::kTrajoptFail:
      return v1::TRAJOPT_FAIL;
    case PlanStatus::kConstraintViolated:
      return v1::CONSTRAINT_VIOLATED;
    case PlanStatus::kTimedOut:
      return v1::TIMED_OUT;
    case PlanStatus::kCancelled:
      return v1::CANCELLED;
    case PlanStatus::kInvalidInput:
      return v1::INVALID_ITEM;
  }
  return v1::ITEM_STATUS_UNSPECIFIED;
}

void PlanResultToWire(const tasks::PlanResult& result, const std::vector<std::string>& dof_names,
                      v1::PlanResult* out) {
  out->set_status(PlanStatusToWire(result.status));
  out->set_message(result.message);
  out->set_plan_time_s(result.timings.total_s);
  // The time-scaled samples when resampled, else the optimizer's waypoints at the scaled spacing.
  if (result.timed && result.timed->samples.cols() > 0) {
    TrajectoryToWire(result.timed->samples, result.timed->sample_dt, dof_names,
                     out->mutable_trajectory());
  } else if (result.timed) {
    TrajectoryToWire(result.timed->waypoints, result.timed->dt, dof_names,
                     out->mutable_trajectory());
  } else if (result.waypoints.size() > 0) {
    TrajectoryToWire(result.waypoints, result.dt, dof_names, out->mutable_trajectory());
  }
  if (static_cast<int64_t>(result.grasp_schedule.size()) == out->trajectory().num_waypoints()) {
    for (int g : result.grasp_schedule) out->mutable_trajectory()->add_grasp_index(g);
  }
  ValidationReportToWire(result.validation, out->mutable_validation());
  out->set_source(PlanSourceToWire(result.source));
  out->set_spline_repairs(static_cast<uint32_t>(std::max(result.spline_repairs, 0)));
  out->set_start_exact_override(result.start_exact_override);
  out->set_goal_exact_override(result.goal_exact_override);
}

absl::StatusOr<AssetRequest> AssetFromWire(const v1::AssetSource& source,
                                           const std::string& field) {
  AssetRequest request;
  switch (source.source_case()) {
    case v1::AssetSource::kPath:
      request.path = source.path();
      break;
    case v1::AssetSource::kInlineText:
      request.inline_text = source.inline_text();
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(field, " is empty: give a path or inline_text"));
  }
  for (const auto& [name, dir] : source.package_roots()) request.package_roots[name] = dir;
  return request;
}

}  // namespace automoma::server
