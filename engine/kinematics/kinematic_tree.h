#pragma once
// A neutral, editable description of a kinematic tree (links, joints,
// geometry) as read from URDF. The VKC builder edits trees (inverts, composes);
// CompileModel() (model.h) turns a tree into the immutable, flat Model used by
// the algorithms.
//
// Frame notation (Drake style, used everywhere in the project):
//   X_AB     pose of frame B expressed in frame A (Eigen::Isometry3d),
//   p_AoQ_A  position of point Q from A's origin, expressed in A,
//   W world, P parent link, C child link, J joint frame, L link, G geometry.
// A joint's child frame is  X_PC(q) = X_PJ * M(axis, q),  where M is a rotation
// about `axis` by q (revolute/continuous, radians) or a translation along
// `axis` by q (prismatic, metres), `axis` a unit vector in J (= C at q = 0).

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace automoma {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// Position limits (rad or m), velocity limit (rad/s or m/s), effort (N·m or N).
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;  // 0 = unspecified
  double effort = 0.0;
};

/// q_this = multiplier * q_joint + offset.
struct Mimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Geometry {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full extents, m
  double radius = 0.0;                                 // sphere, cylinder (m)
  double length = 0.0;                                 // cylinder along its z (m)
  std::string mesh_path;                               // resolved absolute filesystem path
  std::string mesh_uri;  // as written in the source (package://, relative, file://)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct GeometryInstance {
  std::string name;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry frame in its link
  Geometry geometry;
};

struct Inertial {
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();  // inertia frame in its link
  double mass = 0.0;                                       // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       // kg·m², about I
};

struct LinkDescription {
  std::string name;
  std::vector<GeometryInstance> visuals;
  std::vector<GeometryInstance> collisions;
  std::optional<Inertial> inertial;
};

struct JointDescription {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link;
  std::string child_link;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint origin in parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         // unit, in J
  std::optional<JointLimits> limits;                       // required for revolute and prismatic
  std::optional<Mimic> mimic;
};

/// Links and joints of one tree. Invariant after loading: every link but the
/// root is the child of exactly one joint; no cycles.
struct KinematicTree {
  std::string name;
  std::string root_link;
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;
  std::vector<std::string> warnings;  // non-fatal flaws found while loading

  const LinkDescription* FindLink(const std::string& link_name) const;
  LinkDescription* FindLink(const std::string& link_name);
  const JointDescription* FindJoint(const std::string& joint_name) const;
  JointDescription* FindJoint(const std::string& joint_name);
  /// The joint whose child is `link_name`, or nullptr for the root.
  const JointDescription* ParentJoint(const std::string& link_name) const;
};

}  // namespace automoma
