#pragma once
// URDF-style poses: xyz (m) and rpy (rad) with R = Rz(yaw) Ry(pitch) Rx(roll),
// the convention of every config file (URDF origins, object grasps, scene
// elements, job poses).

#include <Eigen/Geometry>

namespace automoma {

inline Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

}  // namespace automoma
