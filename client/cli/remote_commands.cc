#include "client/cli/remote_commands.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "absl/strings/str_cat.h"

namespace automoma::cli {

absl::Status SolveIkCommand(Client& client, const IkCommand& command, std::ostream& out, bool* solved) {
  if (command.robot_file.empty() == command.model_id.empty()) {
    return absl::InvalidArgumentError("ik needs a robot file (loaded on the server) or --model-id, not both");
  }
  if (command.xyz.size() != 3) return absl::InvalidArgumentError("--xyz takes 3 values (m)");
  if (!command.quat_wxyz.empty() && command.quat_wxyz.size() != 4) {
    return absl::InvalidArgumentError("--quat takes 4 values (w x y z)");
  }
  std::string model_id = command.model_id;
  if (!command.robot_file.empty()) {
    // The server resolves paths on its own filesystem: send an absolute one.
    const std::string path = std::filesystem::absolute(command.robot_file).lexically_normal().string();
    auto robot = client.LoadRobot(path);
    if (!robot.ok()) return robot.status();
    model_id = robot->robot_id();
  }
  v1::SolveIkRequest request;
  request.set_model_id(model_id);
  v1::IkGoal* goal = request.add_goals();
  v1::FramedPose* target = goal->mutable_link_pose();
  target->set_frame(command.link);
  target->set_parent_frame("world");
  target->mutable_pose()->mutable_position()->set_x(command.xyz[0]);
  target->mutable_pose()->mutable_position()->set_y(command.xyz[1]);
  target->mutable_pose()->mutable_position()->set_z(command.xyz[2]);
  if (!command.quat_wxyz.empty()) {
    auto* q = target->mutable_pose()->mutable_orientation();
    q->set_w(command.quat_wxyz[0]);
    q->set_x(command.quat_wxyz[1]);
    q->set_y(command.quat_wxyz[2]);
    q->set_z(command.quat_wxyz[3]);
  }
  if (!command.axis_mask.empty()) {
    for (double m : command.axis_mask) goal->add_axis_mask(m);
  } else if (command.quat_wxyz.empty()) {
    for (double m : {1, 1, 1, 0, 0, 0}) goal->add_axis_mask(m);
  }
  request.mutable_options()->set_num_seeds(command.num_seeds);
  request.mutable_options()->set_max_solutions(command.max_solutions);
  request.mutable_options()->set_random_seed(command.random_seed);
  auto response = client.Call(client.stub(), &v1::Planner::Stub::SolveIk, request);
  if (!response.ok()) return response.status();
  const v1::IkResult& result = response->results(0);
  nlohmann::json json;
  json["model_id"] = model_id;
  json["status"] = v1::ItemStatus_Name(result.status());
  json["message"] = result.message();
  json["solve_time_s"] = result.solve_time_s();
  json["solutions"] = nlohmann::json::array();
  for (int k = 0; k < result.solutions_size(); ++k) {
    nlohmann::json solution;
    const v1::JointVector& joints = result.solutions(k);
    for (int i = 0; i < joints.names_size(); ++i) solution["joints"][joints.names(i)] = joints.values(i);
    solution["position_error"] = result.position_errors(k);
    solution["rotation_error"] = result.rotation_errors(k);
    json["solutions"].push_back(solution);
  }
  out << json.dump(2) << "\n";
  if (solved) *solved = result.status() == v1::SUCCESS;
  return absl::OkStatus();
}

}  // namespace automoma::cli
