#include "engine/scene/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/model.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

fs::path Resolve(const std::string& base_dir, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : (fs::path(base_dir) / p).lexically_normal();
}

// Local AABB of a geometry in its frame G.
absl::StatusOr<Eigen::AlignedBox3d> LocalBounds(const Geometry& g) {
  switch (g.kind) {
    case Geometry::Kind::kBox:
      return Eigen::AlignedBox3d(-g.box_size / 2, g.box_size / 2);
    case Geometry::Kind::kSphere:
      return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-g.radius),
                                 Eigen::Vector3d::Constant(g.radius));
    case Geometry::Kind::kCylinder: {
      const Eigen::Vector3d half(g.radius, g.radius, g.length / 2);
      return Eigen::AlignedBox3d(-half, half);
    }
    case Geometry::Kind::kMesh: {
      AUTOMOMA_ASSIGN_OR_RETURN(const geometry::TriangleMesh mesh,
                                geometry::LoadMesh(g.mesh_path, g.mesh_scale));
      return geometry::BoundingBox(mesh);
    }
  }
  return absl::InternalError("unknown geometry kind");
}

Eigen::AlignedBox3d Transformed(const Eigen::AlignedBox3d& box, const Eigen::Isometry3d& X) {
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c)
    out.extend(X * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

// Collision geometries of an object element's links, posed in W.
absl::Status AppendObjectShapes(const SceneElement& e, std::vector<SceneShape>& out) {
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(e.object->tree));
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (int i = 0; i < model.num_dofs; ++i) {
    if (auto it = e.joint_values.find(model.dof_names[i]); it != e.joint_values.end())
      q[i] = it->second;
  }
  Data data(model);
  ForwardKinematics(model, data, q, e.X_WE);
  for (const auto& link : e.object->tree.links) {
    const int index = model.LinkIndex(link.name);
    for (const auto& c : link.collisions) {
      out.push_back(SceneShape{e.name, link.name, c.geometry, data.X_WL[index] * c.X_LG});
    }
  }
  return absl::OkStatus();
}

}  // namespace

const SceneElement* SceneDescription::FindElement(const std::string& element_name) const {
  for (const auto& e : elements) {
    if (e.name == element_name) return &e;
  }
  return nullptr;
}

namespace {

// ParseScene: the elements one by one (common keys, then the type's own),
// then the bounds. Element keys read "elements.<name>.<key>".
class SceneParser {
 public:
  SceneParser(const std::string& base_dir, const std::string& origin,
              const UrdfLoadOptions& options)
      : yaml_(origin), base_dir_(base_dir), options_(options) {}

