#include "engine/kinematics/robot.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"
#include "engine/kinematics/srdf.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLimitTolerance = 1e-9;

std::string Absolute(const std::string& path, const std::string& base_dir) {
  fs::path p(path);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

}  // namespace

// ---------------------------------------------------------------------------

absl::Status InsertPlanarBase(KinematicTree& tree, const PlanarBaseOptions& o) {
  if (tree.root_link.empty() || !tree.FindLink(tree.root_link)) {
    return absl::InvalidArgumentError("InsertPlanarBase: the tree has no root link");
  }
  for (const std::string* name : {&o.origin_link, &o.x_link, &o.y_link}) {
    if (tree.FindLink(*name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("InsertPlanarBase: link '", *name, "' already exists"));
    }
  }
  for (const std::string* name : {&o.x_joint, &o.y_joint, &o.yaw_joint}) {
    if (tree.FindJoint(*name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("InsertPlanarBase: joint '", *name, "' already exists"));
    }
  }
  auto check = [](const std::string& what, double lo, double hi) -> absl::Status {
    if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
      return absl::InvalidArgumentError(
          absl::StrCat("InsertPlanarBase: invalid ", what, " limits [", lo, ", ", hi, "]"));
    }
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(check("x", o.x_lower, o.x_upper));
  AUTOMOMA_RETURN_IF_ERROR(check("y", o.y_lower, o.y_upper));
  if (o.yaw_limits)
    AUTOMOMA_RETURN_IF_ERROR(check("yaw", o.yaw_limits->first, o.yaw_limits->second));
  if (!o.velocity.allFinite() || (o.velocity.array() < 0).any()) {
    return absl::InvalidArgumentError("InsertPlanarBase: velocity limits must be finite and >= 0");
  }

  auto make_joint = [](const std::string& name, JointType type, const std::string& parent,
                       const std::string& child, const Eigen::Vector3d& axis, double lo, double hi,
                       double velocity) {
    JointDescription j;
    j.name = name;
    j.type = type;
    j.parent_link = parent;
    j.child_link = child;
    j.axis = axis;
    j.limits = JointLimits{lo, hi, velocity, 0.0};
    return j;
  };
  std::vector<JointDescription> joints = {
      make_joint(o.x_joint, JointType::kPrismatic, o.origin_link, o.x_link,
                 Eigen::Vector3d::UnitX(), o.x_lower, o.x_upper, o.velocity[0]),
      make_joint(o.y_joint, JointType::kPrismatic, o.x_link, o.y_link, Eigen::Vector3d::UnitY(),
                 o.y_lower, o.y_upper, o.velocity[1]),
      o.yaw_limits ? make_joint(o.yaw_joint, JointType::kRevolute, o.y_link, tree.root_link,
                                Eigen::Vector3d::UnitZ(), o.yaw_limits->first, o.yaw_limits->second,
                                o.velocity[2])
                   : make_joint(o.yaw_joint, JointType::kContinuous, o.y_link, tree.root_link,
                                Eigen::Vector3d::UnitZ(), -kInf, kInf, o.velocity[2]),
  };
  std::vector<LinkDescription> links(3);
  links[0].name = o.origin_link;
  links[1].name = o.x_link;
  links[2].name = o.y_link;
  tree.links.insert(tree.links.begin(), links.begin(), links.end());
  tree.joints.insert(tree.joints.begin(), joints.begin(), joints.end());
  tree.root_link = o.origin_link;
  return absl::OkStatus();
}

absl::Status AttachTree(KinematicTree& parent, const KinematicTree& child,
                        const std::string& parent_link, const Eigen::Isometry3d& X_PC,
                        const std::string& joint_name) {
  if (!parent.FindLink(parent_link)) {
    return absl::InvalidArgumentError(absl::StrCat("AttachTree: parent link '", parent_link,
                                                   "' is not a link of '", parent.name, "'"));
  }
  if (child.root_link.empty() || !child.FindLink(child.root_link)) {
    return absl::InvalidArgumentError(
        absl::StrCat("AttachTree: tree '", child.name, "' has no root link"));
  }
  if (!X_PC.matrix().allFinite())
    return absl::InvalidArgumentError("AttachTree: non-finite mount transform");
  std::vector<std::string> clashes;
  for (const LinkDescription& l : child.links) {
    if (parent.FindLink(l.name)) clashes.push_back(absl::StrCat("link '", l.name, "'"));
  }
  for (const JointDescription& j : child.joints) {
    if (parent.FindJoint(j.name) || j.name == joint_name)
      clashes.push_back(absl::StrCat("joint '", j.name, "'"));
  }
  if (parent.FindJoint(joint_name)) clashes.push_back(absl::StrCat("joint '", joint_name, "'"));
  if (!clashes.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("AttachTree: names in both '", parent.name,
                                                   "' and '", child.name,
                                                   "': ", absl::StrJoin(clashes, ", ")));
  }
  JointDescription mount;
  mount.name = joint_name;
  mount.type = JointType::kFixed;
  mount.parent_link = parent_link;
  mount.child_link = child.root_link;
  mount.X_PJ = X_PC;
  parent.links.insert(parent.links.end(), child.links.begin(), child.links.end());
  parent.joints.push_back(mount);
  parent.joints.insert(parent.joints.end(), child.joints.begin(), child.joints.end());
  parent.warnings.insert(parent.warnings.end(), child.warnings.begin(), child.warnings.end());
  return absl::OkStatus();
}

