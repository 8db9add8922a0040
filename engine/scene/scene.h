#pragma once
// Scenes: the static world a task runs in, read from a YAML file
// (configs/scenes/*.yaml), and the two things planning derives from it — the
// world-frame obstacle shapes (for FCL checks) and the signed distance field
// (for the optimizer's collision cost).
//
// Scene YAML (relative paths are relative to the file; units m, rad):
//   name: kitchen_level2
//   bounds: {min: [-2.5, -2.5, 0.0], max: [2.5, 2.5, 2.5]}   # optional: default AABB of elements + 0.5 m
//   elements:
//     - {name: floor, type: box, size: [5, 5, 0.02], xyz: [0, 0, -0.01], tags: [floor]}
//     - {name: table, type: cylinder, radius: 0.4, length: 0.75, xyz: [1, 1, 0.375]}
//     - {name: ball, type: sphere, radius: 0.1, xyz: [0, 1, 1]}
//     - {name: counter, type: mesh, file: meshes/counter.obj, scale: [1, 1, 1], xyz: [..], rpy: [..]}
//     - {name: cabinet, type: object, config: ../objects/wall_cabinet.yaml,   # or a .urdf
//        xyz: [1.8, 0, 1.3], rpy: [0, 0, 3.14159], joints: {door_joint: 0.0}, tags: [task]}
//     - {name: lab_map, type: octomap, file: maps/lab.bt, xyz: [0, 0, 0]}
// Poses: xyz + rpy (URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)) give
// X_WE, the element frame E in the world W. Primitives are centred at E
// (cylinders along E's z). An object element's links become static geometry
// posed by FK at `joints` (missing joints take the object's defaults), except
// the object being manipulated, which callers exclude by name (it moves with
// the VKC). Unknown keys, duplicate names, non-finite numbers, bad sizes and
// missing files are errors naming the file, line and element.

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/objects/object_config.h"
#include "engine/sdf/esdf.h"
#include "engine/sdf/octomap_io.h"

namespace automoma {

struct SceneElement {
  enum class Type { kBox, kCylinder, kSphere, kMesh, kObject, kOctomap };
  std::string name;
  Type type = Type::kBox;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  std::vector<std::string> tags;
  Geometry geometry;                                 // primitives and meshes
  std::shared_ptr<const ObjectDescription> object;   // kObject
  std::map<std::string, double> joint_values;        // kObject: complete (defaults filled)
  std::shared_ptr<const sdf::OctomapCells> octomap;  // kOctomap
  std::string file;                                  // mesh/object/octomap source (absolute)
};

struct SceneDescription {
  std::string name;
  std::string source_path;
  Eigen::AlignedBox3d bounds;  // W, m
  std::vector<SceneElement> elements;
  std::vector<std::string> warnings;

  const SceneElement* FindElement(const std::string& element_name) const;
};

/// One static obstacle in W, from an element (a primitive, a mesh, or one
/// collision geometry of an object link).
struct SceneShape {
  std::string element;  // scene element name
  std::string link;     // object link, "" otherwise
  Geometry geometry;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
};

/// Reads a scene YAML file. The scene, every file its elements name (meshes,
/// object configs with their URDFs and meshes, octomaps) are opened through
/// options.files (file_access.h; null = every path). Errors: NotFound (file,
/// referenced files), the resolver's PermissionDenied, InvalidArgument
/// (malformed: "<file>:<line>: elements.<name>.<key>: <problem>").
absl::StatusOr<SceneDescription> LoadScene(const std::string& path,
                                           const UrdfLoadOptions& options = {});
absl::StatusOr<SceneDescription> ParseScene(const std::string& yaml_text,
                                            const std::string& base_dir, const std::string& origin,
                                            const UrdfLoadOptions& options = {});

/// Every static shape of the scene in W, leaving out the elements named in
/// `exclude` (the manipulated object). Octomaps are not shapes (see
/// BuildSceneEsdf). O(total geometries).
std::vector<SceneShape> StaticShapes(const SceneDescription& scene,
                                     const std::set<std::string>& exclude = {});

/// World-frame AABB of one element (object elements: over all link
/// collision geometries at its joint values). NotFound for an unknown name.
absl::StatusOr<Eigen::AlignedBox3d> ElementBounds(const SceneDescription& scene,
                                                  const std::string& element);

/// The ESDF of the scene over `box` (W) at `resolution` (m), leaving out
/// `exclude`; octomap cells are marked too. Cost O(voxels) + voxelization.
/// ResourceExhausted (sdf::CheckEsdfSize) before allocating a grid above
/// limits::kMaxEsdfVoxels; DeadlineExceeded / Cancelled when `stop` fires
/// (polled between shapes and per line of the distance transforms).
absl::StatusOr<sdf::Esdf> BuildSceneEsdf(const SceneDescription& scene,
                                         const Eigen::AlignedBox3d& box, double resolution,
                                         const std::set<std::string>& exclude = {},
                                         const sdf::EsdfOptions& options = {},
                                         const StopCondition& stop = {});

}  // namespace automoma
