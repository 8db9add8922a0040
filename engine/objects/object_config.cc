#include "engine/objects/object_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

struct Context {
  std::string origin;
  absl::Status Error(const YAML::Node& node, const std::string& what) const {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", node.Mark().line + 1, ": ", what));
  }
};

absl::StatusOr<std::string> ReadString(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) return ctx.Error(node, absl::StrCat("'", key, "' must be a string"));
  return node.as<std::string>();
}

absl::StatusOr<double> ReadFinite(const Context& ctx, const YAML::Node& node, const std::string& key) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return ctx.Error(node, absl::StrCat("'", key, "' must be a number"));
  }
  if (!std::isfinite(v)) return ctx.Error(node, absl::StrCat("'", key, "' is not finite"));
  return v;
}

absl::StatusOr<Eigen::Vector3d> ReadVector3(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 3) return ctx.Error(node, absl::StrCat("'", key, "' must be [a, b, c]"));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    AUTOMOMA_ASSIGN_OR_RETURN(v[i], ReadFinite(ctx, node[i], key));
  }
  return v;
}

bool IsActuated(const JointDescription& j) { return j.type != JointType::kFixed && !j.mimic; }

absl::Status CheckKeys(const Context& ctx, const YAML::Node& map, const std::set<std::string>& known,
                       const std::string& where) {
  for (const auto& item : map) {
    const std::string key = item.first.as<std::string>();
    if (!known.contains(key)) {
      return ctx.Error(item.first, absl::StrCat("unknown key '", key, "' in ", where, " (known: ",
                                                absl::StrJoin(known, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

// Defaults that make a bare URDF usable as an object.
void FillDefaults(ObjectDescription& object) {
  if (object.handle_link.empty()) object.handle_link = object.tree.root_link;
  for (const auto& j : object.tree.joints) {
    if (!IsActuated(j)) continue;
    if (!object.default_joint_values.contains(j.name)) {
      double v = 0.0;
      if (j.limits && (v < j.limits->lower || v > j.limits->upper)) v = j.limits->lower;
      object.default_joint_values[j.name] = v;
    }
  }
}

}  // namespace

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

absl::StatusOr<ObjectDescription> ParseObjectConfig(const std::string& yaml_text, const std::string& base_dir,
                                                    const std::string& origin, const UrdfLoadOptions& options) {
  const Context ctx{origin};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", e.mark.line + 1, ": ", e.msg));
  }
  if (!root.IsMap()) return absl::InvalidArgumentError(absl::StrCat(origin, ": expected a mapping"));
  AUTOMOMA_RETURN_IF_ERROR(CheckKeys(ctx, root,
                                     {"name", "urdf", "fixed_link", "handle_link", "task_joints",
                                      "default_joint_values", "grasps", "constraint"},
                                     "object config"));
  if (!root["urdf"]) return absl::InvalidArgumentError(absl::StrCat(origin, ": missing required key 'urdf'"));

  ObjectDescription object;
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string urdf_rel, ReadString(ctx, root["urdf"], "urdf"));
  const fs::path urdf_path = fs::path(urdf_rel).is_absolute() ? fs::path(urdf_rel) : fs::path(base_dir) / urdf_rel;
  AUTOMOMA_ASSIGN_OR_RETURN(object.tree, LoadUrdfFile(urdf_path.string(), options));
  object.warnings = object.tree.warnings;
  object.name = object.tree.name;
  if (root["name"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(object.name, ReadString(ctx, root["name"], "name"));
  }

  auto require_link = [&](const YAML::Node& node, const std::string& key, std::string& out) -> absl::Status {
    AUTOMOMA_ASSIGN_OR_RETURN(out, ReadString(ctx, node, key));
    if (!out.empty() && object.tree.FindLink(out) == nullptr) {
      return ctx.Error(node, absl::StrCat(key, " '", out, "' is not a link of ", urdf_path.filename().string()));
    }
    return absl::OkStatus();
  };
  if (root["fixed_link"]) {
    AUTOMOMA_RETURN_IF_ERROR(require_link(root["fixed_link"], "fixed_link", object.fixed_link));
  }
  if (root["handle_link"]) {
    AUTOMOMA_RETURN_IF_ERROR(require_link(root["handle_link"], "handle_link", object.handle_link));
  }

  object.constraint = object.fixed_link.empty() ? ObjectConstraint::kFree : ObjectConstraint::kFixed;
  if (root["constraint"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string c, ReadString(ctx, root["constraint"], "constraint"));
    if (c == "fixed") {
      object.constraint = ObjectConstraint::kFixed;
    } else if (c == "planar") {
      object.constraint = ObjectConstraint::kPlanar;
    } else if (c == "free") {
      object.constraint = ObjectConstraint::kFree;
    } else {
      return ctx.Error(root["constraint"], absl::StrCat("constraint '", c, "' is not one of fixed, planar, free"));
    }
  }

  auto require_joint = [&](const YAML::Node& node, const std::string& name) -> absl::StatusOr<const JointDescription*> {
    const JointDescription* joint = object.tree.FindJoint(name);
    if (joint == nullptr) {
      return ctx.Error(node, absl::StrCat("joint '", name, "' is not in ", urdf_path.filename().string()));
    }
    if (!IsActuated(*joint)) {
      return ctx.Error(node, absl::StrCat("joint '", name, "' is fixed or a mimic joint; it cannot be set"));
    }
    return joint;
  };
  if (const YAML::Node tj = root["task_joints"]) {
    if (!tj.IsSequence()) return ctx.Error(tj, "'task_joints' must be a list of joint names");
    for (const auto& node : tj) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, ReadString(ctx, node, "task_joints"));
      AUTOMOMA_RETURN_IF_ERROR(require_joint(node, name).status());
      object.task_joints.push_back(name);
    }
  }
  if (const YAML::Node dv = root["default_joint_values"]) {
    if (!dv.IsMap()) return ctx.Error(dv, "'default_joint_values' must map joint names to values");
    for (const auto& item : dv) {
      const std::string name = item.first.as<std::string>();
      AUTOMOMA_ASSIGN_OR_RETURN(const JointDescription* joint, require_joint(item.first, name));
      AUTOMOMA_ASSIGN_OR_RETURN(const double value, ReadFinite(ctx, item.second, name));
      if (joint->limits && joint->type != JointType::kContinuous &&
          (value < joint->limits->lower || value > joint->limits->upper)) {
        return ctx.Error(item.second, absl::StrCat("default value ", value, " of '", name, "' is outside [",
                                                   joint->limits->lower, ", ", joint->limits->upper, "]"));
      }
      object.default_joint_values[name] = value;
    }
  }
  if (const YAML::Node grasps = root["grasps"]) {
    if (!grasps.IsSequence()) return ctx.Error(grasps, "'grasps' must be a list");
    std::set<std::string> names;
    for (const auto& g : grasps) {
      if (!g.IsMap()) return ctx.Error(g, "a grasp must be a mapping {name, xyz, rpy}");
      AUTOMOMA_RETURN_IF_ERROR(CheckKeys(ctx, g, {"name", "link", "xyz", "rpy"}, "grasp"));
      Grasp grasp;
      grasp.name = g["name"] ? g["name"].as<std::string>() : absl::StrCat("grasp_", object.grasps.size());
      if (!names.insert(grasp.name).second) return ctx.Error(g, absl::StrCat("duplicate grasp name '", grasp.name, "'"));
      grasp.link = object.handle_link;
      if (g["link"]) AUTOMOMA_RETURN_IF_ERROR(require_link(g["link"], "grasp link", grasp.link));
      if (grasp.link.empty()) return ctx.Error(g, "grasp has no link and the object has no handle_link");
      Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
      if (g["xyz"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(xyz, ReadVector3(ctx, g["xyz"], "xyz"));
      }
      if (g["rpy"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(rpy, ReadVector3(ctx, g["rpy"], "rpy"));
      }
      grasp.X_LinkTcp = PoseFromXyzRpy(xyz, rpy);
      object.grasps.push_back(std::move(grasp));
    }
  }
  FillDefaults(object);
  return object;
}

absl::StatusOr<ObjectDescription> LoadObjectConfig(const std::string& path, const UrdfLoadOptions& options) {
  const fs::path p(path);
  if (p.extension() == ".urdf" || p.extension() == ".xml") {
    ObjectDescription object;
    AUTOMOMA_ASSIGN_OR_RETURN(object.tree, LoadUrdfFile(path, options));
    object.name = object.tree.name;
    object.source_path = path;
    object.warnings = object.tree.warnings;
    object.fixed_link = object.tree.root_link;
    for (const auto& j : object.tree.joints) {
      if (IsActuated(j)) object.task_joints.push_back(j.name);
    }
    FillDefaults(object);
    return object;
  }
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read object config '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  AUTOMOMA_ASSIGN_OR_RETURN(ObjectDescription object,
                            ParseObjectConfig(text.str(), p.parent_path().string(), path, options));
  object.source_path = path;
  return object;
}

}  // namespace automoma