absl::StatusOr<CuroboCspace> ReadCuroboCspace(const std::string& path, const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolveFile(files, path, "cuRobo robot YAML"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "cuRobo robot YAML"));
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(text, path));
  const YamlReader yaml(path);
  YAML::Node kinematics;
  if (root.IsMap() && root["robot_cfg"] && root["robot_cfg"]["kinematics"]) {
    kinematics = root["robot_cfg"]["kinematics"];
  } else if (root.IsMap() && root["kinematics"]) {
    kinematics = root["kinematics"];
  } else {
    kinematics = root;
  }
  const YAML::Node cspace = kinematics.IsMap() ? kinematics["cspace"] : YAML::Node();
  if (!cspace || !cspace.IsMap()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": no robot_cfg.kinematics.cspace block"));
  }
  CuroboCspace out;
  const YAML::Node names = cspace["joint_names"];
  if (!names || !names.IsSequence() || names.size() == 0) {
    return yaml.Error(names ? names : cspace, "cspace.joint_names",
                      "expected a non-empty list of joint names");
  }
  for (size_t i = 0; i < names.size(); ++i) {
    AUTOMOMA_ASSIGN_OR_RETURN(std::string n, yaml.NonEmptyString(names[i], "cspace.joint_names"));
    out.joint_names.push_back(n);
  }
  const int n = static_cast<int>(out.joint_names.size());
  auto list = [&](const char* key, std::vector<double>& dst, bool scalar_ok) -> absl::Status {
    const YAML::Node node = cspace[key];
    if (!node) return absl::OkStatus();
    const std::string k = absl::StrCat("cspace.", key);
    if (scalar_ok && node.IsScalar()) {
      AUTOMOMA_ASSIGN_OR_RETURN(double v, yaml.Double(node, k));
      dst.assign(n, v);
      return absl::OkStatus();
    }
    AUTOMOMA_ASSIGN_OR_RETURN(dst, yaml.Doubles(node, k, n));
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(
      list(cspace["retract_config"] ? "retract_config" : "default_joint_position",
           out.retract_config, false));
  AUTOMOMA_RETURN_IF_ERROR(list("null_space_weight", out.null_space_weight, false));
  AUTOMOMA_RETURN_IF_ERROR(list("cspace_distance_weight", out.cspace_distance_weight, false));
  AUTOMOMA_RETURN_IF_ERROR(list("max_acceleration", out.max_acceleration, true));
  AUTOMOMA_RETURN_IF_ERROR(list("max_jerk", out.max_jerk, true));
  if (kinematics.IsMap() && kinematics["lock_joints"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(out.lock_joints,
                              yaml.DoubleMap(kinematics["lock_joints"], "kinematics.lock_joints"));
  }
  return out;
}

namespace {

// ParseRobotConfig, one group of keys per step (the header comment's order).
class RobotConfigParser {
 public:
  RobotConfigParser(const YAML::Node& root, const std::string& base_dir, const std::string& source)
      : yaml_(source), root_(root), base_dir_(base_dir) {
    c_.source = source;
  }

  absl::StatusOr<RobotConfig> Parse() {
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(root_, "",
                                             {"name",
                                              "urdf",
                                              "base_urdf",
                                              "arm_urdf",
                                              "mount",
                                              "package_roots",
                                              "missing_meshes",
                                              "base_link",
                                              "end_effector_link",
                                              "virtual_base",
                                              "locked_joints",
                                              "joint_weights",
                                              "velocity_limits",
                                              "acceleration_limits",
                                              "default_acceleration_limit",
                                              "jerk_limits",
                                              "default_jerk_limit",
                                              "retract_config",
                                              "curobo",
                                              "srdf",
                                              "self_collision_ignore",
                                              "home_pose_contacts",
                                              "tcp_axes"}));
    AUTOMOMA_RETURN_IF_ERROR(ParseModelFiles());
    AUTOMOMA_RETURN_IF_ERROR(ParseMount());
    AUTOMOMA_RETURN_IF_ERROR(ParseUrdfOptions());
    AUTOMOMA_RETURN_IF_ERROR(ParseVirtualBase());
    AUTOMOMA_RETURN_IF_ERROR(ParseJointMaps());
    AUTOMOMA_RETURN_IF_ERROR(StringKey("srdf", c_.srdf, true));
    AUTOMOMA_RETURN_IF_ERROR(ParseSelfCollisionIgnore());
    AUTOMOMA_RETURN_IF_ERROR(ParseTcpAxes());
    AUTOMOMA_RETURN_IF_ERROR(ParseHomePoseContacts());
    AUTOMOMA_RETURN_IF_ERROR(ParseCurobo());
    return std::move(c_);
  }

 private:
  absl::Status StringKey(const char* key, std::string& dst, bool is_path) {
    if (!root_[key]) return absl::OkStatus();
    AUTOMOMA_ASSIGN_OR_RETURN(dst, yaml_.NonEmptyString(root_[key], key));
    if (is_path) dst = Absolute(dst, base_dir_);
    return absl::OkStatus();
  }

  // name, urdf | base_urdf + arm_urdf, base_link, end_effector_link.
  absl::Status ParseModelFiles() {
    AUTOMOMA_RETURN_IF_ERROR(StringKey("name", c_.name, false));
    AUTOMOMA_RETURN_IF_ERROR(StringKey("urdf", c_.urdf, true));
    AUTOMOMA_RETURN_IF_ERROR(StringKey("base_urdf", c_.base_urdf, true));
    AUTOMOMA_RETURN_IF_ERROR(StringKey("arm_urdf", c_.arm_urdf, true));
    AUTOMOMA_RETURN_IF_ERROR(StringKey("base_link", c_.base_link, false));
    AUTOMOMA_RETURN_IF_ERROR(StringKey("end_effector_link", c_.end_effector_link, false));
    if (c_.end_effector_link.empty())
      return yaml_.Error(root_, "", "missing required key 'end_effector_link'");
    if (c_.urdf.empty() == (c_.base_urdf.empty() && c_.arm_urdf.empty())) {
      return yaml_.Error(root_, "urdf", "give either 'urdf' or both 'base_urdf' and 'arm_urdf'");
    }
    if (c_.urdf.empty() && (c_.base_urdf.empty() || c_.arm_urdf.empty())) {
      return yaml_.Error(root_, c_.base_urdf.empty() ? "base_urdf" : "arm_urdf",
                         "required with the other one");
    }
    return absl::OkStatus();
  }

  absl::Status ParseMount() {
    if (const YAML::Node m = root_["mount"]) {
      AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(m, "mount", {"parent_link", "xyz", "rpy", "joint"}));
      MountConfig mount;
      AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node parent, yaml_.Required(m, "mount", "parent_link"));
      AUTOMOMA_ASSIGN_OR_RETURN(mount.parent_link,
                                yaml_.NonEmptyString(parent, "mount.parent_link"));
      if (m["joint"]) {
        AUTOMOMA_ASSIGN_OR_RETURN(mount.joint_name,
                                  yaml_.NonEmptyString(m["joint"], "mount.joint"));
      }
      AUTOMOMA_ASSIGN_OR_RETURN(mount.X_PA, yaml_.XyzRpyPose(m, "mount"));
      c_.mount = mount;
    }
    if (!c_.urdf.empty() && c_.mount)
      return yaml_.Error(root_["mount"], "mount", "only with base_urdf and arm_urdf");
    if (c_.urdf.empty() && !c_.mount) {
      return yaml_.Error(root_, "",
                         "missing required key 'mount' (required with base_urdf and arm_urdf)");
    }
    return absl::OkStatus();
  }

  // package_roots, missing_meshes.
  absl::Status ParseUrdfOptions() {
    if (const YAML::Node p = root_["package_roots"]) {
      if (!p.IsMap())
        return yaml_.Error(p, "package_roots", "expected a map of package name to folder");
      for (const auto& kv : p) {
        AUTOMOMA_ASSIGN_OR_RETURN(std::string name,
                                  yaml_.NonEmptyString(kv.first, "package_roots"));
        AUTOMOMA_ASSIGN_OR_RETURN(
            std::string dir,
            yaml_.NonEmptyString(kv.second, YamlReader::Join("package_roots", name)));
        c_.urdf_options.package_roots[name] = Absolute(dir, base_dir_);
      }
    }
    if (const YAML::Node m = root_["missing_meshes"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string v, yaml_.NonEmptyString(m, "missing_meshes"));
      if (v == "error")
        c_.urdf_options.missing_mesh = MissingMeshPolicy::kError;
      else if (v == "warn")
        c_.urdf_options.missing_mesh = MissingMeshPolicy::kWarn;
      else if (v == "ignore")
        c_.urdf_options.missing_mesh = MissingMeshPolicy::kIgnore;
      else
        return yaml_.Error(m, "missing_meshes", "expected error, warn or ignore");
    }
    return absl::OkStatus();
  }

  absl::Status ParseVirtualBase() {
    const YAML::Node vb = root_["virtual_base"];
    if (!vb) return absl::OkStatus();
    AUTOMOMA_RETURN_IF_ERROR(
        yaml_.CheckKeys(vb, "virtual_base", {"x", "y", "yaw", "velocity", "acceleration"}));
    VirtualBaseConfig v;
    if (vb["x"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(auto r, yaml_.Range(vb["x"], "virtual_base.x"));
      std::tie(v.joints.x_lower, v.joints.x_upper) = r;
    }
    if (vb["y"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(auto r, yaml_.Range(vb["y"], "virtual_base.y"));
      std::tie(v.joints.y_lower, v.joints.y_upper) = r;
    }
    if (const YAML::Node yaw = vb["yaw"]) {
      if (!(yaw.IsScalar() && yaw.Scalar() == "continuous")) {
        AUTOMOMA_ASSIGN_OR_RETURN(v.joints.yaw_limits, yaml_.Range(yaw, "virtual_base.yaw"));
      }
    }
    if (vb["velocity"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(v.joints.velocity,
                                yaml_.Vector3(vb["velocity"], "virtual_base.velocity"));
      if ((v.joints.velocity.array() <= 0).any()) {
        return yaml_.Error(vb["velocity"], "virtual_base.velocity", "must be > 0");
      }
    }
    if (vb["acceleration"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(v.acceleration,
                                yaml_.Vector3(vb["acceleration"], "virtual_base.acceleration"));
      if ((v.acceleration->array() <= 0).any()) {
        return yaml_.Error(vb["acceleration"], "virtual_base.acceleration", "must be > 0");
      }
    }
    c_.virtual_base = v;
    return absl::OkStatus();
  }

  // locked_joints, joint_weights, *_limits, default_*_limit, retract_config.
  absl::Status ParseJointMaps() {
    const std::pair<const char*, std::map<std::string, double>*> maps[] = {
        {"locked_joints", &c_.locked_joints},     {"joint_weights", &c_.joint_weights},
        {"velocity_limits", &c_.velocity_limits}, {"acceleration_limits", &c_.acceleration_limits},
        {"jerk_limits", &c_.jerk_limits},         {"retract_config", &c_.retract_config}};
    for (const auto& [key, dst] : maps) {
      if (!root_[key]) continue;
      AUTOMOMA_ASSIGN_OR_RETURN(*dst, yaml_.DoubleMap(root_[key], key));
    }
    for (const auto& [key, m] : maps) {
      if (std::string(key) == "locked_joints" || std::string(key) == "retract_config") continue;
      for (const auto& [joint, value] : *m) {
        if (!(value > 0))
          return yaml_.Error(root_[key][joint], YamlReader::Join(key, joint), "must be > 0");
      }
    }
    for (const char* key : {"default_acceleration_limit", "default_jerk_limit"}) {
      if (!root_[key]) continue;
      AUTOMOMA_ASSIGN_OR_RETURN(double v, yaml_.Double(root_[key], key));
      if (!(v > 0)) return yaml_.Error(root_[key], key, "must be > 0");
      (key == std::string("default_acceleration_limit") ? c_.default_acceleration_limit
                                                        : c_.default_jerk_limit) = v;
    }
    return absl::OkStatus();
  }

  // cuRobo's {link: [links]} or a list of [a, b] pairs.
  absl::Status ParseSelfCollisionIgnore() {
    const YAML::Node ig = root_["self_collision_ignore"];
    if (!ig) return absl::OkStatus();
    auto pair = [&](const std::string& a, const std::string& b) {
      if (a != b) c_.self_collision_ignore.emplace_back(std::min(a, b), std::max(a, b));
    };
    if (ig.IsMap()) {
      for (const auto& kv : ig) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string a,
                                  yaml_.String(kv.first, "self_collision_ignore"));
        const std::string key = YamlReader::Join("self_collision_ignore", a);
        if (!kv.second.IsSequence())
          return yaml_.Error(kv.second, key, "expected a list of link names");
        for (const YAML::Node& b : kv.second) {
          AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, yaml_.NonEmptyString(b, key));
          pair(a, name);
        }
      }
    } else if (ig.IsSequence()) {
      for (const YAML::Node& p : ig) {
        if (!p.IsSequence() || p.size() != 2) {
          return yaml_.Error(p, "self_collision_ignore", "expected a pair [link_a, link_b]");
        }
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string a,
                                  yaml_.NonEmptyString(p[0], "self_collision_ignore"));
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string b,
                                  yaml_.NonEmptyString(p[1], "self_collision_ignore"));
        pair(a, b);
      }
    } else {
      return yaml_.Error(ig, "self_collision_ignore",
                         "expected {link: [links]} or a list of [link_a, link_b] pairs");
    }
    return absl::OkStatus();
  }

  absl::Status ParseTcpAxes() {
    const YAML::Node ax = root_["tcp_axes"];
    if (!ax) return absl::OkStatus();
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(ax, "tcp_axes", {"approach", "closing"}));
    auto axis = [&](const char* key, Eigen::Vector3d& out) -> absl::Status {
      if (!ax[key]) return absl::OkStatus();
      const std::string where = YamlReader::Join("tcp_axes", key);
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string v, yaml_.NonEmptyString(ax[key], where));
      const bool negative = !v.empty() && v[0] == '-';
      const std::string name = negative ? v.substr(1) : v;
      if (name != "x" && name != "y" && name != "z") {
        return yaml_.Error(ax[key], where, "expected x, y, z, -x, -y or -z");
      }
      out = Eigen::Vector3d::Unit(name[0] - 'x') * (negative ? -1.0 : 1.0);
      return absl::OkStatus();
    };
    AUTOMOMA_RETURN_IF_ERROR(axis("approach", c_.tcp_approach));
    AUTOMOMA_RETURN_IF_ERROR(axis("closing", c_.tcp_closing));
    if (std::abs(c_.tcp_approach.dot(c_.tcp_closing)) > 0.5) {
      return yaml_.Error(ax, "tcp_axes", "approach and closing must be perpendicular axes");
    }
    return absl::OkStatus();
  }

  absl::Status ParseHomePoseContacts() {
    const YAML::Node h = root_["home_pose_contacts"];
    if (!h) return absl::OkStatus();
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string v, yaml_.NonEmptyString(h, "home_pose_contacts"));
    if (v == "excuse")
      c_.excuse_home_pose_contacts = true;
    else if (v == "check")
      c_.excuse_home_pose_contacts = false;
    else
      return yaml_.Error(h, "home_pose_contacts", "expected excuse or check");
    return absl::OkStatus();
  }

  absl::Status ParseCurobo() {
    const YAML::Node cu = root_["curobo"];
    if (!cu) return absl::OkStatus();
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(cu, "curobo", {"file", "lock_joints"}));
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node file, yaml_.Required(cu, "curobo", "file"));
    AUTOMOMA_ASSIGN_OR_RETURN(c_.curobo_yaml, yaml_.NonEmptyString(file, "curobo.file"));
    c_.curobo_yaml = Absolute(c_.curobo_yaml, base_dir_);
    if (cu["lock_joints"]) {
      // yaml-cpp's spellings (yes/on/...) as before the shared reader.
      AUTOMOMA_ASSIGN_OR_RETURN(
          c_.curobo_lock_joints,
          yaml_.Bool(cu["lock_joints"], "curobo.lock_joints", /*yaml11_spellings=*/true));
    }
    return absl::OkStatus();
  }

  const YamlReader yaml_;
  const YAML::Node root_;
  const std::string base_dir_;
  RobotConfig c_;
};

}  // namespace

