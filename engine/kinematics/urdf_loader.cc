#include "engine/kinematics/urdf_loader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/xml_scan_internal.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using internal::XmlAttribute;
using internal::XmlDocument;
using internal::XmlElement;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Number attributes checked (and comma-repaired) per element tag; `count` is
// how many numbers the attribute holds.
struct NumberAttr {
  std::string_view tag;
  std::string_view attr;
  int count;
};
constexpr NumberAttr kNumberAttrs[] = {
    {"origin", "xyz", 3},
    {"origin", "rpy", 3},
    {"axis", "xyz", 3},
    {"box", "size", 3},
    {"mesh", "scale", 3},
    {"cylinder", "radius", 1},
    {"cylinder", "length", 1},
    {"sphere", "radius", 1},
    {"mass", "value", 1},
    {"inertia", "ixx", 1},
    {"inertia", "ixy", 1},
    {"inertia", "ixz", 1},
    {"inertia", "iyy", 1},
    {"inertia", "iyz", 1},
    {"inertia", "izz", 1},
    {"limit", "lower", 1},
    {"limit", "upper", 1},
    {"limit", "effort", 1},
    {"limit", "velocity", 1},
    {"mimic", "multiplier", 1},
    {"mimic", "offset", 1},
    {"dynamics", "damping", 1},
    {"dynamics", "friction", 1},
    {"safety_controller", "soft_lower_limit", 1},
    {"safety_controller", "soft_upper_limit", 1},
    {"safety_controller", "k_position", 1},
    {"safety_controller", "k_velocity", 1},
    {"calibration", "rising", 1},
    {"calibration", "falling", 1},
    {"calibration", "reference_position", 1},
};

int NumberCount(std::string_view tag, std::string_view attr) {
  for (const NumberAttr& n : kNumberAttrs) {
    if (n.tag == tag && n.attr == attr) return n.count;
  }
  return 0;
}

// Parses a whitespace-separated list of doubles; false if a token is not a number.
bool ParseNumbers(absl::string_view text, std::vector<double>& out, std::string& bad_token) {
  out.clear();
  for (absl::string_view token :
       absl::StrSplit(text, absl::ByAnyChar(" \t\r\n"), absl::SkipEmpty())) {
    std::string s(token);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') {
      bad_token = s;
      return false;
    }
    out.push_back(v);
  }
  return true;
}

// Collects urdfdom's console_bridge messages.
class UrdfdomLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      errors.push_back(text);
    else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      warnings.push_back(text);
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

