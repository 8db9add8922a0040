#pragma once
// URDF → KinematicTree (kinematic_tree.h), parsed with urdfdom, with line
// numbers in every error and mesh references resolved to absolute paths.
//
// What is checked before urdfdom sees the text (each error is
// InvalidArgument and names the element and its line, e.g.
//   "panda.urdf: joint 'j2' (line 7): parent link 'ghost' is not defined"):
//   - well-formed XML, root element <robot>, at least one <link>;
//   - unique link and joint names, every joint has <parent link> and
//     <child link> naming defined links, every link has at most one parent
//     joint, exactly one root, no cycles;
//   - joint types fixed | revolute | continuous | prismatic (floating and
//     planar are rejected: the planar virtual base is inserted by robot
//     assembly, see robot.h);
//   - revolute and prismatic joints have <limit> with effort and velocity
//     (urdfdom's rule; lower/upper default to 0) and lower <= upper;
//     non-fixed joints have a non-zero axis; mimic joints name a defined,
//     non-fixed joint and mimic chains have no cycle;
//   - every number in link and joint elements (xyz, rpy, size, scale,
//     radius, length, mass, inertia, limit, mimic, dynamics, safety,
//     calibration attributes) parses and is finite.
// Non-fatal flaws that other tools accept are repaired and reported in
// KinematicTree::warnings ("kitchen_counter.urdf:20: ..."):
//   - commas in number lists (scale="1, 1, 1") are read as spaces;
//   - a non-unit joint axis is normalized;
//   - with MissingMeshPolicy::kWarn, unresolvable or missing mesh files.
//
// Mesh references (Geometry::mesh_uri as written, Geometry::mesh_path the
// resolved absolute path):
//   - "package://NAME/REST": NAME is looked up in options.package_roots
//     (NAME → the package's own folder, the one that holds package.xml),
//     then in each folder of options.package_search_paths (a folder NAME
//     below it), then, when options.discover_packages, by walking up from
//     the URDF's folder: an ancestor A is the package if A/package.xml has
//     <name>NAME</name>, and A/NAME is the package if A/NAME/package.xml
//     does. An unknown NAME is NotFound naming the package.
//   - "file:///abs/path" or "file://rel": the path after "file://";
//   - an absolute path as is; a relative path against the URDF's folder.
// A resolved file that does not exist is NotFound naming the file (unless
// options.missing_mesh says to warn or ignore).
//
// Link and joint order in the tree is the order of the file. Rotations come
// from urdfdom's unit quaternion of rpy (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
// Continuous joints get limits {-inf, +inf, velocity, effort} (velocity and
// effort 0 when the file gives no <limit>); fixed joints have no limits.
//
// Cost: O(file size + links + joints) plus one filesystem probe per mesh.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma {

enum class MissingMeshPolicy {
  kError,   // NotFound (default)
  kWarn,    // keep the geometry with mesh_path = "" and add a warning
  kIgnore,  // keep the geometry with mesh_path = "", no warning
};

struct UrdfLoadOptions {
  /// Package name → the package's folder (the one that holds package.xml).
  std::map<std::string, std::string> package_roots;
  /// Folders that contain package folders (like ROS_PACKAGE_PATH entries).
  std::vector<std::string> package_search_paths;
  /// Also find packages by walking up from the URDF's folder (see above).
  bool discover_packages = true;
  MissingMeshPolicy missing_mesh = MissingMeshPolicy::kError;
  /// When false, <visual> elements are skipped (their meshes are not resolved).
  bool load_visuals = true;
  /// Which files may be opened (file_access.h); null = every path. Asked for
  /// the URDF, every package.xml read by discovery (a refused one is skipped)
  /// and every resolved mesh path, which becomes what the resolver returns; a
  /// refused mesh is an error whatever missing_mesh says. Loaders that take
  /// UrdfLoadOptions (robot, object and scene configs) use it for their own
  /// files too. Not owned; must outlive the load.
  const FileResolver* files = nullptr;
};

/// Reads and loads the URDF file at `path` (through options.files); relative
/// meshes resolve against its folder. Errors: NotFound (file, package, mesh),
/// InvalidArgument (malformed URDF, see above), the resolver's
/// PermissionDenied. Messages start with the file name.
absl::StatusOr<KinematicTree> LoadUrdfFile(const std::string& path,
                                           const UrdfLoadOptions& options = {});

/// Loads URDF text. `base_dir` is the folder that relative mesh paths and
/// package discovery start from; when empty, a relative mesh path or a
/// discovered package is an InvalidArgument / NotFound error. Messages start
/// with "<string>".
absl::StatusOr<KinematicTree> LoadUrdfString(std::string_view text, const std::string& base_dir,
                                             const UrdfLoadOptions& options = {});

/// Resolves one mesh reference as described above (no existence check).
/// Errors: NotFound (unknown package), InvalidArgument (empty, malformed, or
/// relative without a base folder).
absl::StatusOr<std::string> ResolveMeshUri(std::string_view uri, const std::string& base_dir,
                                           const UrdfLoadOptions& options = {});

}  // namespace automoma