absl::StatusOr<RobotConfig> ParseRobotConfig(const std::string& yaml_text,
                                             const std::string& base_dir,
                                             const std::string& source) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, source));
  return RobotConfigParser(root, base_dir, source).Parse();
}

absl::StatusOr<RobotConfig> ReadRobotConfigFile(const std::string& path,
                                                const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolveFile(files, path, "robot config"));
  AUTOMOMA_ASSIGN_OR_RETURN(std::string text, ReadFile(resolved, "robot config"));
  std::error_code ec;
  AUTOMOMA_ASSIGN_OR_RETURN(
      RobotConfig config,
      ParseRobotConfig(text, fs::absolute(resolved, ec).parent_path().string(), path));
  config.urdf_options.files = files;
  return config;
}

namespace {

// The link with the most movable joints between it and the root (the tip of
// the longest chain: an arm's flange or hand); ties go to the first link.
std::string DeepestLink(const Model& model) {
  std::vector<int> depth(model.num_links, 0);
  int best = 0;
  for (int l = 1; l < model.num_links; ++l) {
    depth[l] = depth[model.parent[l]] + (model.dof_of_link[l] >= 0 ? 1 : 0);
    if (depth[l] > depth[best]) best = l;
  }
  return model.link_names[best];
}

// XML text rather than a path: the first non-blank character is '<'.
bool IsXmlText(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r\n");
  return first != std::string::npos && s[first] == '<';
}

// AssembleRobot, one step per method in the order of robot.h's precedence.
class RobotAssembler {
 public:
  explicit RobotAssembler(const RobotConfig& config)
      : config_(config), where_(config.source.empty() ? "AssembleRobot" : config.source) {}

