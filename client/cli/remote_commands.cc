#include "client/cli/remote_commands.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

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

namespace {

std::string Absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

struct ServerVkc {
  v1::BuildVkcResponse vkc;
  v1::LoadObjectResponse object;
};

absl::StatusOr<ServerVkc> BuildVkcOnServer(Client& client, const VkcSource& source) {
  if (source.robot_file.empty() || source.object_file.empty()) {
    return absl::InvalidArgumentError("give ROBOT.yaml OBJECT.yaml");
  }
  auto robot = client.LoadRobot(Absolute(source.robot_file));
  if (!robot.ok()) return robot.status();
  ServerVkc out;
  v1::LoadObjectRequest load;
  load.mutable_config()->set_path(Absolute(source.object_file));
  auto object = client.Call(client.stub(), &v1::Planner::Stub::LoadObject, load);
  if (!object.ok()) return object.status();
  out.object = *object;
  v1::BuildVkcRequest build;
  build.set_robot_id(robot->robot_id());
  build.set_object_id(object->object_id());
  build.set_grasp_index(source.grasp_index);
  if (!source.object_xyz.empty()) {
    if (source.object_xyz.size() != 3) return absl::InvalidArgumentError("--object-xyz takes 3 values (m)");
    build.mutable_x_wobject()->mutable_position()->set_x(source.object_xyz[0]);
    build.mutable_x_wobject()->mutable_position()->set_y(source.object_xyz[1]);
    build.mutable_x_wobject()->mutable_position()->set_z(source.object_xyz[2]);
  }
  auto* q = build.mutable_x_wobject()->mutable_orientation();
  q->set_w(std::cos(source.object_yaw / 2));
  q->set_z(std::sin(source.object_yaw / 2));
  auto vkc = client.Call(client.stub(), &v1::Planner::Stub::BuildVkc, build);
  if (!vkc.ok()) return vkc.status();
  out.vkc = *vkc;
  return out;
}

absl::StatusOr<std::string> LoadSceneOnServer(Client& client, const std::string& file) {
  if (file.empty()) return std::string();
  v1::LoadSceneRequest load;
  load.mutable_scene()->set_path(Absolute(file));
  auto scene = client.Call(client.stub(), &v1::Planner::Stub::LoadScene, load);
  if (!scene.ok()) return scene.status();
  return scene->scene_id();
}

nlohmann::json ReportJson(const v1::ValidationReport& r) {
  return {{"verdict", v1::ItemStatus_Name(r.verdict())},
          {"first_violation_waypoint", r.first_violation_waypoint()},
          {"violation_magnitude", r.violation_magnitude()},
          {"links_involved", std::vector<std::string>(r.links_involved().begin(), r.links_involved().end())},
          {"max_position_drift", r.max_position_drift()},
          {"max_rotation_drift", r.max_rotation_drift()},
          {"message", r.message()}};
}

}  // namespace

absl::Status PlanCommandRun(Client& client, const PlanCommand& command, std::ostream& out, bool* success) {
  auto vkc = BuildVkcOnServer(client, command.vkc);
  if (!vkc.ok()) return vkc.status();
  auto scene_id = LoadSceneOnServer(client, command.scene_file);
  if (!scene_id.ok()) return scene_id.status();
  std::string joint = command.joint;
  if (joint.empty()) {
    if (vkc->object.joint_names().empty()) return absl::InvalidArgumentError("the object has no joints to move");
    joint = vkc->object.joint_names(0);
  }
  v1::PlanRequest request;
  request.set_vkc_id(vkc->vkc.vkc_id());
  auto* item = request.add_items();
  item->mutable_start_object()->add_names(joint);
  item->mutable_start_object()->add_values(command.from);
  item->mutable_goal_object()->add_names(joint);
  item->mutable_goal_object()->add_values(command.to);
  auto* o = request.mutable_options();
  o->set_num_seeds(command.num_seeds);
  o->set_random_seed(command.random_seed);
  o->set_time_budget_s(command.time_budget_s);
  o->set_scene_id(*scene_id);
  o->set_object_element(command.object_element);
  auto response = client.Call(client.stub(), &v1::Planner::Stub::Plan, request);
  if (!response.ok()) return response.status();
  const v1::PlanResult& r = response->results(0);
  nlohmann::json json;
  json["vkc_id"] = vkc->vkc.vkc_id();
  json["status"] = v1::ItemStatus_Name(r.status());
  json["message"] = r.message();
  json["plan_time_s"] = r.plan_time_s();
  json["validation"] = ReportJson(r.validation());
  const v1::Trajectory& t = r.trajectory();
  const int n = t.joint_names_size();
  nlohmann::json rows = nlohmann::json::array();
  for (uint32_t k = 0; k < t.num_waypoints(); ++k) {
    rows.push_back(std::vector<double>(t.positions().begin() + k * n, t.positions().begin() + (k + 1) * n));
  }
  json["trajectory"] = {{"joint_names", std::vector<std::string>(t.joint_names().begin(), t.joint_names().end())},
                        {"dt", t.dt()},
                        {"positions", rows}};
  out << json.dump(2) << "\n";
  if (success) *success = r.status() == v1::SUCCESS;
  return absl::OkStatus();
}

absl::Status ValidateCommandRun(Client& client, const ValidateCommand& command, std::ostream& out, bool* valid) {
  std::ifstream in(command.trajectory_file);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", command.trajectory_file, "'"));
  nlohmann::json file = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (file.is_discarded()) return absl::InvalidArgumentError(absl::StrCat("'", command.trajectory_file, "' is not JSON"));
  const nlohmann::json& t = file.contains("trajectory") ? file["trajectory"] : file;
  v1::ValidateRequest request;
  auto* trajectory = request.add_trajectories();
  try {
    for (const auto& name : t.at("joint_names")) trajectory->add_joint_names(name.get<std::string>());
    trajectory->set_dt(t.at("dt").get<double>());
    const auto& positions = t.at("positions");
    trajectory->set_num_waypoints(positions.size());
    for (const auto& row : positions) {
      for (const auto& v : row) trajectory->add_positions(v.get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("'", command.trajectory_file,
                                                   "': expected {joint_names, dt, positions: [[...]]}: ", e.what()));
  }
  auto vkc = BuildVkcOnServer(client, command.vkc);
  if (!vkc.ok()) return vkc.status();
  auto scene_id = LoadSceneOnServer(client, command.scene_file);
  if (!scene_id.ok()) return scene_id.status();
  request.set_vkc_id(vkc->vkc.vkc_id());
  request.set_scene_id(*scene_id);
  request.set_object_element(command.object_element);
  request.mutable_options()->set_check_limits(command.check_limits);
  request.mutable_options()->set_check_collision(command.check_collision);
  request.mutable_options()->set_strict(command.strict);
  auto response = client.Call(client.stub(), &v1::Planner::Stub::Validate, request);
  if (!response.ok()) return response.status();
  out << ReportJson(response->reports(0)).dump(2) << "\n";
  if (valid) *valid = response->reports(0).verdict() == v1::SUCCESS;
  return absl::OkStatus();
}

}  // namespace automoma::cli
