#pragma once
// Batching keys. Calls are solved together only when their engine options
// are equal in every member, so the key is derived from the struct itself: a
// structured binding names each member, and adding one to IkOptions,
// PlanOptions, RobotMotionOptions, IkTolerance or ValidationOptions stops this file from
// compiling until the key covers it. Doubles are written exactly (%a).

#include <string>

#include "engine/ik/ik.h"
#include "engine/tasks/planner.h"
#include "engine/tasks/robot_motion.h"

namespace automoma::server {

std::string BatchKey(const IkOptions& options);
std::string BatchKey(const tasks::PlanOptions& options);
std::string BatchKey(const tasks::RobotMotionOptions& options);

}  // namespace automoma::server
