#include "client/cli/local_commands.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"

namespace automoma::cli {
namespace {

const char* TypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

void PrintSubtree(const KinematicTree& tree, const std::string& link, int depth, std::ostream& out) {
  for (const auto& joint : tree.joints) {
    if (joint.parent_link != link) continue;
    out << std::string(2 * depth + 2, ' ') << "└─ " << joint.child_link << "  [" << joint.name << ": "
        << TypeName(joint.type);
    if (joint.mimic) out << ", mimic " << joint.mimic->joint << "×" << joint.mimic->multiplier;
    out << "]\n";
    PrintSubtree(tree, joint.child_link, depth + 1, out);
  }
}

}  // namespace

absl::Status ParseJointAssignments(const std::vector<std::string>& assignments, std::map<std::string, double>& out) {
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    double value = 0;
    if (eq == std::string::npos || eq == 0 || !absl::SimpleAtod(a.substr(eq + 1), &value) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat("joint assignment '", a, "' is not NAME=VALUE with a finite value"));
    }
    out[a.substr(0, eq)] = value;
  }
  return absl::OkStatus();
}

absl::Status Inspect(const std::string& urdf_path, std::ostream& out) {
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kWarn;
  AUTOMOMA_ASSIGN_OR_RETURN(const KinematicTree tree, LoadUrdfFile(urdf_path, options));
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(tree));
  out << "robot: " << tree.name << "\n";
  out << "links: " << tree.links.size() << ", joints: " << tree.joints.size() << ", DoF: " << model.num_dofs << "\n";
  out << "tree:\n  " << tree.root_link << "\n";
  PrintSubtree(tree, tree.root_link, 0, out);
  out << "degrees of freedom (state order):\n";
  for (int i = 0; i < model.num_dofs; ++i) {
    const JointDescription* joint = tree.FindJoint(model.dof_names[i]);
    out << absl::StrFormat("  %2d  %-28s %-10s [% .4f, % .4f]  vmax %.3f\n", i, model.dof_names[i],
                           TypeName(model.dof_type[i]), model.lower[i], model.upper[i], model.velocity_limit[i]);
    (void)joint;
  }
  std::set<std::string> meshes;
  for (const auto& link : tree.links) {
    for (const auto* list : {&link.visuals, &link.collisions}) {
      for (const auto& g : *list) {
        if (g.geometry.kind == Geometry::Kind::kMesh) {
          meshes.insert(absl::StrCat(g.geometry.mesh_uri, " -> ", g.geometry.mesh_path.empty() ? "(missing)" : g.geometry.mesh_path));
        }
      }
    }
  }
  out << "mesh references: " << meshes.size() << "\n";
  for (const auto& m : meshes) out << "  " << m << "\n";
  out << "warnings: " << tree.warnings.size() << "\n";
  for (const auto& w : tree.warnings) out << "  " << w << "\n";
  return absl::OkStatus();
}

absl::Status ForwardKinematicsJson(const std::string& urdf_path, const std::vector<std::string>& joint_assignments,
                                   const std::vector<std::string>& links, std::ostream& out) {
  std::map<std::string, double> values;
  AUTOMOMA_RETURN_IF_ERROR(ParseJointAssignments(joint_assignments, values));
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kIgnore;
  AUTOMOMA_ASSIGN_OR_RETURN(const KinematicTree tree, LoadUrdfFile(urdf_path, options));
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(tree));
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (const auto& [name, value] : values) {
    const int dof = model.DofIndex(name);
    if (dof < 0) return absl::InvalidArgumentError(absl::StrCat("'", name, "' is not a degree of freedom of ", tree.name));
    q[dof] = value;
  }
  std::vector<int> selected;
  for (const auto& name : links) {
    const int link = model.LinkIndex(name);
    if (link < 0) return absl::InvalidArgumentError(absl::StrCat("'", name, "' is not a link of ", tree.name));
    selected.push_back(link);
  }
  if (selected.empty()) {
    for (int i = 0; i < model.num_links; ++i) selected.push_back(i);
  }
  Data data(model);
  ForwardKinematics(model, data, q);
  nlohmann::json result;
  result["model"] = tree.name;
  for (int i = 0; i < model.num_dofs; ++i) result["joints"][model.dof_names[i]] = q[i];
  for (int link : selected) {
    const Eigen::Isometry3d& X = data.X_WL[link];
    const Eigen::Quaterniond quat(X.linear());
    result["links"][model.link_names[link]] = {
        {"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
        {"orientation_wxyz", {quat.w(), quat.x(), quat.y(), quat.z()}}};
  }
  out << result.dump(2) << "\n";
  return absl::OkStatus();
}

}  // namespace automoma::cli