  absl::StatusOr<RobotDescription> Assemble() {
    AUTOMOMA_RETURN_IF_ERROR(CheckPackageRoots());
    AUTOMOMA_RETURN_IF_ERROR(LoadTree());
    AUTOMOMA_RETURN_IF_ERROR(AddVirtualBase());
    if (!config_.curobo_yaml.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(cspace_, ReadCuroboCspace(config_.curobo_yaml, files()));
    }
    AUTOMOMA_RETURN_IF_ERROR(Compile());
    AUTOMOMA_RETURN_IF_ERROR(ApplyPerDofSettings());
    AUTOMOMA_RETURN_IF_ERROR(CheckPerDofSettings());
    AUTOMOMA_RETURN_IF_ERROR(CollectSelfCollisionIgnore());
    robot_.excuse_home_pose_contacts = config_.excuse_home_pose_contacts;
    SetGraspTcp();
    robot_.warnings.insert(robot_.warnings.begin(), tree_.warnings.begin(), tree_.warnings.end());
    robot_.tree = std::move(tree_);
    return std::move(robot_);
  }

 private:
  const FileResolver* files() const { return config_.urdf_options.files; }

  template <typename... Parts>
  absl::Status Error(const Parts&... parts) const {
    return absl::InvalidArgumentError(absl::StrCat(where_, ": ", parts...));
  }

