#include "engine/scene/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/model.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

struct Context {
  std::string origin;
  absl::Status Error(const YAML::Node& node, const std::string& what) const {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", node.Mark().line + 1, ": ", what));
  }
};

absl::StatusOr<double> Finite(const Context& ctx, const YAML::Node& node, const std::string& what) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return ctx.Error(node, absl::StrCat(what, " must be a number"));
  }
  if (!std::isfinite(v)) return ctx.Error(node, absl::StrCat(what, " is not finite"));
  return v;
}

absl::StatusOr<Eigen::Vector3d> Vector3(const Context& ctx, const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence() || node.size() != 3) return ctx.Error(node, absl::StrCat(what, " must be [a, b, c]"));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    AUTOMOMA_ASSIGN_OR_RETURN(v[i], Finite(ctx, node[i], what));
  }
  return v;
}

absl::StatusOr<double> Positive(const Context& ctx, const YAML::Node& node, const std::string& what) {
  AUTOMOMA_ASSIGN_OR_RETURN(const double v, Finite(ctx, node, what));
  if (v <= 0) return ctx.Error(node, absl::StrCat(what, " must be > 0, got ", v));
  return v;
}

fs::path Resolve(const std::string& base_dir, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : (fs::path(base_dir) / p).lexically_normal();
}

// Local AABB of a geometry in its frame G.
absl::StatusOr<Eigen::AlignedBox3d> LocalBounds(const Geometry& g) {
  switch (g.kind) {
    case Geometry::Kind::kBox: return Eigen::AlignedBox3d(-g.box_size / 2, g.box_size / 2);
    case Geometry::Kind::kSphere:
      return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-g.radius), Eigen::Vector3d::Constant(g.radius));
    case Geometry::Kind::kCylinder: {
      const Eigen::Vector3d half(g.radius, g.radius, g.length / 2);
      return Eigen::AlignedBox3d(-half, half);
    }
    case Geometry::Kind::kMesh: {
      AUTOMOMA_ASSIGN_OR_RETURN(const geometry::TriangleMesh mesh, geometry::LoadMesh(g.mesh_path, g.mesh_scale));
      return geometry::BoundingBox(mesh);
    }
  }
  return absl::InternalError("unknown geometry kind");
}

