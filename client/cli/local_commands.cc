#include "client/cli/local_commands.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <set>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"
#include "engine/vkc/vkc_task.h"

namespace automoma::cli {
namespace {

const char* TypeName(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

void PrintSubtree(const KinematicTree& tree, const std::string& link, int depth,
                  std::ostream& out) {
  for (const auto& joint : tree.joints) {
    if (joint.parent_link != link) continue;
    out << std::string(2 * depth + 2, ' ') << "└─ " << joint.child_link << "  [" << joint.name
        << ": " << TypeName(joint.type);
    if (joint.mimic) out << ", mimic " << joint.mimic->joint << "×" << joint.mimic->multiplier;
    out << "]\n";
    PrintSubtree(tree, joint.child_link, depth + 1, out);
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The loaded thing behind a ModelSource.
struct LocalModel {
  std::string name;
  KinematicTree tree;
  Model model;
  std::optional<Vkc> vkc;
  std::optional<ObjectDescription> object;  // an object config: its grasps and roles
};

absl::StatusOr<LocalModel> LoadLocalModel(const ModelSource& source) {
  LocalModel local;
  if (!source.vkc_object.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const RobotConfig config, ReadRobotConfigFile(source.vkc_robot));
    AUTOMOMA_ASSIGN_OR_RETURN(const RobotDescription robot, AssembleRobot(config));
    AUTOMOMA_ASSIGN_OR_RETURN(const ObjectDescription object, LoadObjectConfig(source.vkc_object));
    if (source.grasp_index < 0 || source.grasp_index >= static_cast<int>(object.grasps.size())) {
      return absl::InvalidArgumentError(absl::StrCat("--grasp ", source.grasp_index,
                                                     " is out of range: '", object.name, "' has ",
                                                     object.grasps.size(), " grasps"));
    }
    VkcTaskSpec spec;
    AUTOMOMA_ASSIGN_OR_RETURN(
        spec.X_W_root, ObjectPlacement(source.object_xyz, source.object_yaw, source.object_rpy));
    AUTOMOMA_RETURN_IF_ERROR(ParseJointAssignments(source.object_joints, spec.joint_values));
    const Grasp& grasp = object.grasps[source.grasp_index];
    AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task, MakeVkcTask(robot, object, grasp, spec));
    AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
    local.name = absl::StrCat(robot.name, "+", object.name, "@", grasp.name);
    local.tree = vkc.tree;
    local.model = vkc.model;
    local.vkc = std::move(vkc);
    return local;
  }
  if (EndsWith(source.file, ".yaml") || EndsWith(source.file, ".yml")) {
    // A robot config (its missing_meshes policy as the server applies it),
    // else an object config.
    absl::StatusOr<RobotConfig> config = ReadRobotConfigFile(source.file);
    if (!config.ok()) {
      absl::StatusOr<ObjectDescription> object = LoadObjectConfig(source.file);
      if (!object.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(source.file, " is neither a robot config (", config.status().message(),
                         ") nor an object config (", object.status().message(), ")"));
      }
      local.name = object->name;
      local.tree = object->tree;
      AUTOMOMA_ASSIGN_OR_RETURN(local.model, CompileModel(local.tree));
      local.object = *std::move(object);
      return local;
    }
    AUTOMOMA_ASSIGN_OR_RETURN(RobotDescription robot, AssembleRobot(*config));
    local.name = robot.name;
    local.tree = std::move(robot.tree);
    local.model = std::move(robot.model);
    local.tree.warnings.insert(local.tree.warnings.end(), robot.warnings.begin(),
                               robot.warnings.end());
    return local;
  }
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kWarn;
  AUTOMOMA_ASSIGN_OR_RETURN(local.tree, LoadUrdfFile(source.file, options));
  AUTOMOMA_ASSIGN_OR_RETURN(local.model, CompileModel(local.tree));
  local.name = local.tree.name;
  return local;
}

}  // namespace

absl::StatusOr<Eigen::Isometry3d> ObjectPlacement(const std::vector<double>& xyz, double yaw,
                                                  const std::vector<double>& rpy) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), r(0.0, 0.0, yaw);
  if (!xyz.empty()) {
    if (xyz.size() != 3) return absl::InvalidArgumentError("--object-xyz takes 3 values (m)");
    p = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  }
  if (!rpy.empty()) {
    if (rpy.size() != 3) return absl::InvalidArgumentError("--object-rpy takes 3 values (rad)");
    if (yaw != 0.0)
      return absl::InvalidArgumentError("give --object-yaw or --object-rpy, not both");
    r = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
  }
  if (!p.allFinite() || !r.allFinite())
    return absl::InvalidArgumentError("the object placement must be finite");
  return PoseFromXyzRpy(p, r);
}