  // Package folders are where meshes come from: the resolver must allow them.
  absl::Status CheckPackageRoots() const {
    if (files() == nullptr) return absl::OkStatus();
    for (const auto& [name, dir] : config_.urdf_options.package_roots) {
      const absl::StatusOr<fs::path> allowed =
          files()->Resolve(dir, absl::StrCat("package root '", name, "'"));
      if (!allowed.ok()) {
        return absl::Status(allowed.status().code(),
                            absl::StrCat(where_, ": ", allowed.status().message()));
      }
    }
    return absl::OkStatus();
  }

  // The URDF (or base + arm joined at the mount), named, base link checked.
  absl::Status LoadTree() {
    if (!config_.urdf.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(tree_, LoadUrdfFile(config_.urdf, config_.urdf_options));
    } else if (!config_.urdf_text.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(tree_, LoadUrdfString(config_.urdf_text, "", config_.urdf_options));
    } else {
      if (config_.base_urdf.empty() || config_.arm_urdf.empty() || !config_.mount) {
        return Error("give either urdf, or base_urdf + arm_urdf + mount");
      }
      AUTOMOMA_ASSIGN_OR_RETURN(tree_, LoadUrdfFile(config_.base_urdf, config_.urdf_options));
      AUTOMOMA_ASSIGN_OR_RETURN(KinematicTree arm,
                                LoadUrdfFile(config_.arm_urdf, config_.urdf_options));
      const std::string base_name = tree_.name;
      AUTOMOMA_RETURN_IF_ERROR(AttachTree(tree_, arm, config_.mount->parent_link,
                                          config_.mount->X_PA, config_.mount->joint_name));
      tree_.name = absl::StrCat(base_name, "+", arm.name);
    }
    if (!config_.name.empty()) tree_.name = config_.name;
    robot_.name = tree_.name;
    if (!config_.base_link.empty() && config_.base_link != tree_.root_link) {
      return Error("base_link '", config_.base_link, "' is not the root link of the robot ('",
                   tree_.root_link, "')");
    }
    robot_.base_link = tree_.root_link;
    return absl::OkStatus();
  }

