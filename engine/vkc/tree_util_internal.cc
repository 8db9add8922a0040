#include "engine/vkc/tree_util_internal.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace automoma::vkc_internal {

Eigen::Isometry3d JointMotion(JointType type, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  switch (type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      M.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      M.translation() = q * axis;
      break;
    case JointType::kFixed:
      break;
  }
  return M;
}

absl::StatusOr<TreeIndex> IndexTree(const KinematicTree& tree) {
  TreeIndex index;
  for (int i = 0; i < static_cast<int>(tree.links.size()); ++i) {
    if (!index.link.emplace(tree.links[i].name, i).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("tree '", tree.name, "': duplicate link name '", tree.links[i].name, "'"));
    }
  }
  if (!index.link.contains(tree.root_link)) {
    return absl::InvalidArgumentError(absl::StrCat("tree '", tree.name, "': root link '",
                                                   tree.root_link, "' is not a link of the tree"));
  }
  for (int j = 0; j < static_cast<int>(tree.joints.size()); ++j) {
    const JointDescription& joint = tree.joints[j];
    if (!index.joint.emplace(joint.name, j).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("tree '", tree.name, "': duplicate joint name '", joint.name, "'"));
    }
    for (const std::string* link : {&joint.parent_link, &joint.child_link}) {
      if (!index.link.contains(*link)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "tree '", tree.name, "': joint '", joint.name, "' names unknown link '", *link, "'"));
      }
    }
    if (joint.child_link == tree.root_link) {
      return absl::InvalidArgumentError(absl::StrCat("tree '", tree.name, "': joint '", joint.name,
                                                     "' has the root link '", tree.root_link,
                                                     "' as child"));
    }
    if (!index.parent_joint.emplace(joint.child_link, j).second) {
      return absl::InvalidArgumentError(absl::StrCat(
          "tree '", tree.name, "': link '", joint.child_link, "' is the child of two joints ('",
          tree.joints[index.parent_joint[joint.child_link]].name, "', '", joint.name, "')"));
    }
    index.child_joints[joint.parent_link].push_back(j);
  }
  for (const LinkDescription& link : tree.links) {
    if (link.name != tree.root_link && !index.parent_joint.contains(link.name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("tree '", tree.name, "': link '", link.name, "' has no parent joint"));
    }
  }
  // Every link has one parent; the tree is connected iff a walk from the root
  // reaches all links (a cycle would leave its links unreached).
  std::vector<int> joints, links;
  DepthFirstOrder(tree, index, &joints, &links);
  if (links.size() != tree.links.size()) {
    for (const LinkDescription& link : tree.links) {
      bool reached = false;
      for (int l : links) reached |= tree.links[l].name == link.name;
      if (!reached) {
        return absl::InvalidArgumentError(
            absl::StrCat("tree '", tree.name, "': link '", link.name,
                         "' is not reachable from the root (kinematic cycle)"));
      }
    }
  }
  return index;
}

std::vector<int> PathFromRoot(const KinematicTree& tree, const TreeIndex& index,
                              const std::string& link) {
  std::vector<int> path;
  std::string current = link;
  while (current != tree.root_link) {
    const int j = index.parent_joint.at(current);
    path.push_back(j);
    current = tree.joints[j].parent_link;
  }
  return {path.rbegin(), path.rend()};
}

void DepthFirstOrder(const KinematicTree& tree, const TreeIndex& index, std::vector<int>* joints,
                     std::vector<int>* links) {
  joints->clear();
  links->clear();
  links->push_back(index.link.at(tree.root_link));
  // Iterative pre-order walk; children pushed in reverse so they come out in order.
  std::vector<int> pending;
  auto push_children = [&](const std::string& name) {
    auto it = index.child_joints.find(name);
    if (it == index.child_joints.end()) return;
    for (auto j = it->second.rbegin(); j != it->second.rend(); ++j) pending.push_back(*j);
  };
  push_children(tree.root_link);
  while (!pending.empty()) {
    const int j = pending.back();
    pending.pop_back();
    joints->push_back(j);
    links->push_back(index.link.at(tree.joints[j].child_link));
    if (links->size() > tree.links.size()) return;  // defensive: malformed input
    push_children(tree.joints[j].child_link);
  }
}

absl::Status BakeLockedJoints(KinematicTree& tree,
                              const std::unordered_map<std::string, double>& values,
                              const std::string& what) {
  for (const auto& [name, value] : values) {
    const JointDescription* joint = nullptr;
    for (const JointDescription& j : tree.joints) {
      if (j.name == name) joint = &j;
    }
    if (joint == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(what, " '", tree.name, "': locked joint '",
                                                     name, "' is not a joint of the ", what));
    }
    if (!IsMovable(joint->type)) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " '", tree.name, "': locked joint '", name, "' is a fixed joint"));
    }
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat(what, " '", tree.name, "': locked joint '",
                                                     name, "' has a non-finite value"));
    }
  }
  for (JointDescription& joint : tree.joints) {
    if (!IsMovable(joint.type)) continue;
    double value = 0.0;
    if (auto it = values.find(joint.name); it != values.end()) {
      value = it->second;
    } else if (joint.mimic.has_value()) {
      auto source = values.find(joint.mimic->joint);
      if (source == values.end()) continue;
      value = joint.mimic->multiplier * source->second + joint.mimic->offset;
    } else {
      continue;
    }
    joint.X_PJ = joint.X_PJ * JointMotion(joint.type, joint.axis, value);
    joint.type = JointType::kFixed;
    joint.limits.reset();
    joint.mimic.reset();
  }
  return absl::OkStatus();
}

}  // namespace automoma::vkc_internal