  absl::StatusOr<SceneDescription> Parse(const YAML::Node& root) {
    if (!root.IsMap()) return yaml_.Error(root, "", "expected a mapping");
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(root, "", {"name", "bounds", "elements"}));
    SceneDescription scene;
    scene.name = fs::path(yaml_.source()).stem().string();
    if (root["name"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(scene.name, yaml_.String(root["name"], "name"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node elements, yaml_.Required(root, "", "elements"));
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckSequence(elements, "elements"));
    std::set<std::string> names;
    for (const auto& node : elements) {
      AUTOMOMA_ASSIGN_OR_RETURN(SceneElement e, Element(node, scene.elements.size(), names));
      scene.elements.push_back(std::move(e));
    }
    AUTOMOMA_RETURN_IF_ERROR(Bounds(root, scene));
    return scene;
  }

 private:
  // "elements.<name>", or "elements.<name>.<key>".
  static std::string Key(const std::string& element, std::string_view key) {
    const std::string prefix = absl::StrCat("elements.", element);
    return key.empty() ? prefix : YamlReader::Join(prefix, key);
  }

  // Name, keys, type, pose, tags; then the type's own keys.
  absl::StatusOr<SceneElement> Element(const YAML::Node& node, size_t index,
                                       std::set<std::string>& names) const {
    if (!node.IsMap()) return yaml_.Error(node, "elements", "an element must be a mapping");
    SceneElement e;
    e.name = absl::StrCat("element_", index);
    if (node["name"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(e.name, yaml_.String(node["name"], "elements.name"));
    }
    AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckKeys(node, Key(e.name, ""),
                                             {"name", "type", "size", "radius", "length", "file",
                                              "config", "scale", "xyz", "rpy", "joints", "tags"}));
    if (!names.insert(e.name).second) {
      return yaml_.Error(node, Key(e.name, ""),
                         absl::StrCat("duplicate element name '", e.name, "'"));
    }
    static const std::map<std::string, SceneElement::Type> kTypes = {
        {"box", SceneElement::Type::kBox},       {"cylinder", SceneElement::Type::kCylinder},
        {"sphere", SceneElement::Type::kSphere}, {"mesh", SceneElement::Type::kMesh},
        {"object", SceneElement::Type::kObject}, {"octomap", SceneElement::Type::kOctomap}};
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node type_node,
                              yaml_.Required(node, Key(e.name, ""), "type"));
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string type_name,
                              yaml_.String(type_node, Key(e.name, "type")));
    const auto type = kTypes.find(type_name);
    if (type == kTypes.end()) {
      return yaml_.Error(type_node, Key(e.name, "type"),
                         absl::StrCat("unknown type '", type_name,
                                      "' (box, cylinder, sphere, mesh, object, octomap)"));
    }
    e.type = type->second;
    AUTOMOMA_ASSIGN_OR_RETURN(e.X_WE, yaml_.XyzRpyPose(node, Key(e.name, "")));
    if (const YAML::Node tags = node["tags"]) {
      AUTOMOMA_RETURN_IF_ERROR(yaml_.CheckSequence(tags, Key(e.name, "tags")));
      for (const auto& t : tags) {
        AUTOMOMA_ASSIGN_OR_RETURN(std::string tag, yaml_.String(t, Key(e.name, "tags")));
        e.tags.push_back(std::move(tag));
      }
    }
    switch (e.type) {
      case SceneElement::Type::kBox:
      case SceneElement::Type::kCylinder:
      case SceneElement::Type::kSphere:
        AUTOMOMA_RETURN_IF_ERROR(Primitive(node, type_name, e));
        break;
      case SceneElement::Type::kMesh:
        AUTOMOMA_RETURN_IF_ERROR(Mesh(node, type_name, e));
        break;
      case SceneElement::Type::kObject:
        AUTOMOMA_RETURN_IF_ERROR(Object(node, type_name, e));
        break;
      case SceneElement::Type::kOctomap:
        AUTOMOMA_RETURN_IF_ERROR(Octomap(node, type_name, e));
        break;
    }
    return e;
  }

  absl::StatusOr<YAML::Node> Need(const YAML::Node& node, const std::string& type,
                                  const SceneElement& e, const char* key) const {
    if (!node[key])
      return yaml_.Error(node, Key(e.name, ""), absl::StrCat("type ", type, " needs '", key, "'"));
    return node[key];
  }

  absl::StatusOr<double> Positive(const YAML::Node& node, const std::string& key) const {
    AUTOMOMA_ASSIGN_OR_RETURN(const double v, yaml_.Double(node, key));
    if (v <= 0) return yaml_.Error(node, key, absl::StrCat("must be > 0, got ", v));
    return v;
  }