  absl::Status AddVirtualBase() {
    if (!config_.virtual_base) return absl::OkStatus();
    AUTOMOMA_RETURN_IF_ERROR(InsertPlanarBase(tree_, config_.virtual_base->joints));
    robot_.has_virtual_base = true;
    robot_.base_dofs = {config_.virtual_base->joints.x_joint, config_.virtual_base->joints.y_joint,
                        config_.virtual_base->joints.yaw_joint};
    return absl::OkStatus();
  }

  // Locked joints (the config's and cuRobo's), the Model, the end effector.
  absl::Status Compile() {
    robot_.locked_joints = config_.locked_joints;
    if (cspace_ && config_.curobo_lock_joints) {
      for (const auto& [joint, value] : cspace_->lock_joints) {
        if (!tree_.FindJoint(joint)) {
          return Error("cuRobo lock_joints names '", joint, "', which is not a joint of the robot");
        }
        robot_.locked_joints.emplace(joint, value);  // the config's own value wins
      }
    }
    CompileOptions compile;
    compile.locked_joints = robot_.locked_joints;
    AUTOMOMA_ASSIGN_OR_RETURN(robot_.model, CompileModel(tree_, compile));
    robot_.end_effector_link = config_.end_effector_link;
    if (robot_.end_effector_link.empty()) {
      robot_.end_effector_link = DeepestLink(robot_.model);
      robot_.warnings.push_back(absl::StrCat(where_, ": no end_effector_link given; using '",
                                             robot_.end_effector_link,
                                             "', the link behind the most movable joints"));
    }
    robot_.end_effector = robot_.model.LinkIndex(robot_.end_effector_link);
    if (robot_.end_effector < 0) {
      return Error("end_effector_link '", robot_.end_effector_link, "' is not a link of the robot");
    }
    return absl::OkStatus();
  }

