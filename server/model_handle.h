#pragma once
// A kinematic model the FK and IK RPCs evaluate: a loaded robot or a built
// VKC. The handle holds the cache entry, so what it points into stays alive
// as long as the handle does, even if the entry is evicted meanwhile.

#include <memory>
#include <string_view>
#include <variant>

#include "engine/kinematics/model.h"
#include "engine/kinematics/robot.h"
#include "engine/vkc/vkc.h"

namespace automoma::server {

/// A compiled VKC and the ids it was built from.
struct LoadedVkc {
  Vkc vkc;
  std::string robot_id;
  std::string object_id;
  std::shared_ptr<const RobotDescription> robot;  // keeps the robot alive while the VKC is
};

class ModelHandle {
 public:
  ModelHandle() = default;
  explicit ModelHandle(std::shared_ptr<const RobotDescription> robot) : entry_(std::move(robot)) {}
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
    return *std::get<std::shared_ptr<const RobotDescription>>(entry_);
  }
  std::string_view kind() const { return vkc() != nullptr ? "vkc" : "robot"; }
  /// The cache entry, type-erased: identity for derived caches, and a way to keep it alive.
  std::shared_ptr<const void> owner() const {
    return std::visit([](const auto& p) -> std::shared_ptr<const void> { return p; }, entry_);
  }

 private:
  std::variant<std::shared_ptr<const RobotDescription>, std::shared_ptr<const LoadedVkc>> entry_;
};

}  // namespace automoma::server