  absl::Status Primitive(const YAML::Node& node, const std::string& type, SceneElement& e) const {
    if (e.type == SceneElement::Type::kBox) {
      e.geometry.kind = Geometry::Kind::kBox;
      AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node size, Need(node, type, e, "size"));
      AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.box_size, yaml_.Vector3(size, Key(e.name, "size")));
      if ((e.geometry.box_size.array() <= 0).any()) {
        return yaml_.Error(size, Key(e.name, "size"), "must be > 0 in every axis");
      }
      return absl::OkStatus();
    }
    e.geometry.kind = e.type == SceneElement::Type::kCylinder ? Geometry::Kind::kCylinder
                                                              : Geometry::Kind::kSphere;
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node radius, Need(node, type, e, "radius"));
    AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.radius, Positive(radius, Key(e.name, "radius")));
    if (e.type == SceneElement::Type::kCylinder) {
      AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node length, Need(node, type, e, "length"));
      AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.length, Positive(length, Key(e.name, "length")));
    }
    return absl::OkStatus();
  }

  // A file the element names, relative to the scene, through options.files.
  absl::StatusOr<std::string> File(const YAML::Node& file, const std::string& key,
                                   std::string_view what) const {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, yaml_.String(file, key));
    const fs::path path = Resolve(base_dir_, name);
    const absl::StatusOr<fs::path> allowed = ResolveFile(options_.files, path, what);
    if (!allowed.ok()) return yaml_.Annotate(file, key, allowed.status());
    return allowed->string();
  }

  absl::Status Mesh(const YAML::Node& node, const std::string& type, SceneElement& e) const {
    e.geometry.kind = Geometry::Kind::kMesh;
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node file, Need(node, type, e, "file"));
    AUTOMOMA_ASSIGN_OR_RETURN(e.file, File(file, Key(e.name, "file"), "mesh file"));
    if (!fs::exists(e.file)) {
      return absl::NotFoundError(absl::StrCat(yaml_.Where(file), ": ", Key(e.name, "file"),
                                              ": mesh file '", e.file, "' does not exist"));
    }
    e.geometry.mesh_uri = file.Scalar();
    e.geometry.mesh_path = e.file;
    if (node["scale"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.mesh_scale,
                                yaml_.Vector3(node["scale"], Key(e.name, "scale")));
    }
    return absl::OkStatus();
  }

  absl::Status Object(const YAML::Node& node, const std::string& type, SceneElement& e) const {
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node config, Need(node, type, e, "config"));
    AUTOMOMA_ASSIGN_OR_RETURN(e.file, File(config, Key(e.name, "config"), "object config"));
    auto object = LoadObjectConfig(e.file, options_);
    if (!object.ok()) return yaml_.Annotate(config, Key(e.name, "config"), object.status());
    e.joint_values = object->default_joint_values;
    if (const YAML::Node joints = node["joints"]) {
      if (!joints.IsMap())
        return yaml_.Error(joints, Key(e.name, "joints"), "expected a map of joint name to value");
      for (const auto& j : joints) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string joint,
                                  yaml_.String(j.first, Key(e.name, "joints")));
        const std::string key = Key(e.name, absl::StrCat("joints.", joint));
        if (!e.joint_values.contains(joint)) {
          return yaml_.Error(
              j.first, key,
              absl::StrCat("'", joint, "' is not an actuated joint of ", object->name));
        }
        AUTOMOMA_ASSIGN_OR_RETURN(e.joint_values[joint], yaml_.Double(j.second, key));
      }
    }
    e.object = std::make_shared<const ObjectDescription>(*std::move(object));
    return absl::OkStatus();
  }

  absl::Status Octomap(const YAML::Node& node, const std::string& type, SceneElement& e) const {
    AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node file, Need(node, type, e, "file"));
    AUTOMOMA_ASSIGN_OR_RETURN(e.file, File(file, Key(e.name, "file"), "octomap file"));
    auto cells = sdf::LoadOctomap(e.file);
    if (!cells.ok()) return yaml_.Annotate(file, Key(e.name, "file"), cells.status());
    e.octomap = std::make_shared<const sdf::OctomapCells>(*std::move(cells));
    return absl::OkStatus();
  }

  // `bounds`, or the elements' AABB grown by 0.5 m.
  absl::Status Bounds(const YAML::Node& root, SceneDescription& scene) const {
    if (const YAML::Node bounds = root["bounds"]) {
      if (!bounds.IsMap() || !bounds["min"] || !bounds["max"]) {
        return yaml_.Error(bounds, "bounds", "expected {min: [..], max: [..]}");
      }
      AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::Vector3d lo,
                                yaml_.Vector3(bounds["min"], "bounds.min"));
      AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::Vector3d hi,
                                yaml_.Vector3(bounds["max"], "bounds.max"));
      if ((hi.array() <= lo.array()).any()) {
        return yaml_.Error(bounds, "bounds", "bounds.max must exceed bounds.min in every axis");
      }
      scene.bounds = Eigen::AlignedBox3d(lo, hi);
      return absl::OkStatus();
    }
    for (const auto& e : scene.elements) {
      AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::AlignedBox3d box, ElementBounds(scene, e.name));
      scene.bounds.extend(box);
    }
    if (scene.bounds.isEmpty())
      return yaml_.Error(root, "", "empty scene: give elements or bounds");
    scene.bounds.min() -= Eigen::Vector3d::Constant(0.5);
    scene.bounds.max() += Eigen::Vector3d::Constant(0.5);
    return absl::OkStatus();
  }

  const YamlReader yaml_;
  const std::string base_dir_;
  const UrdfLoadOptions& options_;
};

}  // namespace

