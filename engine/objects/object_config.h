#pragma once
// Object descriptions: an articulated or rigid object's kinematic tree plus
// what planning needs to know about it — which link is fixed to the world,
// which link the gripper holds, which joints the task moves, and the grasps.
//
// Object YAML (configs/objects/*.yaml), every path relative to the YAML file:
//   name: wall_cabinet
//   urdf: wall_cabinet.urdf
//   fixed_link: cabinet_body          # world-fixed link; omit or "" for a rigid, carried object
//   handle_link: door_handle          # the link grasps refer to
//   task_joints: [door_joint]         # joints the task moves; others are locked
//   default_joint_values: {door_joint: 0.0}
//   grasps:                           # X_HG: pose of the gripper TCP in the handle frame
//     - {name: front_center, xyz: [0, 0, 0], rpy: [0, -1.5708, 0]}   # m, rad (URDF rpy)
//   constraint: planar                # optional: fixed | planar | free (see ChainConstraint)
// Optional per grasp: `link` (defaults to handle_link).
// A bare .urdf is accepted too: fixed_link = root link, handle = root link,
// all actuated joints are task joints, no grasps.

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/pose.h"  // PoseFromXyzRpy
#include "engine/kinematics/kinematic_tree.h"
#include "engine/kinematics/urdf_loader.h"

namespace automoma {

struct Grasp {
  std::string name;
  std::string link;                                        // object link held
  Eigen::Isometry3d X_HG = Eigen::Isometry3d::Identity();  // TCP pose in that link
};

/// Which components of the object's world-fixed link's pose (its
/// fixed_link, or its root when fixed_link is empty) the planner's chain
/// holds: one concept for the object's declaration (YAML key `constraint`;
/// default kFixed when fixed_link is set, kFree for a rigid, carried object)
/// and the VKC (vkc.h, chain_constraint.h).
enum class ChainConstraint {
  kFixed,   // full pose, 6 residual rows (doors, drawers)
  kPlanar,  // z, roll, pitch, 3 rows (a pushed chair or box sliding on the floor; x, y, yaw free)
  kFree,    // nothing, 0 rows (a carried rigid object)
};

struct ObjectDescription {
  std::string name;
  std::string source_path;  // the YAML (or URDF) it was read from; "" for inline text
  KinematicTree tree;
  std::string fixed_link;  // "" = rigid object, carried (chain constraint FREE)
  std::string handle_link;
  std::vector<std::string> task_joints;
  std::map<std::string, double> default_joint_values;  // every actuated joint (rad or m)
  std::vector<Grasp> grasps;
  std::vector<std::string> warnings;
  ChainConstraint constraint = ChainConstraint::kFixed;

  bool is_rigid() const { return fixed_link.empty(); }
};

/// Loads an object YAML (or a bare URDF by extension). Errors name the file,
/// line and key ("<file>:<line>: <key>: <problem>"): unknown keys,
/// links/joints not in the URDF, default values outside limits, non-finite
/// numbers, missing files (NotFound). The YAML, its URDF and the meshes are
/// opened through options.files (file_access.h; null = every path); a
/// refused file is the resolver's PermissionDenied.
absl::StatusOr<ObjectDescription> LoadObjectConfig(const std::string& path,
                                                   const UrdfLoadOptions& options = {});

/// The same from YAML text; `base_dir` anchors the relative `urdf:` path
/// (opened through options.files).
absl::StatusOr<ObjectDescription> ParseObjectConfig(const std::string& yaml_text,
                                                    const std::string& base_dir,
                                                    const std::string& origin,
                                                    const UrdfLoadOptions& options = {});

}  // namespace automoma
