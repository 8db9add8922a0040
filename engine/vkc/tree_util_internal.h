#pragma once
// Private helpers of the VKC builder: name lookups over a KinematicTree that
// do not rely on its member functions, the joint motion M(axis, q), and the
// baking of locked joints into fixed ones. Not part of the public API.

#include <Eigen/Geometry>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma::vkc_internal {

/// True for the joint types that carry a value (revolute, continuous, prismatic).
inline bool IsMovable(JointType type) { return type != JointType::kFixed; }

/// M(axis, q): rotation about `axis` by q (rad) for revolute/continuous, a
/// translation along `axis` by q (m) for prismatic, identity for fixed.
Eigen::Isometry3d JointMotion(JointType type, const Eigen::Vector3d& axis, double q);

/// Name → index tables of one tree, plus the parent joint of every link.
struct TreeIndex {
  std::unordered_map<std::string, int> link;          // link name → index in tree.links
  std::unordered_map<std::string, int> joint;         // joint name → index in tree.joints
  std::unordered_map<std::string, int> parent_joint;  // child link name → joint index
  std::unordered_map<std::string, std::vector<int>> child_joints;  // link name → joints it parents
};

/// Builds the tables and checks the tree invariants the VKC relies on: unique
/// link and joint names, the root exists and has no parent joint, every joint
/// names existing links, every non-root link has exactly one parent joint, and
/// every link is reachable from the root (no cycles). InvalidArgument naming
/// the offending element otherwise. O(links + joints).
absl::StatusOr<TreeIndex> IndexTree(const KinematicTree& tree);

/// Indices of the joints from the root to `link` (root side first). `link`
/// must be a link of an indexed tree.
std::vector<int> PathFromRoot(const KinematicTree& tree, const TreeIndex& index,
                              const std::string& link);

/// Joint indices in depth-first order from the root (children in their
/// original order), and the links in the same order (root first).
void DepthFirstOrder(const KinematicTree& tree, const TreeIndex& index, std::vector<int>* joints,
                     std::vector<int>* links);

/// Replaces every movable joint named in `values` (name → rad or m) by a fixed
/// joint whose origin is X_PJ * M(axis, value), and every mimic joint whose
/// source is in `values` by a fixed joint at multiplier * value + offset.
/// Names must be movable joints of the tree (InvalidArgument otherwise);
/// `what` names the tree in messages ("robot", "object").
absl::Status BakeLockedJoints(KinematicTree& tree,
                              const std::unordered_map<std::string, double>& values,
                              const std::string& what);

}  // namespace automoma::vkc_internal