// Attributes urdfdom requires, per element inside a <link>.
struct RequiredAttrs {
  std::string_view tag;
  std::vector<std::string_view> attrs;
};
const std::vector<RequiredAttrs>& LinkRequiredAttrs() {
  static const std::vector<RequiredAttrs> kRequired = {
      {"box", {"size"}},      {"cylinder", {"radius", "length"}},
      {"sphere", {"radius"}}, {"mesh", {"filename"}},
      {"mass", {"value"}},    {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
  };
  return kRequired;
}

class UrdfReader {
 public:
  UrdfReader(std::string source, std::string base_dir, const UrdfLoadOptions& options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(options) {}

  absl::StatusOr<KinematicTree> Load(std::string_view text) {
    absl::StatusOr<XmlDocument> doc = internal::ScanXml(text);
    if (!doc.ok())
      return absl::InvalidArgumentError(absl::StrCat(source_, ": ", doc.status().message()));
    doc_ = *std::move(doc);
    sanitized_.assign(text);
    AUTOMOMA_RETURN_IF_ERROR(CheckStructure());
    AUTOMOMA_RETURN_IF_ERROR(CheckNumbers());
    urdf::ModelInterfaceSharedPtr model;
    UrdfdomLog log;
    {
      // console_bridge's handler is process-global: capture urdfdom's messages
      // for the status/warnings instead of printing them.
      static std::mutex mutex;
      std::lock_guard<std::mutex> lock(mutex);
      console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
      console_bridge::useOutputHandler(&log);
      try {
        model = urdf::parseURDF(sanitized_);
      } catch (const std::exception& e) {
        log.errors.push_back(e.what());
      }
      console_bridge::useOutputHandler(previous);
    }
    if (!model) {
      return absl::InvalidArgumentError(
          absl::StrCat(source_, ": urdfdom rejected the URDF: ",
                       log.errors.empty() ? "no reason given" : absl::StrJoin(log.errors, "; ")));
    }
    for (const std::string& w : log.warnings)
      warnings_.push_back(absl::StrCat(source_, ": urdfdom: ", w));
    return Convert(*model);
  }

 private:
  // ---- Messages -----------------------------------------------------------

  // "joint 'j2' (line 7)" for a top-level element, "<robot> (line 2)" otherwise.
  std::string Describe(int element) const {
    const XmlElement& el = doc_.elements[element];
    const XmlAttribute* name = el.Find("name");
    if (name && (el.tag == "link" || el.tag == "joint")) {
      return absl::StrCat(el.tag, " '", name->value, "' (line ", el.line, ")");
    }
    return absl::StrCat("<", el.tag, "> (line ", el.line, ")");
  }
  // Describe() of the top-level link/joint that holds `element`, then the element.
  std::string DescribeNested(int element) const {
    int top = element;
    while (doc_.elements[top].parent > 0) top = doc_.elements[top].parent;
    if (top == element) return Describe(element);
    return absl::StrCat(Describe(top), ": ", Describe(element));
  }
  absl::Status Invalid(int element, absl::string_view what) const {
    return absl::InvalidArgumentError(
        absl::StrCat(source_, ": ", DescribeNested(element), ": ", what));
  }
  void Warn(int element, absl::string_view what) {
    warnings_.push_back(absl::StrCat(source_, ": ", DescribeNested(element), ": ", what));
  }

  // ---- Structure ----------------------------------------------------------

  int Child(int element, std::string_view tag) const {
    for (int c : doc_.elements[element].children) {
      if (doc_.elements[c].tag == tag) return c;
    }
    return -1;
  }

  // Root element, unique link and joint names, link elements, joints, one
  // tree, mimic references.
  absl::Status CheckStructure() {
    AUTOMOMA_RETURN_IF_ERROR(IndexTopLevel());
    for (int l : link_order_) AUTOMOMA_RETURN_IF_ERROR(CheckLinkElements(l));
    ParentMaps parents;
    for (int j : joint_order_) AUTOMOMA_RETURN_IF_ERROR(CheckJoint(j, parents));
    AUTOMOMA_RETURN_IF_ERROR(CheckOneTree(parents));
    for (int j : joint_order_) AUTOMOMA_RETURN_IF_ERROR(CheckMimic(j));
    return absl::OkStatus();
  }

  // The <robot> root and its named <link>/<joint> children, in file order.
  absl::Status IndexTopLevel() {
    const XmlElement& root = doc_.elements[0];
    if (root.tag != "robot") {
      return absl::InvalidArgumentError(absl::StrCat(source_, ": not a URDF: the root element is <",
                                                     root.tag, "> (line ", root.line,
                                                     "), expected <robot>"));
    }
    for (int c : root.children) {
      const XmlElement& el = doc_.elements[c];
      if (el.tag != "link" && el.tag != "joint") continue;
      const XmlAttribute* name = el.Find("name");
      if (!name || name->value.empty())
        return Invalid(c, absl::StrCat("<", el.tag, "> without a name"));
      auto& index = el.tag == "link" ? link_elements_ : joint_elements_;
      if (auto [it, inserted] = index.emplace(name->value, c); !inserted) {
        return Invalid(c, absl::StrCat("duplicate ", el.tag, " name (first defined at line ",
                                       doc_.elements[it->second].line, ")"));
      }
      (el.tag == "link" ? link_order_ : joint_order_).push_back(c);
    }
    if (link_order_.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source_, ": <robot> (line ", root.line, ") has no <link>"));
    }
    return absl::OkStatus();
  }

  struct ParentMaps {
    std::unordered_map<std::string, int> joint_of;         // child link → joint element
    std::unordered_map<std::string, std::string> link_of;  // child link → parent link
  };

  // Type, parent/child links (one parent joint per link), limits, axis.
  absl::Status CheckJoint(int j, ParentMaps& parents) const {
    const XmlElement& el = doc_.elements[j];
    const XmlAttribute* type = el.Find("type");
    if (!type) return Invalid(j, "joint without a type");
    const std::string& t = type->value;
    if (t == "floating" || t == "planar") {
      return Invalid(j,
                     absl::StrCat(t,
                                  " joints are not supported (use fixed, revolute, continuous or "
                                  "prismatic; robot assembly inserts the planar virtual base)"));
    }
    if (t != "fixed" && t != "revolute" && t != "continuous" && t != "prismatic") {
      return Invalid(j, absl::StrCat("unknown joint type '", t, "'"));
    }
    std::string link_names[2];
    const char* roles[2] = {"parent", "child"};
    for (int r = 0; r < 2; ++r) {
      const int e = Child(j, roles[r]);
      const XmlAttribute* link = e >= 0 ? doc_.elements[e].Find("link") : nullptr;
      if (!link || link->value.empty())
        return Invalid(j, absl::StrCat("no <", roles[r], " link=...>"));
      if (!link_elements_.contains(link->value)) {
        return Invalid(j, absl::StrCat(roles[r], " link '", link->value, "' is not defined"));
      }
      link_names[r] = link->value;
    }
    if (link_names[0] == link_names[1]) {
      return Invalid(j, absl::StrCat("parent and child are the same link '", link_names[0], "'"));
    }
    if (auto [it, inserted] = parents.joint_of.emplace(link_names[1], j); !inserted) {
      return Invalid(j, absl::StrCat("link '", link_names[1], "' is already the child of ",
                                     Describe(it->second), "; a link has one parent joint"));
    }
    parents.link_of[link_names[1]] = link_names[0];

    if (t == "revolute" || t == "prismatic") {
      const int limit = Child(j, "limit");
      if (limit < 0) return Invalid(j, absl::StrCat(t, " joint without <limit>"));
      for (const char* required : {"effort", "velocity"}) {
        if (!doc_.elements[limit].Find(required)) {
          return Invalid(limit, absl::StrCat("<limit> without '", required, "'"));
        }
      }
    }
    if (t != "fixed") {
      if (const int axis = Child(j, "axis"); axis >= 0) {
        if (const XmlAttribute* xyz = doc_.elements[axis].Find("xyz")) {
          std::vector<double> v;
          std::string bad;
          std::string value = xyz->value;
          std::replace(value.begin(), value.end(), ',', ' ');
          if (ParseNumbers(value, v, bad) && v.size() == 3 && std::isfinite(v[0]) &&
              std::isfinite(v[1]) && std::isfinite(v[2]) && v[0] == 0 && v[1] == 0 && v[2] == 0) {
            return Invalid(axis, "zero joint axis");
          }
        }
      }
    }
    return absl::OkStatus();
  }

  // No cycles and exactly one root link; sets root_link_.
  absl::Status CheckOneTree(const ParentMaps& parents) {
    std::vector<int> roots;
    for (int l : link_order_) {
      if (!parents.joint_of.contains(doc_.elements[l].Find("name")->value)) roots.push_back(l);
    }
    // A link is in (or below) a cycle if walking up its parents never reaches
    // a root. Links whose walk reached a root are remembered, so that every
    // link is walked once: a 100,000-link chain is linear, not quadratic.
    std::unordered_map<std::string, bool> reaches_root;  // false: on the current walk
    for (int l : link_order_) {
      std::string link = doc_.elements[l].Find("name")->value;
      std::vector<std::string> walk;
      while (parents.link_of.contains(link)) {
        auto [it, first] = reaches_root.emplace(link, false);
        if (!first && it->second) break;
        if (!first) {
          std::vector<std::string> cycle;
          std::string at = link;
          do {
            cycle.push_back(Describe(parents.joint_of.at(at)));
            at = parents.link_of.at(at);
          } while (at != link);
          return absl::InvalidArgumentError(
              absl::StrCat(source_, ": kinematic cycle through ", absl::StrJoin(cycle, ", ")));
        }
        walk.push_back(link);
        link = parents.link_of.at(link);
      }
      for (const std::string& w : walk) reaches_root[w] = true;
    }
    if (roots.size() != 1) {
      std::vector<std::string> names;
      for (int r : roots) names.push_back(Describe(r));
      return absl::InvalidArgumentError(
          absl::StrCat(source_, ": several root links (links without a parent joint): ",
                       absl::StrJoin(names, ", "), "; a URDF must form one tree"));
    }
    root_link_ = doc_.elements[roots[0]].Find("name")->value;
    return absl::OkStatus();
  }

  // A <mimic> names a defined, non-fixed joint and mimic chains have no cycle.
  absl::Status CheckMimic(int j) {
    const int mimic = Child(j, "mimic");
    if (mimic < 0) return absl::OkStatus();
    const XmlAttribute* target = doc_.elements[mimic].Find("joint");
    if (!target || target->value.empty()) return Invalid(mimic, "<mimic> without 'joint'");
    auto it = joint_elements_.find(target->value);
    if (it == joint_elements_.end()) {
      return Invalid(mimic,
                     absl::StrCat("mimics joint '", target->value, "', which is not defined"));
    }
    if (doc_.elements[j].Find("type")->value == "fixed")
      return Invalid(mimic, "a fixed joint cannot mimic");
    if (doc_.elements[it->second].Find("type")->value == "fixed") {
      return Invalid(mimic, absl::StrCat("mimics fixed joint '", target->value, "'"));
    }
    // Joints whose chain was walked before are known to end: each joint is
    // walked once (a chain of 100,000 mimics is linear, not quadratic).
    std::vector<int> walk = {j};
    std::unordered_set<int> seen = {j};
    for (int at = it->second; at >= 0 && !mimic_chain_ends_.contains(at);) {
      if (!seen.insert(at).second) return Invalid(mimic, "mimic joints form a cycle");
      walk.push_back(at);
      const int m = Child(at, "mimic");
      const XmlAttribute* next = m >= 0 ? doc_.elements[m].Find("joint") : nullptr;
      auto nit = next ? joint_elements_.find(next->value) : joint_elements_.end();
      at = nit == joint_elements_.end() ? -1 : nit->second;
    }
    mimic_chain_ends_.insert(walk.begin(), walk.end());
    return absl::OkStatus();
  }

  // <visual>/<collision> hold one <geometry> with one known shape; <inertial>
  // has <mass>; shapes, mass and inertia have the attributes urdfdom requires.
  absl::Status CheckLinkElements(int link) const {
    for (int c : doc_.elements[link].children) {
      const XmlElement& el = doc_.elements[c];
      if (el.tag == "visual" || el.tag == "collision") {
        const int g = Child(c, "geometry");
        if (g < 0) return Invalid(c, absl::StrCat("<", el.tag, "> without <geometry>"));
        const std::vector<int>& shapes = doc_.elements[g].children;
        if (shapes.size() != 1)
          return Invalid(g, "<geometry> must hold exactly one of box, cylinder, sphere, mesh");
        const std::string& shape = doc_.elements[shapes[0]].tag;
        if (shape != "box" && shape != "cylinder" && shape != "sphere" && shape != "mesh") {
          return Invalid(shapes[0], absl::StrCat("unknown geometry type <", shape, ">"));
        }
      } else if (el.tag == "inertial" && Child(c, "mass") < 0) {
        return Invalid(c, "<inertial> without <mass>");
      }
    }
    return CheckRequiredBelow(link);
  }

  absl::Status CheckRequiredBelow(int element) const {
    const XmlElement& el = doc_.elements[element];
    for (const RequiredAttrs& r : LinkRequiredAttrs()) {
      if (r.tag != el.tag) continue;
      for (std::string_view a : r.attrs) {
        if (!el.Find(a))
          return Invalid(element, absl::StrCat("<", el.tag, "> without '", std::string(a), "'"));
      }
    }
    for (int c : el.children) AUTOMOMA_RETURN_IF_ERROR(CheckRequiredBelow(c));
    return absl::OkStatus();
  }

  // ---- Numbers ------------------------------------------------------------

  absl::Status CheckNumbers() {
    std::vector<double> values;
    std::string bad;
    for (int top : link_order_) AUTOMOMA_RETURN_IF_ERROR(CheckNumbersBelow(top, values, bad));
    for (int top : joint_order_) AUTOMOMA_RETURN_IF_ERROR(CheckNumbersBelow(top, values, bad));
    return absl::OkStatus();
  }

  absl::Status CheckNumbersBelow(int element, std::vector<double>& values, std::string& bad) {
    const XmlElement& el = doc_.elements[element];
    for (const XmlAttribute& a : el.attributes) {
      const int count = NumberCount(el.tag, a.name);
      if (count == 0) continue;
      std::string value = a.value;
      const bool has_comma = value.find(',') != std::string::npos;
      if (has_comma && count > 1) std::replace(value.begin(), value.end(), ',', ' ');
      if (!ParseNumbers(value, values, bad)) {
        return Invalid(element,
                       absl::StrCat(a.name, "=\"", a.value, "\": '", bad, "' is not a number"));
      }
      if (static_cast<int>(values.size()) != count) {
        return Invalid(
            element, absl::StrCat(a.name, "=\"", a.value, "\": expected ", count,
                                  count == 1 ? " number" : " numbers", ", found ", values.size()));
      }
      for (double v : values) {
        if (!std::isfinite(v))
          return Invalid(element, absl::StrCat(a.name, "=\"", a.value, "\": non-finite number"));
      }
      if (has_comma) {
        for (size_t i = a.value_offset; i < a.value_offset + a.value_length; ++i) {
          if (sanitized_[i] == ',') sanitized_[i] = ' ';
        }
        Warn(element,
             absl::StrCat(a.name, "=\"", a.value, "\": commas in a number list read as spaces"));
      }
    }
    if (el.tag == "limit") {
      const XmlAttribute* lo = el.Find("lower");
      const XmlAttribute* hi = el.Find("upper");
      const double lower = lo ? std::strtod(lo->value.c_str(), nullptr) : 0.0;
      const double upper = hi ? std::strtod(hi->value.c_str(), nullptr) : 0.0;
      const XmlAttribute* type = doc_.elements[el.parent].Find("type");
      if (lower > upper && type && type->value != "continuous") {
        return Invalid(element, absl::StrCat("lower limit ", lower, " > upper limit ", upper));
      }
    }
    for (int c : el.children) AUTOMOMA_RETURN_IF_ERROR(CheckNumbersBelow(c, values, bad));
    return absl::OkStatus();
  }

  // ---- Conversion ---------------------------------------------------------

  static Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    X.linear() = q.normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    return X;
  }

  // The <mesh> (or <geometry>) element of every <visual>/<collision> child of a link.
  std::vector<int> GeometryElements(int link, std::string_view tag) const {
    std::vector<int> out;
    for (int c : doc_.elements[link].children) {
      if (doc_.elements[c].tag != tag) continue;
      int at = c;
      if (int g = Child(c, "geometry"); g >= 0) {
        at = g;
        if (int m = Child(g, "mesh"); m >= 0) at = m;
      }
      out.push_back(at);
    }
    return out;
  }

  absl::Status ConvertGeometry(const urdf::Geometry& in, int element, Geometry& out) {
    switch (in.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(in);
        out.kind = Geometry::Kind::kBox;
        out.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        return absl::OkStatus();
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(in);
        out.kind = Geometry::Kind::kCylinder;
        out.radius = c.radius;
        out.length = c.length;
        return absl::OkStatus();
      }
      case urdf::Geometry::SPHERE:
        out.kind = Geometry::Kind::kSphere;
        out.radius = static_cast<const urdf::Sphere&>(in).radius;
        return absl::OkStatus();
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(in);
        out.kind = Geometry::Kind::kMesh;
        out.mesh_uri = m.filename;
        out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        absl::StatusOr<std::string> path = ResolveCached(m.filename);
        absl::Status problem = path.status();
        if (path.ok() && !fs::is_regular_file(*path)) {
          problem = absl::NotFoundError(absl::StrCat("mesh file '", *path, "' does not exist"));
        }
        if (problem.ok()) {
          out.mesh_path = *path;
          return absl::OkStatus();
        }
        const std::string what = absl::StrCat("mesh '", m.filename, "': ", problem.message());
        // A refused mesh is an error under every policy: the policy is for missing files.
        if (options_.missing_mesh == MissingMeshPolicy::kError ||
            problem.code() == absl::StatusCode::kPermissionDenied) {
          return absl::Status(problem.code(),
                              absl::StrCat(source_, ": ", DescribeNested(element), ": ", what));
        }
        if (options_.missing_mesh == MissingMeshPolicy::kWarn) Warn(element, what);
        return absl::OkStatus();
      }
    }
    return Invalid(element, "unknown geometry type");
  }

  // ResolveMeshUri, then the file resolver (options.files) on the result.
  absl::StatusOr<std::string> ResolveCached(const std::string& uri) {
    if (auto it = resolved_.find(uri); it != resolved_.end()) return it->second;
    absl::StatusOr<std::string> path = ResolveMeshUri(uri, base_dir_, options_);
    if (path.ok() && options_.files != nullptr) {
      absl::StatusOr<fs::path> allowed = options_.files->Resolve(*path, "mesh file");
      path = allowed.ok() ? absl::StatusOr<std::string>(allowed->string()) : allowed.status();
    }
    resolved_.emplace(uri, path);
    return path;
  }

  absl::StatusOr<KinematicTree> Convert(const urdf::ModelInterface& model) {
    KinematicTree tree;
    tree.name = model.getName();
    tree.root_link = root_link_;
    for (int l : link_order_) {
      const std::string& name = doc_.elements[l].Find("name")->value;
      urdf::LinkConstSharedPtr link = model.getLink(name);
      if (!link) return Invalid(l, "urdfdom dropped this link");
      LinkDescription out;
      out.name = name;
      for (int pass = 0; pass < 2; ++pass) {
        const bool visual = pass == 0;
        if (visual && !options_.load_visuals) continue;
        const std::vector<int> elements = GeometryElements(l, visual ? "visual" : "collision");
        const size_t n = visual ? link->visual_array.size() : link->collision_array.size();
        for (size_t i = 0; i < n; ++i) {
          const urdf::Geometry* geometry = visual ? link->visual_array[i]->geometry.get()
                                                  : link->collision_array[i]->geometry.get();
          const urdf::Pose& origin =
              visual ? link->visual_array[i]->origin : link->collision_array[i]->origin;
          const int element = elements.size() == n ? elements[i] : l;
          if (!geometry) return Invalid(element, "geometry missing");
          GeometryInstance g;
          g.name = visual ? link->visual_array[i]->name : link->collision_array[i]->name;
          g.X_LG = ToIsometry(origin);
          AUTOMOMA_RETURN_IF_ERROR(ConvertGeometry(*geometry, element, g.geometry));
          (visual ? out.visuals : out.collisions).push_back(std::move(g));
        }
      }
      if (link->inertial) {
        const urdf::Inertial& in = *link->inertial;
        Inertial inertial;
        inertial.X_LI = ToIsometry(in.origin);
        inertial.mass = in.mass;
        inertial.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        out.inertial = inertial;
      }
      tree.links.push_back(std::move(out));
    }
    for (int j : joint_order_) {
      const std::string& name = doc_.elements[j].Find("name")->value;
      urdf::JointConstSharedPtr joint = model.getJoint(name);
      if (!joint) return Invalid(j, "urdfdom dropped this joint");
      JointDescription out;
      out.name = name;
      out.parent_link = joint->parent_link_name;
      out.child_link = joint->child_link_name;
      out.X_PJ = ToIsometry(joint->parent_to_joint_origin_transform);
      switch (joint->type) {
        case urdf::Joint::FIXED:
          out.type = JointType::kFixed;
          break;
        case urdf::Joint::REVOLUTE:
          out.type = JointType::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          out.type = JointType::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          out.type = JointType::kPrismatic;
          break;
        default:
          return Invalid(j, "unsupported joint type");
      }
      if (out.type != JointType::kFixed) {
        const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
        const double norm = axis.norm();
        if (!(norm > 0.0)) return Invalid(j, "zero joint axis");
        if (std::abs(norm - 1.0) > 1e-9) {
          Warn(Child(j, "axis") >= 0 ? Child(j, "axis") : j,
               absl::StrCat("axis of length ", norm, " normalized to unit length"));
        }
        out.axis = axis / norm;
      }
      if (joint->limits && out.type != JointType::kFixed) {
        JointLimits lim;
        lim.lower = joint->limits->lower;
        lim.upper = joint->limits->upper;
        lim.velocity = joint->limits->velocity;
        lim.effort = joint->limits->effort;
        out.limits = lim;
      }
      if (out.type == JointType::kContinuous) {
        JointLimits lim = out.limits.value_or(JointLimits{});
        lim.lower = -kInf;
        lim.upper = kInf;
        out.limits = lim;
      }
      if ((out.type == JointType::kRevolute || out.type == JointType::kPrismatic) && !out.limits) {
        return Invalid(j, "joint without <limit>");
      }
      if (joint->mimic)
        out.mimic = Mimic{joint->mimic->joint_name, joint->mimic->multiplier, joint->mimic->offset};
      tree.joints.push_back(std::move(out));
    }
    tree.warnings = std::move(warnings_);
    return tree;
  }

  std::string source_;
  std::string base_dir_;
  const UrdfLoadOptions& options_;
  XmlDocument doc_;
  std::string sanitized_;
  std::vector<std::string> warnings_;
  std::unordered_map<std::string, int> link_elements_, joint_elements_;
  std::vector<int> link_order_, joint_order_;
  std::unordered_set<int> mimic_chain_ends_;  // joints whose mimic chain has no cycle
  std::string root_link_;
  std::unordered_map<std::string, absl::StatusOr<std::string>> resolved_;
};