Eigen::AlignedBox3d Transformed(const Eigen::AlignedBox3d& box, const Eigen::Isometry3d& X) {
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c) out.extend(X * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

// Collision geometries of an object element's links, posed in W.
absl::Status AppendObjectShapes(const SceneElement& e, std::vector<SceneShape>& out) {
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(e.object->tree));
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (int i = 0; i < model.num_dofs; ++i) {
    if (auto it = e.joint_values.find(model.dof_names[i]); it != e.joint_values.end()) q[i] = it->second;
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

absl::StatusOr<SceneDescription> ParseScene(const std::string& yaml_text, const std::string& base_dir,
                                            const std::string& origin, const UrdfLoadOptions& options) {
  const Context ctx{origin};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(origin, ":", e.mark.line + 1, ": ", e.msg));
  }
  if (!root.IsMap()) return absl::InvalidArgumentError(absl::StrCat(origin, ": expected a mapping"));
  static const std::set<std::string> kSceneKeys = {"name", "bounds", "elements"};
  for (const auto& item : root) {
    if (!kSceneKeys.contains(item.first.as<std::string>())) {
      return ctx.Error(item.first, absl::StrCat("unknown key '", item.first.as<std::string>(), "' (known: ",
                                                absl::StrJoin(kSceneKeys, ", "), ")"));
    }
  }
  SceneDescription scene;
  scene.name = root["name"] ? root["name"].as<std::string>() : fs::path(origin).stem().string();
  const YAML::Node elements = root["elements"];
  if (!elements || !elements.IsSequence()) return ctx.Error(root, "'elements' must be a list");

  static const std::map<std::string, SceneElement::Type> kTypes = {
      {"box", SceneElement::Type::kBox},       {"cylinder", SceneElement::Type::kCylinder},
      {"sphere", SceneElement::Type::kSphere}, {"mesh", SceneElement::Type::kMesh},
      {"object", SceneElement::Type::kObject}, {"octomap", SceneElement::Type::kOctomap}};
  static const std::set<std::string> kElementKeys = {"name",   "type",   "size",   "radius", "length", "file",
                                                     "config", "scale",  "xyz",    "rpy",    "joints", "tags"};
  std::set<std::string> names;
  for (const auto& node : elements) {
    if (!node.IsMap()) return ctx.Error(node, "an element must be a mapping");
    SceneElement e;
    e.name = node["name"] ? node["name"].as<std::string>() : absl::StrCat("element_", scene.elements.size());
    const std::string where = absl::StrCat("element '", e.name, "': ");
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      if (!kElementKeys.contains(key)) return ctx.Error(item.first, absl::StrCat(where, "unknown key '", key, "'"));
    }
    if (!names.insert(e.name).second) return ctx.Error(node, absl::StrCat("duplicate element name '", e.name, "'"));
    if (!node["type"]) return ctx.Error(node, absl::StrCat(where, "missing 'type'"));
    const auto type = kTypes.find(node["type"].as<std::string>());
    if (type == kTypes.end()) {
      return ctx.Error(node["type"], absl::StrCat(where, "unknown type '", node["type"].as<std::string>(),
                                                  "' (box, cylinder, sphere, mesh, object, octomap)"));
    }
    e.type = type->second;
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
    if (node["xyz"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(xyz, Vector3(ctx, node["xyz"], where + "xyz"));
    }
    if (node["rpy"]) {
      AUTOMOMA_ASSIGN_OR_RETURN(rpy, Vector3(ctx, node["rpy"], where + "rpy"));
    }
    e.X_WE = PoseFromXyzRpy(xyz, rpy);
    if (const YAML::Node tags = node["tags"]) {
      if (!tags.IsSequence()) return ctx.Error(tags, where + "'tags' must be a list");
      for (const auto& t : tags) e.tags.push_back(t.as<std::string>());
    }
    auto need = [&](const char* key) -> absl::StatusOr<YAML::Node> {
      if (!node[key]) return ctx.Error(node, absl::StrCat(where, "type ", node["type"].as<std::string>(), " needs '", key, "'"));
      return node[key];
    };
    switch (e.type) {
      case SceneElement::Type::kBox: {
        e.geometry.kind = Geometry::Kind::kBox;
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node size, need("size"));
        AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.box_size, Vector3(ctx, size, where + "size"));
        if ((e.geometry.box_size.array() <= 0).any()) return ctx.Error(size, where + "size must be > 0 in every axis");
        break;
      }
      case SceneElement::Type::kCylinder: {
        e.geometry.kind = Geometry::Kind::kCylinder;
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node radius, need("radius"));
        AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.radius, Positive(ctx, radius, where + "radius"));
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node length, need("length"));
        AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.length, Positive(ctx, length, where + "length"));
        break;
      }
      case SceneElement::Type::kSphere: {
        e.geometry.kind = Geometry::Kind::kSphere;
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node radius, need("radius"));
        AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.radius, Positive(ctx, radius, where + "radius"));
        break;
      }
      case SceneElement::Type::kMesh: {
        e.geometry.kind = Geometry::Kind::kMesh;
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node file, need("file"));
        e.file = Resolve(base_dir, file.as<std::string>()).string();
        if (!fs::exists(e.file)) return absl::NotFoundError(absl::StrCat(origin, ": ", where, "mesh file '", e.file, "' does not exist"));
        e.geometry.mesh_uri = file.as<std::string>();
        e.geometry.mesh_path = e.file;
        if (node["scale"]) {
          AUTOMOMA_ASSIGN_OR_RETURN(e.geometry.mesh_scale, Vector3(ctx, node["scale"], where + "scale"));
        }
        break;
      }
      case SceneElement::Type::kObject: {
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node config, need("config"));
        e.file = Resolve(base_dir, config.as<std::string>()).string();
        auto object = LoadObjectConfig(e.file, options);
        if (!object.ok()) {
          return absl::Status(object.status().code(), absl::StrCat(origin, ": ", where, object.status().message()));
        }
        e.joint_values = object->default_joint_values;
        if (const YAML::Node joints = node["joints"]) {
          if (!joints.IsMap()) return ctx.Error(joints, where + "'joints' must map joint names to values");
          for (const auto& j : joints) {
            const std::string joint = j.first.as<std::string>();
            if (!e.joint_values.contains(joint)) {
              return ctx.Error(j.first, absl::StrCat(where, "'", joint, "' is not an actuated joint of ", object->name));
            }
            AUTOMOMA_ASSIGN_OR_RETURN(e.joint_values[joint], Finite(ctx, j.second, where + joint));
          }
        }
        e.object = std::make_shared<const ObjectDescription>(*std::move(object));
        break;
      }
      case SceneElement::Type::kOctomap: {
        AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node file, need("file"));
        e.file = Resolve(base_dir, file.as<std::string>()).string();
        auto cells = sdf::LoadOctomap(e.file);
        if (!cells.ok()) {
          return absl::Status(cells.status().code(), absl::StrCat(origin, ": ", where, cells.status().message()));
        }
        e.octomap = std::make_shared<const sdf::OctomapCells>(*std::move(cells));
        break;
      }
    }
    scene.elements.push_back(std::move(e));
  }

  if (const YAML::Node bounds = root["bounds"]) {
    if (!bounds.IsMap() || !bounds["min"] || !bounds["max"]) return ctx.Error(bounds, "'bounds' needs {min: [..], max: [..]}");
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::Vector3d lo, Vector3(ctx, bounds["min"], "bounds.min"));
    AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::Vector3d hi, Vector3(ctx, bounds["max"], "bounds.max"));
    if ((hi.array() <= lo.array()).any()) return ctx.Error(bounds, "bounds.max must exceed bounds.min in every axis");
    scene.bounds = Eigen::AlignedBox3d(lo, hi);
  } else {
    for (const auto& e : scene.elements) {
      AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::AlignedBox3d box, ElementBounds(scene, e.name));
      scene.bounds.extend(box);
    }
    if (scene.bounds.isEmpty()) return ctx.Error(root, "empty scene: give elements or bounds");
    scene.bounds.min() -= Eigen::Vector3d::Constant(0.5);
    scene.bounds.max() += Eigen::Vector3d::Constant(0.5);
  }
  return scene;
}

