#pragma once
// Internals of the IK solver (ik.h): the compiled goal, the per-thread
// workspace, seed generation and the per-seed Levenberg–Marquardt kernel.
// The kernel reads only the constant Context and CompiledGoal and writes
// only its Workspace and x: one CPU thread per wave now, one GPU thread per
// seed later, same code path.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/model.h"
#include "engine/vkc/chain_constraint.h"
#include "engine/vkc/vkc.h"

namespace automoma::ik_internal {

enum class RotationRows { kNone, kFull, kAxis };

/// A pose target in solver form (ik.h, "Goal residual").
struct CompiledPose {
  int link = -1;
  Eigen::Vector3d p_LT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_LT = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();  // target
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();
  std::array<int, 3> position_axes{0, 1,
                                   2};  // constrained axes of T*, first num_position_rows used
  int num_position_rows = 3;
  RotationRows rotation = RotationRows::kFull;
  int free_axis = -1;  // for kAxis
  int row = 0;         // first residual row
  int num_rows() const { return num_position_rows + (rotation == RotationRows::kNone ? 0 : 3); }
};

struct CompiledGoal {
  std::vector<CompiledPose> poses;
  int chain_row = -1;  // first row of h_chain, −1 = none
  int chain_rows = 0;
  int cost_row = 0;  // first row of the extra terms
  int num_rows = 0;
  Eigen::VectorXd lower, upper;  // fixed DoFs: lower = upper = value
  std::vector<char> fixed;       // per DoF
  Eigen::MatrixXd seeds;         // given seeds, num_dofs × k
};

/// Read-only state shared by all threads of one solve.
struct Context {
  const Model* model = nullptr;
  const Vkc* vkc = nullptr;  // null for pose IK
  const IkOptions* options = nullptr;
  Eigen::VectorXd weights;  // w
  Eigen::VectorXd damping;  // D = w²
  std::vector<char> continuous;
  bool retract = false;
  Eigen::VectorXd retract_config;
  std::vector<const IkCostTerm*> costs;
  std::vector<int> cost_rows;
  int num_cost_rows = 0;
  Eigen::VectorXd sample_lower, sample_upper;
};

/// Builds the context. Options must already be valid.
Context MakeContext(const Model& model, const Vkc* vkc, const IkOptions& options);

/// Checks and compiles one goal; InvalidArgument names what is wrong.
absl::StatusOr<CompiledGoal> CompileGoal(const Context& ctx, const IkGoal& goal);

/// Per-thread buffers, sized once for goals of up to max_rows rows.
struct Workspace {
  Workspace(const Context& ctx, int max_rows);
  std::unique_ptr<Data> own_data;         // pose IK
  std::unique_ptr<ChainWorkspace> chain;  // VKC IK (its data is used)
  Data* data = nullptr;
  Matrix6Xd J6;
  Eigen::VectorXd r, r_trial, Js;
  Eigen::MatrixXd J;  // max_rows × n
  Eigen::VectorXd g, x_trial, step, pull;
  std::vector<double> M, M2, b, b2,
      inv_diag;             // reduced normal equations (row-major), right-hand sides
  std::vector<int> active;  // DoF indices in the reduced system
  std::vector<std::unique_ptr<IkCostTerm::Workspace>> cost_ws;
};

struct Errors {
  double position = 0.0;
  double rotation = 0.0;
  double cost = 0.0;     // ½ Σ ‖r_k‖² of the extra terms
  bool costs_ok = true;  // every term within its tolerance
  bool finite = true;
};

/// Why a seed stopped.
enum class SeedExit { kConverged, kMaxIterations, kStalled, kStopped };

struct SeedResult {
  bool success = false;
  SeedExit exit = SeedExit::kMaxIterations;
  Errors errors;
  int iterations = 0;
};

/// Seed `seed_index` of goal `goal_index` (ik.h, "Seeds") into x.
void MakeSeed(const Context& ctx, const CompiledGoal& goal, int goal_index, int seed_index,
              Eigen::Ref<Eigen::VectorXd> x);

/// Runs FK at x (unless run_fk is false: ws.data already holds FK at x) and
/// fills r (goal.num_rows) and, when want_jacobian, ws.J's top rows.
Errors Evaluate(const Context& ctx, const CompiledGoal& goal, Workspace& ws,
                const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> r,
                bool want_jacobian, bool run_fk = true);

/// LM from the seed in x; x holds the final iterate (inside the box).
SeedResult SolveSeed(const Context& ctx, const CompiledGoal& goal, Workspace& ws,
                     Eigen::Ref<Eigen::VectorXd> x, StopPoller& stop);

/// Wraps continuous DoFs into (−π, π].
void WrapContinuous(const Context& ctx, Eigen::Ref<Eigen::VectorXd> x);

}  // namespace automoma::ik_internal