// <name> of a package.xml, or "" when unreadable or refused by `files`
// (discovery probes the URDF's ancestors; a refused one is not the package).
std::string PackageXmlName(const fs::path& package_xml, const FileResolver* files) {
  std::error_code ec;
  if (!fs::is_regular_file(package_xml, ec)) return "";
  absl::StatusOr<std::string> text = ReadFile(package_xml, "package.xml", files);
  if (!text.ok()) return "";
  std::string s = *std::move(text);
  for (size_t a; (a = s.find("<!--")) != std::string::npos;) {
    const size_t b = s.find("-->", a);
    s.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  const size_t open = s.find("<name>");
  if (open == std::string::npos) return "";
  const size_t close = s.find("</name>", open);
  if (close == std::string::npos) return "";
  return std::string(absl::StripAsciiWhitespace(s.substr(open + 6, close - open - 6)));
}

}  // namespace

absl::StatusOr<std::string> ResolveMeshUri(std::string_view uri_in, const std::string& base_dir,
                                           const UrdfLoadOptions& options) {
  absl::string_view uri(uri_in.data(), uri_in.size());
  if (uri.empty()) return absl::InvalidArgumentError("empty mesh file name");
  if (absl::ConsumePrefix(&uri, "package://")) {
    const size_t slash = uri.find('/');
    const std::string name(uri.substr(0, slash));
    const std::string rest(slash == absl::string_view::npos ? "" : uri.substr(slash + 1));
    if (name.empty()) return absl::InvalidArgumentError("package:// URI without a package name");
    if (auto it = options.package_roots.find(name); it != options.package_roots.end()) {
      return (fs::path(it->second) / rest).lexically_normal().string();
    }
    std::error_code ec;
    for (const std::string& dir : options.package_search_paths) {
      const fs::path candidate = fs::path(dir) / name;
      if (fs::is_directory(candidate, ec)) return (candidate / rest).lexically_normal().string();
    }
    if (options.discover_packages && !base_dir.empty()) {
      for (fs::path at = fs::absolute(fs::path(base_dir), ec).lexically_normal();;
           at = at.parent_path()) {
        if (PackageXmlName(at / "package.xml", options.files) == name)
          return (at / rest).lexically_normal().string();
        if (PackageXmlName(at / name / "package.xml", options.files) == name) {
          return (at / name / rest).lexically_normal().string();
        }
        if (at == at.parent_path() || at.empty()) break;
      }
    }
    return absl::NotFoundError(
        absl::StrCat("unknown package '", name, "' (not in package_roots or package_search_paths",
                     options.discover_packages && !base_dir.empty()
                         ? absl::StrCat(", and no package.xml with <name>", name, "</name> above '",
                                        base_dir, "'")
                         : std::string(),
                     ")"));
  }
  std::string path(uri);
  if (absl::ConsumePrefix(&uri, "file://"))
    path = std::string(uri);
  else if (absl::StrContains(uri, "://")) {
    return absl::InvalidArgumentError(absl::StrCat("unsupported URI scheme in '", uri, "'"));
  }
  if (path.empty()) return absl::InvalidArgumentError("file:// URI without a path");
  fs::path p(path);
  if (p.is_relative()) {
    if (base_dir.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("relative mesh path '", path, "' but no base folder"));
    }
    std::error_code ec;
    p = fs::absolute(fs::path(base_dir), ec) / p;
  }
  return p.lexically_normal().string();
}

absl::StatusOr<KinematicTree> LoadUrdfFile(const std::string& path,
                                           const UrdfLoadOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved, ResolveFile(options.files, path, "URDF"));
  AUTOMOMA_ASSIGN_OR_RETURN(std::string text, ReadFile(resolved, "URDF"));
  std::error_code ec;
  // Relative meshes resolve against the folder of the file actually read.
  const std::string base_dir = fs::absolute(resolved, ec).parent_path().string();
  return UrdfReader(path, base_dir, options).Load(text);
}

absl::StatusOr<KinematicTree> LoadUrdfString(std::string_view text, const std::string& base_dir,
                                             const UrdfLoadOptions& options) {
  return UrdfReader("<string>", base_dir, options).Load(text);
}

}  // namespace automoma