absl::StatusOr<SceneDescription> LoadScene(const std::string& path, const UrdfLoadOptions& options) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read scene file '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  AUTOMOMA_ASSIGN_OR_RETURN(SceneDescription scene,
                            ParseScene(text.str(), fs::path(path).parent_path().string(), path, options));
  scene.source_path = path;
  return scene;
}

std::vector<SceneShape> StaticShapes(const SceneDescription& scene, const std::set<std::string>& exclude) {
  std::vector<SceneShape> shapes;
  for (const auto& e : scene.elements) {
    if (exclude.contains(e.name)) continue;
    switch (e.type) {
      case SceneElement::Type::kObject:
        // The object compiled when the scene loaded, so this cannot fail.
        (void)AppendObjectShapes(e, shapes);
        break;
      case SceneElement::Type::kOctomap: break;
      default: shapes.push_back(SceneShape{e.name, "", e.geometry, e.X_WE});
    }
  }
  return shapes;
}

absl::StatusOr<Eigen::AlignedBox3d> ElementBounds(const SceneDescription& scene, const std::string& element) {
  const SceneElement* e = scene.FindElement(element);
  if (e == nullptr) return absl::NotFoundError(absl::StrCat("scene '", scene.name, "' has no element '", element, "'"));
  Eigen::AlignedBox3d box;
  if (e->type == SceneElement::Type::kOctomap) {
    for (const auto& cell : e->octomap->cells) {
      const Eigen::Vector3d half = Eigen::Vector3d::Constant(cell.size / 2);
      box.extend(Transformed(Eigen::AlignedBox3d(cell.p_MoC_M - half, cell.p_MoC_M + half), e->X_WE));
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

absl::StatusOr<sdf::Esdf> BuildSceneEsdf(const SceneDescription& scene, const Eigen::AlignedBox3d& box,
                                         double resolution, const std::set<std::string>& exclude,
                                         const sdf::EsdfOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const sdf::GridSpec spec, sdf::MakeGridSpec(box.min(), box.max(), resolution));
  sdf::OccupancyGrid occupancy(spec, 0);
  for (const auto& shape : StaticShapes(scene, exclude)) {
    sdf::EsdfShape esdf_shape{shape.geometry, shape.X_WG, nullptr};
    auto status = sdf::MarkShape(esdf_shape, &occupancy, options);
    if (!status.ok()) {
      return absl::Status(status.code(), absl::StrCat("scene '", scene.name, "' element '", shape.element, "'",
                                                      shape.link.empty() ? "" : absl::StrCat(" link '", shape.link, "'"),
                                                      ": ", status.message()));
    }
  }
  for (const auto& e : scene.elements) {
    if (e.type == SceneElement::Type::kOctomap && !exclude.contains(e.name)) {
      sdf::MarkOctomapCells(*e.octomap, e.X_WE, &occupancy);
    }
  }
  return sdf::ComputeEsdf(occupancy, options.num_threads);
}

}  // namespace automoma