  // DoF index of a joint named in `what`, with a precise error.
  absl::StatusOr<int> DofOf(const std::string& joint, const std::string& what) const {
    const int d = robot_.model.DofIndex(joint);
    if (d >= 0) return d;
    if (robot_.locked_joints.contains(joint))
      return Error(what, " names locked joint '", joint, "'");
    if (const JointDescription* j = tree_.FindJoint(joint)) {
      return Error(what, " names '", joint, "', which is not a DoF (", j->mimic ? "mimic" : "fixed",
                   " joint)");
    }
    return Error(what, " names '", joint, "', which is not a joint of the robot");
  }

  absl::Status ApplyMap(const std::map<std::string, double>& m, const std::string& what,
                        Eigen::VectorXd& dst) const {
    for (const auto& [joint, value] : m) {
      AUTOMOMA_ASSIGN_OR_RETURN(int d, DofOf(joint, what));
      dst[d] = value;
    }
    return absl::OkStatus();
  }

  void ApplyCspace(const std::vector<double>& values, Eigen::VectorXd& dst) const {
    if (values.empty()) return;
    for (const auto& [i, d] : cspace_dofs_) dst[d] = values[i];
  }

  void ApplyBase(const std::optional<Eigen::Vector3d>& v, Eigen::VectorXd& dst) const {
    if (!v || !robot_.has_virtual_base) return;
    for (int k = 0; k < 3; ++k) dst[robot_.model.DofIndex(robot_.base_dofs[k])] = (*v)[k];
  }

  // Weights, limits and retract pose, by the precedence of robot.h.
  absl::Status ApplyPerDofSettings() {
    const Model& model = robot_.model;
    const int n = model.num_dofs;
    // cuRobo joints that are DoFs (locked or mimic ones are skipped).
    if (cspace_) {
      for (int i = 0; i < static_cast<int>(cspace_->joint_names.size()); ++i) {
        const std::string& joint = cspace_->joint_names[i];
        if (!tree_.FindJoint(joint)) {
          return Error("cuRobo cspace names '", joint, "', which is not a joint of the robot");
        }
        if (const int d = model.DofIndex(joint); d >= 0) cspace_dofs_.emplace_back(i, d);
      }
    }
    robot_.joint_weights = Eigen::VectorXd::Ones(n);
    if (cspace_) ApplyCspace(cspace_->cspace_distance_weight, robot_.joint_weights);
    AUTOMOMA_RETURN_IF_ERROR(
        ApplyMap(config_.joint_weights, "joint_weights", robot_.joint_weights));

    robot_.null_space_weights = Eigen::VectorXd::Ones(n);
    if (cspace_) ApplyCspace(cspace_->null_space_weight, robot_.null_space_weights);

    robot_.velocity_limits = model.velocity_limit;
    AUTOMOMA_RETURN_IF_ERROR(
        ApplyMap(config_.velocity_limits, "velocity_limits", robot_.velocity_limits));

    robot_.acceleration_limits =
        Eigen::VectorXd::Constant(n, config_.default_acceleration_limit.value_or(kInf));
    if (cspace_) ApplyCspace(cspace_->max_acceleration, robot_.acceleration_limits);
    if (config_.virtual_base)
      ApplyBase(config_.virtual_base->acceleration, robot_.acceleration_limits);
    AUTOMOMA_RETURN_IF_ERROR(
        ApplyMap(config_.acceleration_limits, "acceleration_limits", robot_.acceleration_limits));

    robot_.jerk_limits = Eigen::VectorXd::Constant(n, config_.default_jerk_limit.value_or(kInf));
    if (cspace_) ApplyCspace(cspace_->max_jerk, robot_.jerk_limits);
    AUTOMOMA_RETURN_IF_ERROR(ApplyMap(config_.jerk_limits, "jerk_limits", robot_.jerk_limits));

    robot_.retract_config = NeutralConfiguration(model);
    if (cspace_) ApplyCspace(cspace_->retract_config, robot_.retract_config);
    return ApplyMap(config_.retract_config, "retract_config", robot_.retract_config);
  }

