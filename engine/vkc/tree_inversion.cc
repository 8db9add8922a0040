#include "engine/vkc/tree_inversion.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/vkc/tree_util_internal.h"

namespace automoma {

absl::StatusOr<InvertedTree> InvertTree(const KinematicTree& object,
                                        const std::string& new_root_link,
                                        const InversionOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const vkc_internal::TreeIndex index, vkc_internal::IndexTree(object));
  if (!index.link.contains(new_root_link)) {
    return absl::InvalidArgumentError(
        absl::StrCat("link '", new_root_link, "' is not a link of object '", object.name, "'"));
  }

  InvertedTree out;
  out.old_root_link = object.root_link;
  for (const JointDescription& joint : object.joints) out.joint_sign[joint.name] = 1.0;
  for (const LinkDescription& link : object.links)
    out.X_NewOld[link.name] = Eigen::Isometry3d::Identity();

  KinematicTree tree = object;
  tree.root_link = new_root_link;
  const std::vector<int> path = vkc_internal::PathFromRoot(object, index, new_root_link);
  const bool negate_value = options.convention == InversionOptions::Convention::kNegateValue;

  for (size_t k = 0; k < path.size(); ++k) {
    const JointDescription& old_joint = object.joints[path[k]];
    JointDescription& joint = tree.joints[path[k]];
    out.path_joints.push_back(old_joint.name);

    // Swap the ends; origin = inverse of the next path joint's old origin.
    std::swap(joint.parent_link, joint.child_link);
    joint.X_PJ = k + 1 < path.size() ? object.joints[path[k + 1]].X_PJ.inverse()
                                     : Eigen::Isometry3d::Identity();
    if (vkc_internal::IsMovable(old_joint.type)) {
      if (negate_value) {
        out.joint_sign[old_joint.name] = -1.0;
        if (joint.limits.has_value()) {
          const double lower = joint.limits->lower;
          joint.limits->lower = -joint.limits->upper;
          joint.limits->upper = -lower;
        }
      } else {
        joint.axis = -old_joint.axis;
      }
    }

    // The old parent of jk (now its child) moves to the frame of jk.
    const std::string& moved_link = old_joint.parent_link;
    const Eigen::Isometry3d X_NewOld = old_joint.X_PJ.inverse();
    out.X_NewOld[moved_link] = X_NewOld;
    LinkDescription& link = tree.links[index.link.at(moved_link)];
    for (GeometryInstance& g : link.visuals) g.X_LG = X_NewOld * g.X_LG;
    for (GeometryInstance& g : link.collisions) g.X_LG = X_NewOld * g.X_LG;
    if (link.inertial.has_value()) link.inertial->X_LI = X_NewOld * link.inertial->X_LI;
    if (auto it = index.child_joints.find(moved_link); it != index.child_joints.end()) {
      for (int j : it->second) {
        if (j == path[k]) continue;  // the path joint itself, handled above
        tree.joints[j].X_PJ = X_NewOld * object.joints[j].X_PJ;
      }
    }
  }

  // Mimic relations in the new value conventions.
  for (JointDescription& joint : tree.joints) {
    if (!joint.mimic.has_value()) continue;
    auto source = out.joint_sign.find(joint.mimic->joint);
    if (source == out.joint_sign.end()) continue;  // unknown source: CompileModel reports it
    const double s_m = out.joint_sign.at(joint.name);
    joint.mimic->multiplier *= s_m * source->second;
    joint.mimic->offset *= s_m;
  }

  // Depth-first order from the new root.
  AUTOMOMA_ASSIGN_OR_RETURN(const vkc_internal::TreeIndex new_index, vkc_internal::IndexTree(tree));
  std::vector<int> joint_order, link_order;
  vkc_internal::DepthFirstOrder(tree, new_index, &joint_order, &link_order);
  out.tree.name = tree.name;
  out.tree.root_link = tree.root_link;
  out.tree.warnings = tree.warnings;
  for (int l : link_order) out.tree.links.push_back(std::move(tree.links[l]));
  for (int j : joint_order) out.tree.joints.push_back(std::move(tree.joints[j]));
  return out;
}

}  // namespace automoma
