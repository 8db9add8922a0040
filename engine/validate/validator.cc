#include "engine/validate/validator.h"

namespace automoma::validate {

ValidationOptions ValidationOptions::Strict() {
  ValidationOptions o;
  o.max_position_drift = 1e-3;
  o.max_rotation_drift = 0.01;
  return o;
}

std::string_view ViolationKindName(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::kNone: return "none";
    case ViolationKind::kInvalidInput: return "invalid_input";
    case ViolationKind::kChainDrift: return "chain_drift";
    case ViolationKind::kPlanarDrift: return "planar_drift";
    case ViolationKind::kJointLimit: return "joint_limit";
    case ViolationKind::kVelocityLimit: return "velocity_limit";
    case ViolationKind::kAccelerationLimit: return "acceleration_limit";
    case ViolationKind::kWorldCollision: return "world_collision";
    case ViolationKind::kSelfCollision: return "self_collision";
  }
  return "unknown";
}

absl::StatusOr<ValidationContext> MakeValidationContext(const Vkc&, const RobotDescription*,
                                                        const collision::CollisionWorld*,
                                                        const ValidationContextOptions&) {
  return absl::UnimplementedError("MakeValidationContext: not yet implemented");
}

ValidationReport ValidateTrajectory(const ValidationContext&, const Eigen::MatrixXd&, double,
                                    const ValidationOptions&) {
  ValidationReport r;
  r.kind = ViolationKind::kInvalidInput;
  r.message = "not yet implemented";
  return r;
}

}  // namespace automoma::validate