absl::Status ParseJointAssignments(const std::vector<std::string>& assignments,
                                   std::map<std::string, double>& out) {
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    double value = 0;
    if (eq == std::string::npos || eq == 0 || !absl::SimpleAtod(a.substr(eq + 1), &value) ||
        !std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint assignment '", a, "' is not NAME=VALUE with a finite value"));
    }
    out[a.substr(0, eq)] = value;
  }
  return absl::OkStatus();
}

absl::Status Inspect(const ModelSource& source, std::ostream& out) {
  AUTOMOMA_ASSIGN_OR_RETURN(const LocalModel local, LoadLocalModel(source));
  const KinematicTree& tree = local.tree;
  const Model& model = local.model;
  out << "model: " << local.name << "\n";
  out << "links: " << tree.links.size() << ", joints: " << tree.joints.size()
      << ", DoF: " << model.num_dofs << "\n";
  out << "tree:\n  " << tree.root_link << "\n";
  PrintSubtree(tree, tree.root_link, 0, out);
  out << "degrees of freedom (state order):\n";
  for (int i = 0; i < model.num_dofs; ++i) {
    std::string origin;
    if (local.vkc) {
      const VkcDof& dof = local.vkc->dofs[i];
      origin = dof.part == VkcDof::Part::kBase  ? "base"
               : dof.part == VkcDof::Part::kArm ? "arm"
                                                : "object";
      if (dof.part == VkcDof::Part::kObject)
        absl::StrAppend(&origin, " ", dof.joint, " sign ", dof.sign > 0 ? "+1" : "-1");
    }
    out << absl::StrFormat("  %2d  %-28s %-10s [% .4f, % .4f]  vmax %.3f  %s\n", i,
                           model.dof_names[i], TypeName(model.dof_type[i]), model.lower[i],
                           model.upper[i], model.velocity_limit[i], origin);
  }
  std::set<std::string> meshes;
  for (const auto& link : tree.links) {
    for (const auto* list : {&link.visuals, &link.collisions}) {
      for (const auto& g : *list) {
        if (g.geometry.kind == Geometry::Kind::kMesh) {
          meshes.insert(
              absl::StrCat(g.geometry.mesh_uri, " -> ",
                           g.geometry.mesh_path.empty() ? "(missing)" : g.geometry.mesh_path));
        }
      }
    }
  }
  if (local.object) {
    const ObjectDescription& o = *local.object;
    out << "object: fixed link " << (o.fixed_link.empty() ? "(none: carried)" : o.fixed_link)
        << ", handle link " << o.handle_link << ", task joints "
        << (o.task_joints.empty() ? "(none)" : absl::StrJoin(o.task_joints, ", ")) << "\n";
    out << "grasps: " << o.grasps.size() << "\n";
    for (size_t g = 0; g < o.grasps.size(); ++g) {
      const Eigen::Vector3d p = o.grasps[g].X_HG.translation();
      const Eigen::Vector3d z = o.grasps[g].X_HG.linear().col(2);
      out << absl::StrFormat(
          "  %2d  %-24s on %s: TCP at (%.3f, %.3f, %.3f), approach (%.3f, %.3f, %.3f)\n", g,
          o.grasps[g].name, o.grasps[g].link, p.x(), p.y(), p.z(), z.x(), z.y(), z.z());
    }
  }
  out << "mesh references: " << meshes.size() << "\n";
  for (const auto& m : meshes) out << "  " << m << "\n";
  out << "warnings: " << tree.warnings.size() << "\n";
  for (const auto& w : tree.warnings) out << "  " << w << "\n";
  return absl::OkStatus();
}

absl::Status ForwardKinematicsJson(const ModelSource& source,
                                   const std::vector<std::string>& joint_assignments,
                                   const std::vector<std::string>& links, std::ostream& out) {
  std::map<std::string, double> values;
  AUTOMOMA_RETURN_IF_ERROR(ParseJointAssignments(joint_assignments, values));
  AUTOMOMA_ASSIGN_OR_RETURN(const LocalModel local, LoadLocalModel(source));
  const Model& model = local.model;
  const KinematicTree& tree = local.tree;
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (const auto& [name, value] : values) {
    const int dof = model.DofIndex(name);
    if (dof < 0)
      return absl::InvalidArgumentError(
          absl::StrCat("'", name, "' is not a degree of freedom of ", tree.name));
    q[dof] = value;
  }
  std::vector<int> selected;
  for (const auto& name : links) {
    const int link = model.LinkIndex(name);
    if (link < 0)
      return absl::InvalidArgumentError(absl::StrCat("'", name, "' is not a link of ", tree.name));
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
  if (local.vkc) {
    ChainWorkspace ws(*local.vkc);
    Eigen::VectorXd residual(local.vkc->num_residuals());
    ChainResidual(*local.vkc, ws, q, residual);
    result["chain_residual"] =
        std::vector<double>(residual.data(), residual.data() + residual.size());
  }
  out << result.dump(2) << "\n";
  return absl::OkStatus();
}

}  // namespace automoma::cli
