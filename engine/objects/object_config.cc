#include "engine/objects/object_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

bool IsActuated(const JointDescription& j) { return j.type != JointType::kFixed && !j.mimic; }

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

// The keys of an object YAML that refer to the loaded URDF: links
// (fixed_link, handle_link, constraint), joints (task_joints,
// default_joint_values) and grasps.
struct ObjectYaml {
  const YamlReader& yaml;
  ObjectDescription& object;
  std::string urdf_name;  // for messages

  // `label` names the link's role in the message ("fixed_link", "grasp link").
  absl::Status RequireLink(const YAML::Node& node, const std::string& key, const std::string& label,
                           std::string& out) const {
    AUTOMOMA_ASSIGN_OR_RETURN(out, yaml.String(node, key));
    if (!out.empty() && object.tree.FindLink(out) == nullptr) {
      return yaml.Error(node, key,
                        absl::StrCat(label, " '", out, "' is not a link of ", urdf_name));
    }
    return absl::OkStatus();
  }

  absl::StatusOr<const JointDescription*> RequireJoint(const YAML::Node& node,
                                                       const std::string& key,
                                                       const std::string& name) const {
    const JointDescription* joint = object.tree.FindJoint(name);
    if (joint == nullptr)
      return yaml.Error(node, key, absl::StrCat("joint '", name, "' is not in ", urdf_name));
    if (!IsActuated(*joint)) {
      return yaml.Error(
          node, key,
          absl::StrCat("joint '", name, "' is fixed or a mimic joint; it cannot be set"));
    }
    return joint;
  }

  absl::Status Links(const YAML::Node& root) const {
    if (root["fixed_link"]) {
      AUTOMOMA_RETURN_IF_ERROR(
          RequireLink(root["fixed_link"], "fixed_link", "fixed_link", object.fixed_link));
    }
    if (root["handle_link"]) {
      AUTOMOMA_RETURN_IF_ERROR(
          RequireLink(root["handle_link"], "handle_link", "handle_link", object.handle_link));
    }
    object.constraint =
        object.fixed_link.empty() ? ChainConstraint::kFree : ChainConstraint::kFixed;
    if (const YAML::Node node = root["constraint"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string c, yaml.String(node, "constraint"));
      if (c == "fixed") {
        object.constraint = ChainConstraint::kFixed;
      } else if (c == "planar") {
        object.constraint = ChainConstraint::kPlanar;
      } else if (c == "free") {
        object.constraint = ChainConstraint::kFree;
      } else {
        return yaml.Error(node, "constraint",
                          absl::StrCat("constraint '", c, "' is not one of fixed, planar, free"));
      }
    }
    return absl::OkStatus();
  }

  absl::Status Joints(const YAML::Node& root) const {
    if (const YAML::Node tj = root["task_joints"]) {
      if (!tj.IsSequence()) return yaml.Error(tj, "task_joints", "expected a list of joint names");
      for (const auto& node : tj) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, yaml.String(node, "task_joints"));
        AUTOMOMA_RETURN_IF_ERROR(RequireJoint(node, "task_joints", name).status());
        object.task_joints.push_back(name);
      }
    }
    if (const YAML::Node dv = root["default_joint_values"]) {
      if (!dv.IsMap())
        return yaml.Error(dv, "default_joint_values", "expected a map of joint name to value");
      for (const auto& item : dv) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string name,
                                  yaml.String(item.first, "default_joint_values"));
        const std::string key = YamlReader::Join("default_joint_values", name);
        AUTOMOMA_ASSIGN_OR_RETURN(const JointDescription* joint,
                                  RequireJoint(item.first, key, name));
        AUTOMOMA_ASSIGN_OR_RETURN(const double value, yaml.Double(item.second, key));
        if (joint->limits && joint->type != JointType::kContinuous &&
            (value < joint->limits->lower || value > joint->limits->upper)) {
          return yaml.Error(item.second, key,
                            absl::StrCat("default value ", value, " of '", name, "' is outside [",
                                         joint->limits->lower, ", ", joint->limits->upper, "]"));
        }
        object.default_joint_values[name] = value;
      }
    }
    return absl::OkStatus();
  }

  absl::Status Grasps(const YAML::Node& root) const {
    const YAML::Node grasps = root["grasps"];
    if (!grasps) return absl::OkStatus();
    if (!grasps.IsSequence()) return yaml.Error(grasps, "grasps", "expected a list");
    std::set<std::string> names;
    for (const auto& g : grasps) {
      if (!g.IsMap()) return yaml.Error(g, "grasps", "a grasp must be a mapping {name, xyz, rpy}");
      AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(g, "grasps", {"name", "link", "xyz", "rpy"}));
      Grasp grasp;
      grasp.name = absl::StrCat("grasp_", object.grasps.size());
      if (g["name"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(grasp.name, yaml.String(g["name"], "grasps.name"));
      }
      const std::string key = YamlReader::Join("grasps", grasp.name);
      if (!names.insert(grasp.name).second) {
        return yaml.Error(g, key, absl::StrCat("duplicate grasp name '", grasp.name, "'"));
      }
      grasp.link = object.handle_link;
      if (g["link"]) {
        AUTOMOMA_RETURN_IF_ERROR(
            RequireLink(g["link"], YamlReader::Join(key, "link"), "grasp link", grasp.link));
      }
      if (grasp.link.empty())
        return yaml.Error(g, key, "grasp has no link and the object has no handle_link");
      AUTOMOMA_ASSIGN_OR_RETURN(grasp.X_HG, yaml.XyzRpyPose(g, key));
      object.grasps.push_back(std::move(grasp));
    }
    return absl::OkStatus();
  }
};

}  // namespace

absl::StatusOr<ObjectDescription> ParseObjectConfig(const std::string& yaml_text,
                                                    const std::string& base_dir,
                                                    const std::string& origin,
                                                    const UrdfLoadOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, origin));
  const YamlReader yaml(origin);
  if (!root.IsMap()) return yaml.Error(root, "", "expected a mapping");
  AUTOMOMA_RETURN_IF_ERROR(
      yaml.CheckKeys(root, "",
                     {"name", "urdf", "fixed_link", "handle_link", "task_joints",
                      "default_joint_values", "grasps", "constraint"}));
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node urdf, yaml.Required(root, "", "urdf"));

  ObjectDescription object;
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string urdf_rel, yaml.String(urdf, "urdf"));
  const fs::path urdf_path =
      fs::path(urdf_rel).is_absolute() ? fs::path(urdf_rel) : fs::path(base_dir) / urdf_rel;
  AUTOMOMA_ASSIGN_OR_RETURN(object.tree, LoadUrdfFile(urdf_path.string(), options));
  object.warnings = object.tree.warnings;
  object.name = object.tree.name;
  if (root["name"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(object.name, yaml.String(root["name"], "name"));
  }
  const ObjectYaml reader{yaml, object, urdf_path.filename().string()};
  AUTOMOMA_RETURN_IF_ERROR(reader.Links(root));
  AUTOMOMA_RETURN_IF_ERROR(reader.Joints(root));
  AUTOMOMA_RETURN_IF_ERROR(reader.Grasps(root));
  FillDefaults(object);
  return object;
}

absl::StatusOr<ObjectDescription> LoadObjectConfig(const std::string& path,
                                                   const UrdfLoadOptions& options) {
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
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved,
                            ResolveFile(options.files, p, "object config"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "object config"));
  AUTOMOMA_ASSIGN_OR_RETURN(
      ObjectDescription object,
      ParseObjectConfig(text, resolved.parent_path().string(), path, options));
  object.source_path = path;
  return object;
}

}  // namespace automoma
