#include "engine/kinematics/kinematic_tree.h"

namespace automoma {

const LinkDescription* KinematicTree::FindLink(const std::string& link_name) const {
  for (const LinkDescription& l : links) {
    if (l.name == link_name) return &l;
  }
  return nullptr;
}

LinkDescription* KinematicTree::FindLink(const std::string& link_name) {
  return const_cast<LinkDescription*>(static_cast<const KinematicTree*>(this)->FindLink(link_name));
}

const JointDescription* KinematicTree::FindJoint(const std::string& joint_name) const {
  for (const JointDescription& j : joints) {
    if (j.name == joint_name) return &j;
  }
  return nullptr;
}

JointDescription* KinematicTree::FindJoint(const std::string& joint_name) {
  return const_cast<JointDescription*>(
      static_cast<const KinematicTree*>(this)->FindJoint(joint_name));
}

const JointDescription* KinematicTree::ParentJoint(const std::string& link_name) const {
  for (const JointDescription& j : joints) {
    if (j.child_link == link_name) return &j;
  }
  return nullptr;
}

}  // namespace automoma
