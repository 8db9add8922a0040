#pragma once
// A kinematic model the FK and IK RPCs evaluate: a loaded robot or a built
// VKC. The handle holds the cache entry, so what it points into stays alive
// as long as the handle does, even if the entry is evicted meanwhile.

#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include "engine/collision/sphere_model.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/vkc/vkc.h"

namespace automoma::server {

/// A loaded robot and the collision spheres every context built for it uses
/// (planning contexts of its VKCs, its IK collision models, its PlanMotion
/// contexts): the LoadRobot request's sphere file, else the cuRobo YAML its
/// config names when that declares collision_spheres, else none (fitted).
struct LoadedRobot {
  RobotDescription robot;
  /// The declared sphere model; null = every link fitted.
  std::shared_ptr<const collision::SphereConfig> spheres;
  /// "request", "curobo:<file>" or "fitted" (LoadRobotResponse.sphere_source).
  std::string sphere_source = "fitted";
  /// Spheres over every robot link as the planner builds them (declared
  /// ones, plus fitted ones for links with geometry the declaration leaves out).
  int num_spheres = 0;
};

/// A compiled VKC and the ids it was built from.
struct LoadedVkc {
  Vkc vkc;
  std::string robot_id;
  std::string object_id;
  std::shared_ptr<const RobotDescription> robot;  // keeps the robot alive while the VKC is
  /// The robot's declared spheres (LoadedRobot::spheres; null = fitted).
  std::shared_ptr<const collision::SphereConfig> robot_spheres;
};

class ModelHandle {
 public:
  ModelHandle() = default;
  explicit ModelHandle(std::shared_ptr<const LoadedRobot> robot) : entry_(std::move(robot)) {}
  explicit ModelHandle(std::shared_ptr<const LoadedVkc> vkc) : entry_(std::move(vkc)) {}

  bool empty() const { return owner() == nullptr; }
  /// The model FK and IK run on: the robot's, or the VKC's (robot + object).
  const Model& model() const { return vkc() != nullptr ? vkc()->model : robot().model; }
  /// The VKC, or null for a robot.
  const Vkc* vkc() const {
    const auto* v = std::get_if<std::shared_ptr<const LoadedVkc>>(&entry_);
    return v != nullptr && *v ? &(*v)->vkc : nullptr;
  }
  /// The robot (the VKC's robot for a VKC). Requires !empty().
  const RobotDescription& robot() const {
    if (const auto* v = std::get_if<std::shared_ptr<const LoadedVkc>>(&entry_)) return *(*v)->robot;
    return std::get<std::shared_ptr<const LoadedRobot>>(entry_)->robot;
  }
  /// The robot's declared spheres (null = fitted). Requires !empty().
  const collision::SphereConfig* sphere_config() const {
    if (const auto* v = std::get_if<std::shared_ptr<const LoadedVkc>>(&entry_))
      return (*v)->robot_spheres.get();
    return std::get<std::shared_ptr<const LoadedRobot>>(entry_)->spheres.get();
  }
  std::string_view kind() const { return vkc() != nullptr ? "vkc" : "robot"; }
  /// The cache entry, type-erased: identity for derived caches, and a way to keep it alive.
  std::shared_ptr<const void> owner() const {
    return std::visit([](const auto& p) -> std::shared_ptr<const void> { return p; }, entry_);
  }

 private:
  std::variant<std::shared_ptr<const LoadedRobot>, std::shared_ptr<const LoadedVkc>> entry_;
};

}  // namespace automoma::server
