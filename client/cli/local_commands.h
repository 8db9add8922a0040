#pragma once
// CLI subcommands that run the engine in-process (no server needed).

#include <Eigen/Geometry>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace automoma::cli {

/// What a local command works on: a URDF file, a robot config YAML
/// (configs/robots/*.yaml), or a VKC built from a robot config, an object
/// config, a grasp and the object's placement/state.
struct ModelSource {
  std::string file;        // URDF or robot YAML (when vkc_object is empty)
  std::string vkc_robot;   // robot YAML, with
  std::string vkc_object;  // object YAML → a VKC
  int grasp_index = 0;
  std::vector<double> object_xyz;  // object root position in W (m), 3 values or empty
  double object_yaw = 0.0;         // object root yaw about W z (rad)
  std::vector<double>
      object_rpy;  // full orientation (URDF rpy, rad), 3 values or empty; excludes object_yaw
  std::vector<std::string> object_joints;  // NAME=VALUE, original object convention
};

/// The object's placement X_WO from the --object-xyz / --object-yaw /
/// --object-rpy flags (rpy: URDF convention R = Rz·Ry·Rx). InvalidArgument
/// for a wrong count, non-finite values, or both yaw and rpy.
absl::StatusOr<Eigen::Isometry3d> ObjectPlacement(const std::vector<double>& xyz, double yaw,
                                                  const std::vector<double>& rpy);

/// `automoma inspect`: tree, DoF, limits, mesh references, warnings.
absl::Status Inspect(const ModelSource& source, std::ostream& out);

/// `automoma fk ... --joint NAME=VALUE ... [--link L]`: world poses of the
/// links (all, or those named) as JSON. Unnamed DoF take the neutral value
/// (0 clamped to the limits); for a VKC the chain residual is printed too.
absl::Status ForwardKinematicsJson(const ModelSource& source,
                                   const std::vector<std::string>& joint_assignments,
                                   const std::vector<std::string>& links, std::ostream& out);

/// Parses "NAME=VALUE" pairs; InvalidArgument names the bad entry.
absl::Status ParseJointAssignments(const std::vector<std::string>& assignments,
                                   std::map<std::string, double>& out);

}  // namespace automoma::cli
