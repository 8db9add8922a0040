#pragma once
// CLI subcommands that call a running server (automoma --server ADDR ...).

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/client.h"

namespace automoma::cli {

/// `automoma ik`: one pose goal for a link of a robot (or VKC) on the server.
struct IkCommand {
  std::string robot_file;          // robot config/URDF, loaded on the server first (a server path), or
  std::string model_id;            // a robot-/vkc- id already loaded
  std::string link;                // empty = the robot's end effector
  std::vector<double> xyz;         // target position in world, m (3 values)
  std::vector<double> quat_wxyz;   // target orientation (4 values); empty = position only
  std::vector<double> axis_mask;   // 6 values of 0/1; empty = all six (or position only, see above)
  uint32_t num_seeds = 0;          // 0 = server default
  uint32_t max_solutions = 0;
  uint64_t random_seed = 0;
};

/// Runs the command and prints {"model_id", "status", "message",
/// "solutions": [{"joints": {name: value}, "position_error", "rotation_error"}]}
/// as JSON. The RPC's error comes back as the Status; an IK failure is a
/// status in the JSON (and exit code 4 in main.cc).
absl::Status SolveIkCommand(Client& client, const IkCommand& command, std::ostream& out, bool* solved);

}  // namespace automoma::cli