  // Positive weights and limits, retract inside the limits; warnings for missing limits.
  absl::Status CheckPerDofSettings() {
    const Model& model = robot_.model;
    for (int d = 0; d < model.num_dofs; ++d) {
      const std::string& dof = model.dof_names[d];
      if (!(robot_.joint_weights[d] > 0) || !std::isfinite(robot_.joint_weights[d])) {
        return Error("joint weight of '", dof, "' must be finite and > 0, is ",
                     robot_.joint_weights[d]);
      }
      for (const auto& [label, v] :
           {std::pair<const char*, const Eigen::VectorXd*>{"velocity", &robot_.velocity_limits},
            {"acceleration", &robot_.acceleration_limits},
            {"jerk", &robot_.jerk_limits}}) {
        if (!((*v)[d] > 0)) return Error(label, " limit of '", dof, "' must be > 0, is ", (*v)[d]);
      }
      const double r = robot_.retract_config[d];
      if (!std::isfinite(r) || r < model.lower[d] - kLimitTolerance ||
          r > model.upper[d] + kLimitTolerance) {
        return Error("retract value ", r, " of '", dof, "' is outside its limits [", model.lower[d],
                     ", ", model.upper[d], "]");
      }
      if (std::isinf(robot_.velocity_limits[d])) {
        robot_.warnings.push_back(absl::StrCat(where_, ": DoF '", dof, "' has no velocity limit"));
      }
      if (std::isinf(robot_.acceleration_limits[d])) {
        robot_.warnings.push_back(
            absl::StrCat(where_, ": DoF '", dof, "' has no acceleration limit"));
      }
    }
    return absl::OkStatus();
  }

  // Self-collision pairs named by the SRDF and the config, links of this robot only.
  absl::Status CollectSelfCollisionIgnore() {
    std::vector<std::pair<std::string, std::string>> ignore = config_.self_collision_ignore;
    if (!config_.srdf.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<DisabledCollision> srdf,
                                ReadSrdfDisabledCollisions(config_.srdf, files()));
      for (const DisabledCollision& d : srdf) {
        ignore.emplace_back(std::min(d.link1, d.link2), std::max(d.link1, d.link2));
      }
    }
    std::sort(ignore.begin(), ignore.end());
    ignore.erase(std::unique(ignore.begin(), ignore.end()), ignore.end());
    const Model& model = robot_.model;
    for (const auto& [a, b] : ignore) {
      if (model.LinkIndex(a) < 0 || model.LinkIndex(b) < 0) {
        robot_.warnings.push_back(absl::StrCat(where_, ": self-collision ignore pair (", a, ", ", b,
                                               ") names '", model.LinkIndex(a) < 0 ? a : b,
                                               "', not a link of the robot; skipped"));
        continue;
      }
      robot_.self_collision_ignore.emplace_back(a, b);
    }
    return absl::OkStatus();
  }

  // R_GT maps T's approach to G's z and T's closing axis to G's y:
  // rows of R_GT are T's (closing × approach, closing, approach).
  void SetGraspTcp() {
    Eigen::Matrix3d R;
    R.row(0) = config_.tcp_closing.cross(config_.tcp_approach).transpose();
    R.row(1) = config_.tcp_closing.transpose();
    R.row(2) = config_.tcp_approach.transpose();
    robot_.X_GraspTcp.linear() = R;
  }

  const RobotConfig& config_;
  const std::string where_;
  RobotDescription robot_;
  KinematicTree tree_;
  std::optional<CuroboCspace> cspace_;
  std::vector<std::pair<int, int>> cspace_dofs_;  // (index in cspace, dof)
};

}  // namespace

bool IsBareUrdf(const std::string& path_or_text) {
  return IsXmlText(path_or_text) ||
         (path_or_text.size() > 5 &&
          path_or_text.compare(path_or_text.size() - 5, 5, ".urdf") == 0);
}

RobotConfig BareUrdfRobotConfig(const std::string& path_or_text) {
  RobotConfig c;
  if (IsXmlText(path_or_text)) {
    c.urdf_text = path_or_text;
    c.source = "<inline URDF>";
  } else {
    c.urdf = path_or_text;
    c.source = path_or_text;
  }
  return c;
}

absl::StatusOr<RobotDescription> AssembleRobot(const RobotConfig& config) {
  return RobotAssembler(config).Assemble();
}

absl::StatusOr<RobotDescription> LoadRobotConfig(const std::string& path,
                                                 const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(RobotConfig config, ReadRobotConfigFile(path, files));
  return AssembleRobot(config);
}

}  // namespace automoma
