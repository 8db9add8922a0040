#include "tests/kinematics/kdl_reference.h"

#include <urdf_parser/urdf_parser.h>

#include <functional>
#include <regex>

namespace automoma::testing {
namespace {

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Joint ToKdl(const urdf::Joint& j) {
  const KDL::Frame F_PJ = ToKdl(j.parent_to_joint_origin_transform);
  KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      axis.Normalize();
      return KDL::Joint(j.name, F_PJ.p, F_PJ.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      axis.Normalize();
      return KDL::Joint(j.name, F_PJ.p, F_PJ.M * axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
  }
}

}  // namespace

bool BuildKdlReference(const std::string& urdf_text, KdlReference& out, std::string& error) {
  // Plain repair of the one flaw among the test assets: scale="1, 1, 1".
  static const std::regex kScale(R"re(scale="([^"]*)")re");
  std::string text;
  std::sregex_iterator it(urdf_text.begin(), urdf_text.end(), kScale), end;
  size_t last = 0;
  for (; it != end; ++it) {
    std::string value = (*it)[1].str();
    for (char& c : value) c = c == ',' ? ' ' : c;
    text += urdf_text.substr(last, it->position() - last) + "scale=\"" + value + "\"";
    last = it->position() + it->length();
  }
  text += urdf_text.substr(last);

  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) {
    error = "urdfdom could not parse the URDF";
    return false;
  }
  urdf::LinkConstSharedPtr root = model->getRoot();
  out = KdlReference();
  out.root = root->name;
  out.tree = KDL::Tree(root->name);
  out.links.push_back(root->name);
  out.joint_of_link[root->name] = "";
  std::function<bool(const urdf::LinkConstSharedPtr&)> add =
      [&](const urdf::LinkConstSharedPtr& link) {
        for (const urdf::LinkSharedPtr& child : link->child_links) {
          const urdf::Joint& j = *child->parent_joint;
          KDL::Segment segment(child->name, ToKdl(j), ToKdl(j.parent_to_joint_origin_transform));
          if (!out.tree.addSegment(segment, link->name)) {
            error = "KDL refused segment " + child->name;
            return false;
          }
          out.links.push_back(child->name);
          out.joint_of_link[child->name] = j.name;
          if (j.mimic)
            out.mimic[j.name] = KdlMimic{j.mimic->joint_name, j.mimic->multiplier, j.mimic->offset};
          if (!add(child)) return false;
        }
        return true;
      };
  if (!add(root)) return false;
  for (const auto& [name, element] : out.tree.getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
    if (joint.getType() != KDL::Joint::Fixed)
      out.q_nr[joint.getName()] = GetTreeElementQNr(element);
  }
  return true;
}

KDL::JntArray KdlJointArray(const KdlReference& ref, const std::map<std::string, double>& values) {
  KDL::JntArray q(ref.tree.getNrOfJoints());
  std::function<double(const std::string&)> value_of = [&](const std::string& joint) -> double {
    if (auto m = ref.mimic.find(joint); m != ref.mimic.end()) {
      return m->second.multiplier * value_of(m->second.master) + m->second.offset;
    }
    auto v = values.find(joint);
    return v == values.end() ? 0.0 : v->second;
  };
  for (const auto& [joint, index] : ref.q_nr) q(index) = value_of(joint);
  return q;
}

}  // namespace automoma::testing
