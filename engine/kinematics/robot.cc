#include "engine/kinematics/robot.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/srdf.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLimitTolerance = 1e-9;

// ---- YAML helpers (messages: "<source>: 'key' (line N): ...") -------------

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  absl::Status Error(const YAML::Node& node, const std::string& key, std::string_view what) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    return absl::InvalidArgumentError(
        absl::StrCat(source_, ": '", key, "'", line > 0 ? absl::StrCat(" (line ", line, ")") : "", ": ",
                     std::string(what)));
  }

  absl::StatusOr<double> Double(const YAML::Node& node, const std::string& key, bool allow_inf = false) const {
    if (!node.IsScalar()) return Error(node, key, "expected a number");
    double v;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      return Error(node, key, absl::StrCat("'", node.Scalar(), "' is not a number"));
    }
    if (std::isnan(v) || (!allow_inf && !std::isfinite(v))) return Error(node, key, "non-finite number");
    return v;
  }

  absl::StatusOr<std::string> String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Scalar().empty()) return Error(node, key, "expected a non-empty string");
    return node.Scalar();
  }

  absl::StatusOr<bool> Bool(const YAML::Node& node, const std::string& key) const {
    try {
      if (node.IsScalar()) return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
    return Error(node, key, "expected true or false");
  }

  absl::StatusOr<std::vector<double>> Doubles(const YAML::Node& node, const std::string& key, int size = -1) const {
    if (!node.IsSequence()) return Error(node, key, "expected a list of numbers");
    if (size >= 0 && static_cast<int>(node.size()) != size) {
      return Error(node, key, absl::StrCat("expected ", size, " numbers, found ", node.size()));
    }
    std::vector<double> out;
    for (size_t i = 0; i < node.size(); ++i) {
      AUTOMOMA_ASSIGN_OR_RETURN(double v, Double(node[i], key));
      out.push_back(v);
    }
    return out;
  }

  absl::StatusOr<std::map<std::string, double>> DoubleMap(const YAML::Node& node, const std::string& key) const {
    std::map<std::string, double> out;
    if (node.IsNull()) return out;
    if (!node.IsMap()) return Error(node, key, "expected a map of joint name to number");
    for (const auto& kv : node) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string name, String(kv.first, key));
      AUTOMOMA_ASSIGN_OR_RETURN(double v, Double(kv.second, absl::StrCat(key, ".", name)));
      out[name] = v;
    }
    return out;
  }

  absl::StatusOr<std::pair<double, double>> Range(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_ASSIGN_OR_RETURN(std::vector<double> v, Doubles(node, key, 2));
    if (v[0] > v[1]) return Error(node, key, absl::StrCat("lower ", v[0], " > upper ", v[1]));
    return std::make_pair(v[0], v[1]);
  }

  absl::Status CheckKeys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) return Error(map, where, "expected a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!allowed.contains(key)) {
        return Error(kv.first, where.empty() ? key : absl::StrCat(where, ".", key),
                     absl::StrCat("unknown key (expected one of: ", absl::StrJoin(allowed, ", "), ")"));
      }
    }
    return absl::OkStatus();
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string Absolute(const std::string& path, const std::string& base_dir) {
  fs::path p(path);
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

absl::StatusOr<YAML::Node> ParseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": not valid YAML (line ", e.mark.line + 1, "): ", e.msg));
  }
}

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return absl::NotFoundError(absl::StrCat("file '", path, "' not found"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// ---------------------------------------------------------------------------

absl::Status InsertPlanarBase(KinematicTree& tree, const PlanarBaseOptions& o) {
  if (tree.root_link.empty() || !tree.FindLink(tree.root_link)) {
    return absl::InvalidArgumentError("InsertPlanarBase: the tree has no root link");
  }
  for (const std::string* name : {&o.origin_link, &o.x_link, &o.y_link}) {
    if (tree.FindLink(*name)) {
      return absl::InvalidArgumentError(absl::StrCat("InsertPlanarBase: link '", *name, "' already exists"));
    }
  }
  for (const std::string* name : {&o.x_joint, &o.y_joint, &o.yaw_joint}) {
    if (tree.FindJoint(*name)) {
      return absl::InvalidArgumentError(absl::StrCat("InsertPlanarBase: joint '", *name, "' already exists"));
    }
  }
  auto check = [](const std::string& what, double lo, double hi) -> absl::Status {
    if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
      return absl::InvalidArgumentError(absl::StrCat("InsertPlanarBase: invalid ", what, " limits [", lo, ", ", hi, "]"));
    }
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(check("x", o.x_lower, o.x_upper));
  AUTOMOMA_RETURN_IF_ERROR(check("y", o.y_lower, o.y_upper));
  if (o.yaw_limits) AUTOMOMA_RETURN_IF_ERROR(check("yaw", o.yaw_limits->first, o.yaw_limits->second));
  if (!o.velocity.allFinite() || (o.velocity.array() < 0).any()) {
    return absl::InvalidArgumentError("InsertPlanarBase: velocity limits must be finite and >= 0");
  }

  auto make_joint = [](const std::string& name, JointType type, const std::string& parent, const std::string& child,
                       const Eigen::Vector3d& axis, double lo, double hi, double velocity) {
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
      make_joint(o.x_joint, JointType::kPrismatic, o.origin_link, o.x_link, Eigen::Vector3d::UnitX(), o.x_lower,
                 o.x_upper, o.velocity[0]),
      make_joint(o.y_joint, JointType::kPrismatic, o.x_link, o.y_link, Eigen::Vector3d::UnitY(), o.y_lower, o.y_upper,
                 o.velocity[1]),
      o.yaw_limits ? make_joint(o.yaw_joint, JointType::kRevolute, o.y_link, tree.root_link, Eigen::Vector3d::UnitZ(),
                                o.yaw_limits->first, o.yaw_limits->second, o.velocity[2])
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

absl::Status AttachTree(KinematicTree& parent, const KinematicTree& child, const std::string& parent_link,
                        const Eigen::Isometry3d& X_PC, const std::string& joint_name) {
  if (!parent.FindLink(parent_link)) {
    return absl::InvalidArgumentError(
        absl::StrCat("AttachTree: parent link '", parent_link, "' is not a link of '", parent.name, "'"));
  }
  if (child.root_link.empty() || !child.FindLink(child.root_link)) {
    return absl::InvalidArgumentError(absl::StrCat("AttachTree: tree '", child.name, "' has no root link"));
  }
  if (!X_PC.matrix().allFinite()) return absl::InvalidArgumentError("AttachTree: non-finite mount transform");
  std::vector<std::string> clashes;
  for (const LinkDescription& l : child.links) {
    if (parent.FindLink(l.name)) clashes.push_back(absl::StrCat("link '", l.name, "'"));
  }
  for (const JointDescription& j : child.joints) {
    if (parent.FindJoint(j.name) || j.name == joint_name) clashes.push_back(absl::StrCat("joint '", j.name, "'"));
  }
  if (parent.FindJoint(joint_name)) clashes.push_back(absl::StrCat("joint '", joint_name, "'"));
  if (!clashes.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("AttachTree: names in both '", parent.name, "' and '", child.name,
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

absl::StatusOr<CuroboCspace> ReadCuroboCspace(const std::string& path) {
  AUTOMOMA_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYaml(text, path));
  YamlReader yaml(path);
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
    return yaml.Error(names ? names : cspace, "cspace.joint_names", "expected a non-empty list of joint names");
  }
  for (size_t i = 0; i < names.size(); ++i) {
    AUTOMOMA_ASSIGN_OR_RETURN(std::string n, yaml.String(names[i], "cspace.joint_names"));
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
  AUTOMOMA_RETURN_IF_ERROR(list(cspace["retract_config"] ? "retract_config" : "default_joint_position",
                                out.retract_config, false));
  AUTOMOMA_RETURN_IF_ERROR(list("null_space_weight", out.null_space_weight, false));
  AUTOMOMA_RETURN_IF_ERROR(list("cspace_distance_weight", out.cspace_distance_weight, false));
  AUTOMOMA_RETURN_IF_ERROR(list("max_acceleration", out.max_acceleration, true));
  AUTOMOMA_RETURN_IF_ERROR(list("max_jerk", out.max_jerk, true));
  if (kinematics.IsMap() && kinematics["lock_joints"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(out.lock_joints, yaml.DoubleMap(kinematics["lock_joints"], "kinematics.lock_joints"));
  }
  return out;
}

absl::StatusOr<RobotConfig> ParseRobotConfig(const std::string& yaml_text, const std::string& base_dir,
                                             const std::string& source) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYaml(yaml_text, source));
  YamlReader yaml(source);
  AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(
      root, "",
      {"name", "urdf", "base_urdf", "arm_urdf", "mount", "package_roots", "missing_meshes", "base_link",
       "end_effector_link", "virtual_base", "locked_joints", "joint_weights", "velocity_limits", "acceleration_limits",
       "default_acceleration_limit", "jerk_limits", "default_jerk_limit", "retract_config", "curobo", "srdf",
       "self_collision_ignore", "home_pose_contacts", "tcp_axes"}));
  RobotConfig c;
  c.source = source;
  auto string_key = [&](const char* key, std::string& dst, bool is_path) -> absl::Status {
    if (!root[key]) return absl::OkStatus();
    AUTOMOMA_ASSIGN_OR_RETURN(dst, yaml.String(root[key], key));
    if (is_path) dst = Absolute(dst, base_dir);
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(string_key("name", c.name, false));
  AUTOMOMA_RETURN_IF_ERROR(string_key("urdf", c.urdf, true));
  AUTOMOMA_RETURN_IF_ERROR(string_key("base_urdf", c.base_urdf, true));
  AUTOMOMA_RETURN_IF_ERROR(string_key("arm_urdf", c.arm_urdf, true));
  AUTOMOMA_RETURN_IF_ERROR(string_key("base_link", c.base_link, false));
  AUTOMOMA_RETURN_IF_ERROR(string_key("end_effector_link", c.end_effector_link, false));
  if (c.end_effector_link.empty()) return yaml.Error(root, "end_effector_link", "required");
  if (c.urdf.empty() == (c.base_urdf.empty() && c.arm_urdf.empty())) {
    return yaml.Error(root, "urdf", "give either 'urdf' or both 'base_urdf' and 'arm_urdf'");
  }
  if (c.urdf.empty() && (c.base_urdf.empty() || c.arm_urdf.empty())) {
    return yaml.Error(root, c.base_urdf.empty() ? "base_urdf" : "arm_urdf", "required with the other one");
  }
  if (const YAML::Node m = root["mount"]) {
    AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(m, "mount", {"parent_link", "xyz", "rpy", "joint"}));
    MountConfig mount;
    if (!m["parent_link"]) return yaml.Error(m, "mount.parent_link", "required");
    AUTOMOMA_ASSIGN_OR_RETURN(mount.parent_link, yaml.String(m["parent_link"], "mount.parent_link"));
    if (m["joint"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(mount.joint_name, yaml.String(m["joint"], "mount.joint"));
    }
    if (m["xyz"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::vector<double> xyz, yaml.Doubles(m["xyz"], "mount.xyz", 3));
      mount.X_PA.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
    if (m["rpy"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::vector<double> rpy, yaml.Doubles(m["rpy"], "mount.rpy", 3));
      mount.X_PA.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
    }
    c.mount = mount;
  }
  if (!c.urdf.empty() && c.mount) return yaml.Error(root["mount"], "mount", "only with base_urdf and arm_urdf");
  if (c.urdf.empty() && !c.mount) return yaml.Error(root, "mount", "required with base_urdf and arm_urdf");
  if (const YAML::Node p = root["package_roots"]) {
    if (!p.IsMap()) return yaml.Error(p, "package_roots", "expected a map of package name to folder");
    for (const auto& kv : p) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string name, yaml.String(kv.first, "package_roots"));
      AUTOMOMA_ASSIGN_OR_RETURN(std::string dir, yaml.String(kv.second, absl::StrCat("package_roots.", name)));
      c.urdf_options.package_roots[name] = Absolute(dir, base_dir);
    }
  }
  if (const YAML::Node m = root["missing_meshes"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(std::string v, yaml.String(m, "missing_meshes"));
    if (v == "error") c.urdf_options.missing_mesh = MissingMeshPolicy::kError;
    else if (v == "warn") c.urdf_options.missing_mesh = MissingMeshPolicy::kWarn;
    else if (v == "ignore") c.urdf_options.missing_mesh = MissingMeshPolicy::kIgnore;
    else return yaml.Error(m, "missing_meshes", "expected error, warn or ignore");
  }
  if (const YAML::Node vb = root["virtual_base"]) {
    AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(vb, "virtual_base", {"x", "y", "yaw", "velocity", "acceleration"}));
    VirtualBaseConfig v;
    if (vb["x"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(auto r, yaml.Range(vb["x"], "virtual_base.x"));
      std::tie(v.joints.x_lower, v.joints.x_upper) = r;
    }
    if (vb["y"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(auto r, yaml.Range(vb["y"], "virtual_base.y"));
      std::tie(v.joints.y_lower, v.joints.y_upper) = r;
    }
    if (const YAML::Node yaw = vb["yaw"]) {
      if (!(yaw.IsScalar() && yaw.Scalar() == "continuous")) {
        AUTOMOMA_ASSIGN_OR_RETURN(v.joints.yaw_limits, yaml.Range(yaw, "virtual_base.yaw"));
      }
    }
    if (vb["velocity"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::vector<double> vel, yaml.Doubles(vb["velocity"], "virtual_base.velocity", 3));
      v.joints.velocity = Eigen::Vector3d(vel[0], vel[1], vel[2]);
      if ((v.joints.velocity.array() <= 0).any()) return yaml.Error(vb["velocity"], "virtual_base.velocity", "must be > 0");
    }
    if (vb["acceleration"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::vector<double> acc,
                                yaml.Doubles(vb["acceleration"], "virtual_base.acceleration", 3));
      v.acceleration = Eigen::Vector3d(acc[0], acc[1], acc[2]);
      if ((v.acceleration->array() <= 0).any()) {
        return yaml.Error(vb["acceleration"], "virtual_base.acceleration", "must be > 0");
      }
    }
    c.virtual_base = v;
  }
  auto map_key = [&](const char* key, std::map<std::string, double>& dst) -> absl::Status {
    if (!root[key]) return absl::OkStatus();
    AUTOMOMA_ASSIGN_OR_RETURN(dst, yaml.DoubleMap(root[key], key));
    return absl::OkStatus();
  };
  AUTOMOMA_RETURN_IF_ERROR(map_key("locked_joints", c.locked_joints));
  AUTOMOMA_RETURN_IF_ERROR(map_key("joint_weights", c.joint_weights));
  AUTOMOMA_RETURN_IF_ERROR(map_key("velocity_limits", c.velocity_limits));
  AUTOMOMA_RETURN_IF_ERROR(map_key("acceleration_limits", c.acceleration_limits));
  AUTOMOMA_RETURN_IF_ERROR(map_key("jerk_limits", c.jerk_limits));
  AUTOMOMA_RETURN_IF_ERROR(map_key("retract_config", c.retract_config));
  for (const char* key : {"joint_weights", "velocity_limits", "acceleration_limits", "jerk_limits"}) {
    const std::map<std::string, double>& m = key == std::string("joint_weights")         ? c.joint_weights
                                             : key == std::string("velocity_limits")     ? c.velocity_limits
                                             : key == std::string("acceleration_limits") ? c.acceleration_limits
                                                                                         : c.jerk_limits;
    for (const auto& [joint, value] : m) {
      if (!(value > 0)) return yaml.Error(root[key][joint], absl::StrCat(key, ".", joint), "must be > 0");
    }
  }
  for (const char* key : {"default_acceleration_limit", "default_jerk_limit"}) {
    if (!root[key]) continue;
    AUTOMOMA_ASSIGN_OR_RETURN(double v, yaml.Double(root[key], key));
    if (!(v > 0)) return yaml.Error(root[key], key, "must be > 0");
    (key == std::string("default_acceleration_limit") ? c.default_acceleration_limit : c.default_jerk_limit) = v;
  }
  AUTOMOMA_RETURN_IF_ERROR(string_key("srdf", c.srdf, true));
  if (const YAML::Node ig = root["self_collision_ignore"]) {
    // cuRobo's {link: [links]} or a list of [a, b] pairs.
    auto pair = [&](const std::string& a, const std::string& b) {
      if (a != b) c.self_collision_ignore.emplace_back(std::min(a, b), std::max(a, b));
    };
    if (ig.IsMap()) {
      for (const auto& kv : ig) {
        const std::string a = kv.first.as<std::string>();
        const std::string key = absl::StrCat("self_collision_ignore.", a);
        if (!kv.second.IsSequence()) return yaml.Error(kv.second, key, "expected a list of link names");
        for (const YAML::Node& b : kv.second) {
          AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, yaml.String(b, key));
          pair(a, name);
        }
      }
    } else if (ig.IsSequence()) {
      for (const YAML::Node& p : ig) {
        if (!p.IsSequence() || p.size() != 2) {
          return yaml.Error(p, "self_collision_ignore", "expected a pair [link_a, link_b]");
        }
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string a, yaml.String(p[0], "self_collision_ignore"));
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string b, yaml.String(p[1], "self_collision_ignore"));
        pair(a, b);
      }
    } else {
      return yaml.Error(ig, "self_collision_ignore", "expected {link: [links]} or a list of [link_a, link_b] pairs");
    }
  }
  if (const YAML::Node ax = root["tcp_axes"]) {
    AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(ax, "tcp_axes", {"approach", "closing"}));
    auto axis = [&](const char* key, Eigen::Vector3d& out) -> absl::Status {
      if (!ax[key]) return absl::OkStatus();
      const std::string where = absl::StrCat("tcp_axes.", key);
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string v, yaml.String(ax[key], where));
      const bool negative = !v.empty() && v[0] == '-';
      const std::string name = negative ? v.substr(1) : v;
      if (name != "x" && name != "y" && name != "z") return yaml.Error(ax[key], where, "expected x, y, z, -x, -y or -z");
      out = Eigen::Vector3d::Unit(name[0] - 'x') * (negative ? -1.0 : 1.0);
      return absl::OkStatus();
    };
    AUTOMOMA_RETURN_IF_ERROR(axis("approach", c.tcp_approach));
    AUTOMOMA_RETURN_IF_ERROR(axis("closing", c.tcp_closing));
    if (std::abs(c.tcp_approach.dot(c.tcp_closing)) > 0.5) {
      return yaml.Error(ax, "tcp_axes", "approach and closing must be perpendicular axes");
    }
  }
  if (const YAML::Node h = root["home_pose_contacts"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string v, yaml.String(h, "home_pose_contacts"));
    if (v == "excuse") c.excuse_home_pose_contacts = true;
    else if (v == "check") c.excuse_home_pose_contacts = false;
    else return yaml.Error(h, "home_pose_contacts", "expected excuse or check");
  }
  if (const YAML::Node cu = root["curobo"]) {
    AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(cu, "curobo", {"file", "lock_joints"}));
    if (!cu["file"]) return yaml.Error(cu, "curobo.file", "required");
    AUTOMOMA_ASSIGN_OR_RETURN(c.curobo_yaml, yaml.String(cu["file"], "curobo.file"));
    c.curobo_yaml = Absolute(c.curobo_yaml, base_dir);
    if (cu["lock_joints"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(c.curobo_lock_joints, yaml.Bool(cu["lock_joints"], "curobo.lock_joints"));
    }
  }
  return c;
}

absl::StatusOr<RobotConfig> ReadRobotConfigFile(const std::string& path) {
  AUTOMOMA_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  std::error_code ec;
  return ParseRobotConfig(text, fs::absolute(fs::path(path), ec).parent_path().string(), path);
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

}  // namespace

bool IsBareUrdf(const std::string& path_or_text) {
  return IsXmlText(path_or_text) ||
         (path_or_text.size() > 5 && path_or_text.compare(path_or_text.size() - 5, 5, ".urdf") == 0);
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
  const std::string where = config.source.empty() ? "AssembleRobot" : config.source;
  auto error = [&](auto&&... parts) { return absl::InvalidArgumentError(absl::StrCat(where, ": ", parts...)); };

  RobotDescription robot;
  KinematicTree tree;
  if (!config.urdf.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(tree, LoadUrdfFile(config.urdf, config.urdf_options));
  } else if (!config.urdf_text.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(tree, LoadUrdfString(config.urdf_text, "", config.urdf_options));
  } else {
    if (config.base_urdf.empty() || config.arm_urdf.empty() || !config.mount) {
      return error("give either urdf, or base_urdf + arm_urdf + mount");
    }
    AUTOMOMA_ASSIGN_OR_RETURN(tree, LoadUrdfFile(config.base_urdf, config.urdf_options));
    AUTOMOMA_ASSIGN_OR_RETURN(KinematicTree arm, LoadUrdfFile(config.arm_urdf, config.urdf_options));
    const std::string base_name = tree.name;
    AUTOMOMA_RETURN_IF_ERROR(AttachTree(tree, arm, config.mount->parent_link, config.mount->X_PA, config.mount->joint_name));
    tree.name = absl::StrCat(base_name, "+", arm.name);
  }
  if (!config.name.empty()) tree.name = config.name;
  robot.name = tree.name;
  if (!config.base_link.empty() && config.base_link != tree.root_link) {
    return error("base_link '", config.base_link, "' is not the root link of the robot ('", tree.root_link, "')");
  }
  robot.base_link = tree.root_link;
  if (config.virtual_base) {
    AUTOMOMA_RETURN_IF_ERROR(InsertPlanarBase(tree, config.virtual_base->joints));
    robot.has_virtual_base = true;
    robot.base_dofs = {config.virtual_base->joints.x_joint, config.virtual_base->joints.y_joint,
                       config.virtual_base->joints.yaw_joint};
  }

  std::optional<CuroboCspace> cspace;
  if (!config.curobo_yaml.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(cspace, ReadCuroboCspace(config.curobo_yaml));
  }

  robot.locked_joints = config.locked_joints;
  if (cspace && config.curobo_lock_joints) {
    for (const auto& [joint, value] : cspace->lock_joints) {
      if (!tree.FindJoint(joint)) {
        return error("cuRobo lock_joints names '", joint, "', which is not a joint of the robot");
      }
      robot.locked_joints.emplace(joint, value);  // the config's own value wins
    }
  }
  CompileOptions compile;
  compile.locked_joints = robot.locked_joints;
  AUTOMOMA_ASSIGN_OR_RETURN(robot.model, CompileModel(tree, compile));
  const Model& model = robot.model;
  const int n = model.num_dofs;

  robot.end_effector_link = config.end_effector_link;
  if (robot.end_effector_link.empty()) {
    robot.end_effector_link = DeepestLink(model);
    robot.warnings.push_back(absl::StrCat(where, ": no end_effector_link given; using '", robot.end_effector_link,
                                          "', the link behind the most movable joints"));
  }
  robot.end_effector = model.LinkIndex(robot.end_effector_link);
  if (robot.end_effector < 0) return error("end_effector_link '", robot.end_effector_link, "' is not a link of the robot");

  // DoF index of a joint named in `what`, with a precise error.
  auto dof_of = [&](const std::string& joint, const std::string& what) -> absl::StatusOr<int> {
    const int d = model.DofIndex(joint);
    if (d >= 0) return d;
    if (robot.locked_joints.contains(joint)) return error(what, " names locked joint '", joint, "'");
    if (const JointDescription* j = tree.FindJoint(joint)) {
      return error(what, " names '", joint, "', which is not a DoF (", j->mimic ? "mimic" : "fixed", " joint)");
    }
    return error(what, " names '", joint, "', which is not a joint of the robot");
  };
  // cuRobo joints that are DoFs (locked or mimic ones are skipped).
  std::vector<std::pair<int, int>> cspace_dofs;  // (index in cspace, dof)
  if (cspace) {
    for (int i = 0; i < static_cast<int>(cspace->joint_names.size()); ++i) {
      const std::string& joint = cspace->joint_names[i];
      if (!tree.FindJoint(joint)) return error("cuRobo cspace names '", joint, "', which is not a joint of the robot");
      if (const int d = model.DofIndex(joint); d >= 0) cspace_dofs.emplace_back(i, d);
    }
  }
  auto apply_map = [&](const std::map<std::string, double>& m, const std::string& what,
                       Eigen::VectorXd& dst) -> absl::Status {
    for (const auto& [joint, value] : m) {
      AUTOMOMA_ASSIGN_OR_RETURN(int d, dof_of(joint, what));
      dst[d] = value;
    }
    return absl::OkStatus();
  };
  auto apply_cspace = [&](const std::vector<double>& values, Eigen::VectorXd& dst) {
    if (values.empty()) return;
    for (const auto& [i, d] : cspace_dofs) dst[d] = values[i];
  };
  auto apply_base = [&](const std::optional<Eigen::Vector3d>& v, Eigen::VectorXd& dst) {
    if (!v || !robot.has_virtual_base) return;
    for (int k = 0; k < 3; ++k) dst[model.DofIndex(robot.base_dofs[k])] = (*v)[k];
  };

  robot.joint_weights = Eigen::VectorXd::Ones(n);
  if (cspace) apply_cspace(cspace->cspace_distance_weight, robot.joint_weights);
  AUTOMOMA_RETURN_IF_ERROR(apply_map(config.joint_weights, "joint_weights", robot.joint_weights));

  robot.null_space_weights = Eigen::VectorXd::Ones(n);
  if (cspace) apply_cspace(cspace->null_space_weight, robot.null_space_weights);

  robot.velocity_limits = model.velocity_limit;
  AUTOMOMA_RETURN_IF_ERROR(apply_map(config.velocity_limits, "velocity_limits", robot.velocity_limits));

  robot.acceleration_limits = Eigen::VectorXd::Constant(n, config.default_acceleration_limit.value_or(kInf));
  if (cspace) apply_cspace(cspace->max_acceleration, robot.acceleration_limits);
  if (config.virtual_base) apply_base(config.virtual_base->acceleration, robot.acceleration_limits);
  AUTOMOMA_RETURN_IF_ERROR(apply_map(config.acceleration_limits, "acceleration_limits", robot.acceleration_limits));

  robot.jerk_limits = Eigen::VectorXd::Constant(n, config.default_jerk_limit.value_or(kInf));
  if (cspace) apply_cspace(cspace->max_jerk, robot.jerk_limits);
  AUTOMOMA_RETURN_IF_ERROR(apply_map(config.jerk_limits, "jerk_limits", robot.jerk_limits));

  robot.retract_config = NeutralConfiguration(model);
  if (cspace) apply_cspace(cspace->retract_config, robot.retract_config);
  AUTOMOMA_RETURN_IF_ERROR(apply_map(config.retract_config, "retract_config", robot.retract_config));

  for (int d = 0; d < n; ++d) {
    const std::string& dof = model.dof_names[d];
    if (!(robot.joint_weights[d] > 0) || !std::isfinite(robot.joint_weights[d])) {
      return error("joint weight of '", dof, "' must be finite and > 0, is ", robot.joint_weights[d]);
    }
    for (const auto& [label, v] : {std::pair<const char*, const Eigen::VectorXd*>{"velocity", &robot.velocity_limits},
                                   {"acceleration", &robot.acceleration_limits},
                                   {"jerk", &robot.jerk_limits}}) {
      if (!((*v)[d] > 0)) return error(label, " limit of '", dof, "' must be > 0, is ", (*v)[d]);
    }
    const double r = robot.retract_config[d];
    if (!std::isfinite(r) || r < model.lower[d] - kLimitTolerance || r > model.upper[d] + kLimitTolerance) {
      return error("retract value ", r, " of '", dof, "' is outside its limits [", model.lower[d], ", ",
                   model.upper[d], "]");
    }
    if (std::isinf(robot.velocity_limits[d])) {
      robot.warnings.push_back(absl::StrCat(where, ": DoF '", dof, "' has no velocity limit"));
    }
    if (std::isinf(robot.acceleration_limits[d])) {
      robot.warnings.push_back(absl::StrCat(where, ": DoF '", dof, "' has no acceleration limit"));
    }
  }
  // Self-collision pairs named by the SRDF and the config, links of this robot only.
  std::vector<std::pair<std::string, std::string>> ignore = config.self_collision_ignore;
  if (!config.srdf.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<DisabledCollision> srdf, ReadSrdfDisabledCollisions(config.srdf));
    for (const DisabledCollision& d : srdf) ignore.emplace_back(std::min(d.link1, d.link2), std::max(d.link1, d.link2));
  }
  std::sort(ignore.begin(), ignore.end());
  ignore.erase(std::unique(ignore.begin(), ignore.end()), ignore.end());
  for (const auto& [a, b] : ignore) {
    if (model.LinkIndex(a) < 0 || model.LinkIndex(b) < 0) {
      robot.warnings.push_back(absl::StrCat(where, ": self-collision ignore pair (", a, ", ", b, ") names '",
                                            model.LinkIndex(a) < 0 ? a : b, "', not a link of the robot; skipped"));
      continue;
    }
    robot.self_collision_ignore.emplace_back(a, b);
  }
  robot.excuse_home_pose_contacts = config.excuse_home_pose_contacts;
  {
    // R_GT maps T's approach to G's z and T's closing axis to G's y:
    // rows of R_GT are T's (closing × approach, closing, approach).
    Eigen::Matrix3d R;
    R.row(0) = config.tcp_closing.cross(config.tcp_approach).transpose();
    R.row(1) = config.tcp_closing.transpose();
    R.row(2) = config.tcp_approach.transpose();
    robot.X_GraspTcp.linear() = R;
  }
  robot.warnings.insert(robot.warnings.begin(), tree.warnings.begin(), tree.warnings.end());
  robot.tree = std::move(tree);
  return robot;
}

absl::StatusOr<RobotDescription> LoadRobotConfig(const std::string& path) {
  AUTOMOMA_ASSIGN_OR_RETURN(RobotConfig config, ReadRobotConfigFile(path));
  return AssembleRobot(config);
}

}  // namespace automoma
