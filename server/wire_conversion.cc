#include "server/wire_conversion.h"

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
  Eigen::VectorXd x(dof_names.size());
  for (size_t i = 0; i < dof_names.size(); ++i) {
    auto it = values->find(dof_names[i]);
    if (it == values->end()) {
      return absl::InvalidArgumentError(absl::StrCat(field, " names ", values->size(), " joints but the model has ",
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