absl::StatusOr<SceneDescription> ParseScene(const std::string& yaml_text,
                                            const std::string& base_dir, const std::string& origin,
                                            const UrdfLoadOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, origin));
  return SceneParser(base_dir, origin, options).Parse(root);
}

absl::StatusOr<SceneDescription> LoadScene(const std::string& path,
                                           const UrdfLoadOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const fs::path resolved,
                            ResolveFile(options.files, path, "scene file"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "scene file"));
  AUTOMOMA_ASSIGN_OR_RETURN(SceneDescription scene,
                            ParseScene(text, resolved.parent_path().string(), path, options));
  scene.source_path = path;
  return scene;
}

std::vector<SceneShape> StaticShapes(const SceneDescription& scene,
                                     const std::set<std::string>& exclude) {
  std::vector<SceneShape> shapes;
  for (const auto& e : scene.elements) {
    if (exclude.contains(e.name)) continue;
    switch (e.type) {
      case SceneElement::Type::kObject:
        // The object compiled when the scene loaded, so this cannot fail.
        (void)AppendObjectShapes(e, shapes);
        break;
      case SceneElement::Type::kOctomap:
        break;
      default:
        shapes.push_back(SceneShape{e.name, "", e.geometry, e.X_WE});
    }
  }
  return shapes;
}

absl::StatusOr<Eigen::AlignedBox3d> ElementBounds(const SceneDescription& scene,
                                                  const std::string& element) {
  const SceneElement* e = scene.FindElement(element);
  if (e == nullptr)
    return absl::NotFoundError(
        absl::StrCat("scene '", scene.name, "' has no element '", element, "'"));
  Eigen::AlignedBox3d box;
  if (e->type == SceneElement::Type::kOctomap) {
    for (const auto& cell : e->octomap->cells) {
      const Eigen::Vector3d half = Eigen::Vector3d::Constant(cell.size / 2);
      box.extend(
          Transformed(Eigen::AlignedBox3d(cell.p_MoC_M - half, cell.p_MoC_M + half), e->X_WE));
    }
    return box;
  }
  std::vector<SceneShape> shapes;
  if (e->type == SceneElement::Type::kObject) {
    AUTOMOMA_RETURN_IF_ERROR(AppendObjectShapes(*e, shapes));
  } else {
    shapes.push_back(SceneShape{e->name, "", e->geometry, e->X_WE});
  }
  for (const auto& s : shapes) {
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::AlignedBox3d local, LocalBounds(s.geometry));
    box.extend(Transformed(local, s.X_WG));
  }
  return box;
}

absl::StatusOr<sdf::Esdf> BuildSceneEsdf(const SceneDescription& scene,
                                         const Eigen::AlignedBox3d& box, double resolution,
                                         const std::set<std::string>& exclude,
                                         const sdf::EsdfOptions& options,
                                         const StopCondition& stop) {
  AUTOMOMA_ASSIGN_OR_RETURN(const sdf::GridSpec spec,
                            sdf::MakeGridSpec(box.min(), box.max(), resolution));
  // Sized before allocating: the scene's bounds and the request's resolution.
  AUTOMOMA_RETURN_IF_ERROR(sdf::CheckEsdfSize(spec));
  const std::string what = absl::StrCat("the ESDF of scene '", scene.name, "'");
  AUTOMOMA_RETURN_IF_ERROR(sdf::StoppedStatus(stop.Check(), what.c_str()));
  sdf::OccupancyGrid occupancy(spec, 0);
  for (const auto& shape : StaticShapes(scene, exclude)) {
    AUTOMOMA_RETURN_IF_ERROR(sdf::StoppedStatus(stop.Check(), what.c_str()));
    sdf::EsdfShape esdf_shape{shape.geometry, shape.X_WG, nullptr};
    auto status = sdf::MarkShape(esdf_shape, &occupancy, options);
    if (!status.ok()) {
      return absl::Status(
          status.code(),
          absl::StrCat("scene '", scene.name, "' element '", shape.element, "'",
                       shape.link.empty() ? "" : absl::StrCat(" link '", shape.link, "'"), ": ",
                       status.message()));
    }
  }
  for (const auto& e : scene.elements) {
    if (e.type == SceneElement::Type::kOctomap && !exclude.contains(e.name)) {
      sdf::MarkOctomapCells(*e.octomap, e.X_WE, &occupancy);
    }
  }
  return sdf::ComputeEsdf(occupancy, options.num_threads, stop);
}

}  // namespace automoma
