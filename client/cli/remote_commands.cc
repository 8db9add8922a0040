#include "client/cli/remote_commands.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/cli/local_commands.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"

namespace automoma::cli {

absl::Status SolveIkCommand(Client& client, const IkCommand& command, std::ostream& out,
                            bool* solved) {
  if (command.robot_file.empty() == command.model_id.empty()) {
    return absl::InvalidArgumentError(
        "ik needs a robot file (loaded on the server) or --model-id, not both");
  }
  if (command.xyz.size() != 3) return absl::InvalidArgumentError("--xyz takes 3 values (m)");
  if (!command.quat_wxyz.empty() && command.quat_wxyz.size() != 4) {
    return absl::InvalidArgumentError("--quat takes 4 values (w x y z)");
  }
  std::string model_id = command.model_id;
  if (!command.robot_file.empty()) {
    // The server resolves paths on its own filesystem: send an absolute one.
    const std::string path =
        std::filesystem::absolute(command.robot_file).lexically_normal().string();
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
    for (int i = 0; i < joints.names_size(); ++i)
      solution["joints"][joints.names(i)] = joints.values(i);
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
  VkcInfo vkc;
  v1::LoadRobotResponse robot;
  v1::LoadObjectResponse object;
  uint32_t grasp_index = 0;
};

absl::StatusOr<v1::ChainConstraint> ConstraintFromName(const std::string& name) {
  if (name.empty()) return v1::CHAIN_CONSTRAINT_UNSPECIFIED;
  if (name == "fixed") return v1::FIXED;
  if (name == "planar") return v1::PLANAR;
  if (name == "free") return v1::FREE;
  return absl::InvalidArgumentError(
      absl::StrCat("--constraint '", name, "' is not fixed, planar or free"));
}

absl::StatusOr<ServerVkc> BuildVkcOnServer(Client& client, const VkcSource& source) {
  if (source.robot_file.empty() || source.object_file.empty()) {
    return absl::InvalidArgumentError("give ROBOT.yaml OBJECT.yaml");
  }
  if (source.grasp_index < 0)
    return absl::InvalidArgumentError(absl::StrCat("--grasp ", source.grasp_index, " is negative"));
  ServerVkc out;
  AUTOMOMA_ASSIGN_OR_RETURN(out.robot, client.LoadRobot(Absolute(source.robot_file)));
  AUTOMOMA_ASSIGN_OR_RETURN(out.object, client.LoadObject(Absolute(source.object_file)));
  VkcSpec spec;
  spec.robot_id = out.robot.robot_id();
  spec.object_id = out.object.object_id();
  out.grasp_index = static_cast<uint32_t>(source.grasp_index);
  if (!source.grasp_name.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(out.grasp_index, GraspIndex(out.object, source.grasp_name));
  }
  spec.grasp_index = out.grasp_index;
  AUTOMOMA_ASSIGN_OR_RETURN(
      spec.X_WO, ObjectPlacement(source.object_xyz, source.object_yaw, source.object_rpy));
  AUTOMOMA_RETURN_IF_ERROR(ParseJointAssignments(source.object_joints, spec.object_state));
  spec.task_joints = source.task_joints;
  AUTOMOMA_ASSIGN_OR_RETURN(spec.constraint, ConstraintFromName(source.constraint));
  AUTOMOMA_ASSIGN_OR_RETURN(out.vkc, client.BuildVkc(spec));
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
          {"links_involved",
           std::vector<std::string>(r.links_involved().begin(), r.links_involved().end())},
          {"max_position_drift", r.max_position_drift()},
          {"max_rotation_drift", r.max_rotation_drift()},
          {"max_grasp_position_drift", r.max_grasp_position_drift()},
          {"max_grasp_rotation_drift", r.max_grasp_rotation_drift()},
          {"message", r.message()}};
}

}  // namespace

absl::Status PlanCommandRun(Client& client, const PlanCommand& command, std::ostream& out,
                            bool* success) {
  auto vkc = BuildVkcOnServer(client, command.vkc);
  if (!vkc.ok()) return vkc.status();
  auto scene_id = LoadSceneOnServer(client, command.scene_file);
  if (!scene_id.ok()) return scene_id.status();
  v1::PlanRequest request;
  request.set_vkc_id(vkc->vkc.vkc_id);
  auto* item = request.add_items();
  const bool pose_goal = !command.goal_xyz.empty();
  if (pose_goal == (command.from.has_value() || command.to.has_value())) {
    return absl::InvalidArgumentError(
        "give --from and --to (object joint) or --goal-xyz [--goal-rpy] (object pose), not both");
  }
  if (pose_goal) {
    if (command.goal_xyz.size() != 3)
      return absl::InvalidArgumentError("--goal-xyz takes 3 values (m)");
    std::vector<double> rpy =
        command.goal_rpy.empty() ? std::vector<double>{0, 0, 0} : command.goal_rpy;
    if (rpy.size() != 3) return absl::InvalidArgumentError("--goal-rpy takes 3 values (rad)");
    const Eigen::Isometry3d X = PoseFromXyzRpy(
        {command.goal_xyz[0], command.goal_xyz[1], command.goal_xyz[2]}, {rpy[0], rpy[1], rpy[2]});
    *item->mutable_goal_object_pose()->mutable_pose() = PoseToWire(X);
  } else {
    if (!command.from || !command.to)
      return absl::InvalidArgumentError("--from and --to go together");
    std::string joint = command.joint;
    if (joint.empty()) {
      if (vkc->object.joint_names().empty())
        return absl::InvalidArgumentError("the object has no joints to move");
      joint = vkc->object.joint_names(0);
    }
    item->mutable_start_object()->add_names(joint);
    item->mutable_start_object()->add_values(*command.from);
    item->mutable_goal_object()->add_names(joint);
    item->mutable_goal_object()->add_values(*command.to);
  }
  auto* o = request.mutable_options();
  o->set_num_seeds(command.num_seeds);
  o->set_random_seed(command.random_seed);
  o->set_time_budget_s(command.time_budget_s);
  o->set_scene_id(*scene_id);
  o->set_object_element(command.object_element);
  o->set_trajopt_seeds(command.trajopt_seeds);
  o->set_fixed_base(command.fixed_base);
  auto response = client.Call(client.stub(), &v1::Planner::Stub::Plan, request);
  if (!response.ok()) return response.status();
  const v1::PlanResult& r = response->results(0);
  nlohmann::json json;
  json["vkc_id"] = vkc->vkc.vkc_id;
  json["status"] = v1::ItemStatus_Name(r.status());
  json["message"] = r.message();
  json["plan_time_s"] = r.plan_time_s();
  json["validation"] = ReportJson(r.validation());
  const v1::Trajectory& t = r.trajectory();
  const int n = t.joint_names_size();
  nlohmann::json rows = nlohmann::json::array();
  for (uint32_t k = 0; k < t.num_waypoints(); ++k) {
    rows.push_back(
        std::vector<double>(t.positions().begin() + k * n, t.positions().begin() + (k + 1) * n));
  }
  json["trajectory"] = {
      {"joint_names", std::vector<std::string>(t.joint_names().begin(), t.joint_names().end())},
      {"dt", t.dt()},
      {"positions", rows}};
  out << json.dump(2) << "\n";
  if (success) *success = r.status() == v1::SUCCESS;
  return absl::OkStatus();
}

absl::Status RobotPlanCommandRun(Client& client, const RobotPlanCommand& command, std::ostream& out,
                                 bool* success) {
  if (command.goal_joints.empty() == command.goal_pose.empty()) {
    return absl::InvalidArgumentError(
        "plan --robot-only needs --goal-joints v1,v2,... or --goal-pose x,y,z,qw,qx,qy,qz (one)");
  }
  if (!command.goal_pose.empty() && command.goal_pose.size() != 7) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--goal-pose takes 7 values x,y,z,qw,qx,qy,qz; got ", command.goal_pose.size()));
  }
  if (command.goal_pose.empty() && (!command.link.empty() || !command.axis_mask.empty())) {
    return absl::InvalidArgumentError("--link and --axis-mask go with --goal-pose");
  }
  if (!command.axis_mask.empty() && command.axis_mask.size() != 6) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--axis-mask takes 6 values x,y,z,rx,ry,rz of 0/1; got ", command.axis_mask.size()));
  }
  // The server resolves paths on its own filesystem: send an absolute one.
  auto robot =
      client.LoadRobot(std::filesystem::absolute(command.robot_file).lexically_normal().string());
  if (!robot.ok()) return robot.status();
  const std::vector<std::string> dofs(robot->dof_names().begin(), robot->dof_names().end());
  const size_t n = dofs.size();
  auto vector_of = [&](const std::vector<double>& v,
                       const char* flag) -> absl::StatusOr<Eigen::VectorXd> {
    if (v.size() != n) {
      return absl::InvalidArgumentError(absl::StrCat(flag, " has ", v.size(), " values; robot '",
                                                     command.robot_file, "' has ", n, " DoF (",
                                                     absl::StrJoin(dofs, ","), ")"));
    }
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
  };
  MotionItemSpec item;
  if (command.start.empty()) {
    // The robot's retract pose, read here from the same file (by DoF name;
    // the neutral 0 clamped into the limits the server reports for any DoF
    // it lacks): 0 everywhere folds many arms into themselves.
    const std::string path =
        std::filesystem::absolute(command.robot_file).lexically_normal().string();
    absl::StatusOr<RobotDescription> local =
        IsBareUrdf(path) ? AssembleRobot(BareUrdfRobotConfig(path)) : LoadRobotConfig(path);
    if (!local.ok()) {
      return absl::Status(
          local.status().code(),
          absl::StrCat("--start not given and the retract pose of '", command.robot_file,
                       "' cannot be read here: ", local.status().message()));
    }
    item.start = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) {
      const int d = local->model.DofIndex(dofs[i]);
      item.start[i] = d >= 0 && d < local->retract_config.size()
                          ? local->retract_config[d]
                          : std::clamp(0.0, robot->lower_limits(i), robot->upper_limits(i));
    }
  } else {
    AUTOMOMA_ASSIGN_OR_RETURN(item.start, vector_of(command.start, "--start"));
  }
  if (!command.goal_joints.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(item.goal_joints, vector_of(command.goal_joints, "--goal-joints"));
  } else {
    const std::vector<double>& p = command.goal_pose;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    const Eigen::Quaterniond q(p[3], p[4], p[5], p[6]);
    if (!(q.norm() > 0.9 && q.norm() < 1.1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--goal-pose: the quaternion qw,qx,qy,qz has norm ", q.norm(),
                       "; give a unit quaternion"));
    }
    X.linear() = q.normalized().toRotationMatrix();
    item.goal_X_WL = X;
    item.goal_link = command.link;
    item.axis_mask = command.axis_mask;
  }
  auto scene_id = LoadSceneOnServer(client, command.scene_file);
  if (!scene_id.ok()) return scene_id.status();
  v1::PlanOptions options;
  options.set_scene_id(*scene_id);
  options.set_fixed_base(command.fixed_base);
  options.set_num_seeds(command.num_seeds);
  options.set_trajopt_seeds(command.trajopt_seeds);
  options.set_disable_geometric_seeds(command.no_geometric_seeds);
  options.set_geometric_time_budget_s(command.geometric_budget_s);
  options.set_random_seed(command.random_seed);
  options.set_time_budget_s(command.time_budget_s);
  auto answers = client.PlanMotion(robot->robot_id(), dofs, {item}, options);
  if (!answers.ok()) return answers.status();
  const PlanAnswer& a = answers->at(0);
  nlohmann::json json;
  json["robot_id"] = robot->robot_id();
  json["dof_names"] = dofs;
  json["status"] = v1::ItemStatus_Name(a.status);
  json["message"] = a.message;
  json["plan_time_s"] = a.plan_time_s;
  json["source"] = v1::PlanSource_Name(a.source);
  json["spline_repairs"] = a.spline_repairs;
  json["start_exact_override"] = a.start_exact_override;
  json["goal_exact_override"] = a.goal_exact_override;
  json["validation"] = ReportJson(a.validation);
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index k = 0; k < a.X.cols(); ++k) {
    const Eigen::VectorXd column = a.X.col(k);
    rows.push_back(std::vector<double>(column.data(), column.data() + column.size()));
  }
  json["trajectory"] = {{"joint_names", dofs}, {"dt", a.dt}, {"positions", rows}};
  out << json.dump(2) << "\n";
  if (success) *success = a.status == v1::SUCCESS;
  return absl::OkStatus();
}

absl::Status ValidateCommandRun(Client& client, const ValidateCommand& command, std::ostream& out,
                                bool* valid) {
  std::ifstream in(command.trajectory_file);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", command.trajectory_file, "'"));
  nlohmann::json file = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (file.is_discarded())
    return absl::InvalidArgumentError(absl::StrCat("'", command.trajectory_file, "' is not JSON"));
  const nlohmann::json& t = file.contains("trajectory") ? file["trajectory"] : file;
  v1::ValidateRequest request;
  auto* trajectory = request.add_trajectories();
  try {
    for (const auto& name : t.at("joint_names"))
      trajectory->add_joint_names(name.get<std::string>());
    trajectory->set_dt(t.at("dt").get<double>());
    const auto& positions = t.at("positions");
    trajectory->set_num_waypoints(positions.size());
    for (const auto& row : positions) {
      for (const auto& v : row) trajectory->add_positions(v.get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", command.trajectory_file,
                     "': expected {joint_names, dt, positions: [[...]]}: ", e.what()));
  }
  auto vkc = BuildVkcOnServer(client, command.vkc);
  if (!vkc.ok()) return vkc.status();
  auto scene_id = LoadSceneOnServer(client, command.scene_file);
  if (!scene_id.ok()) return scene_id.status();
  request.set_vkc_id(vkc->vkc.vkc_id);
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

absl::Status BuildVkcCommand(Client& client, const VkcSource& source, std::ostream& out) {
  AUTOMOMA_ASSIGN_OR_RETURN(const ServerVkc vkc, BuildVkcOnServer(client, source));
  nlohmann::json json;
  json["vkc_id"] = vkc.vkc.vkc_id;
  json["robot_id"] = vkc.robot.robot_id();
  json["object_id"] = vkc.object.object_id();
  json["grasp"] = {{"index", vkc.grasp_index},
                   {"name", vkc.grasp_index < static_cast<uint32_t>(vkc.object.grasps_size())
                                ? vkc.object.grasps(vkc.grasp_index).name()
                                : std::string()}};
  json["dof_names"] = vkc.vkc.dof_names;
  json["num_base_dofs"] = vkc.vkc.num_base_dofs;
  json["num_arm_dofs"] = vkc.vkc.num_arm_dofs;
  json["num_object_dofs"] = vkc.vkc.num_object_dofs;
  json["object_dof_sign"] = vkc.vkc.object_dof_sign;
  json["cache_hit"] = vkc.vkc.cache_hit;
  out << json.dump(2) << "\n";
  return absl::OkStatus();
}

absl::Status ForwardKinematicsOnServer(Client& client, const FkCommand& command,
                                       std::ostream& out) {
  if (command.robot_file.empty())
    return absl::InvalidArgumentError("fk --server needs a robot config YAML or URDF");
  std::map<std::string, double> values;
  AUTOMOMA_RETURN_IF_ERROR(ParseJointAssignments(command.joints, values));
  AUTOMOMA_ASSIGN_OR_RETURN(const v1::LoadRobotResponse robot,
                            client.LoadRobot(Absolute(command.robot_file)));
  const std::vector<std::string> dofs(robot.dof_names().begin(), robot.dof_names().end());
  if (robot.lower_limits_size() != robot.dof_names_size() ||
      robot.upper_limits_size() != robot.dof_names_size()) {
    return absl::InternalError(absl::StrCat("LoadRobot answered ", robot.dof_names_size(),
                                            " DoF but ", robot.lower_limits_size(), "/",
                                            robot.upper_limits_size(), " limits"));
  }
  // The model's name, as the local command prints it: the cache entry's name.
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<CacheEntryInfo> entries, client.ListCache("robot"));
  std::string name;
  for (const CacheEntryInfo& entry : entries) {
    if (entry.id == robot.robot_id()) name = entry.name;
  }
  // Neutral state: 0 clamped to [lower, upper], as NeutralConfiguration().
  Eigen::VectorXd q(dofs.size());
  for (size_t i = 0; i < dofs.size(); ++i)
    q[i] = std::clamp(0.0, robot.lower_limits(i), robot.upper_limits(i));
  for (const auto& [joint, value] : values) {
    const auto it = std::find(dofs.begin(), dofs.end(), joint);
    if (it == dofs.end())
      return absl::InvalidArgumentError(
          absl::StrCat("'", joint, "' is not a degree of freedom of ", name));
    q[it - dofs.begin()] = value;
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<LinkPoseMap> poses,
                            client.ForwardKinematics(robot.robot_id(), dofs, {q}, command.links));
  nlohmann::json json;
  json["model"] = name;
  json["model_id"] = robot.robot_id();
  for (size_t i = 0; i < dofs.size(); ++i) json["joints"][dofs[i]] = q[i];
  for (const auto& [link, X] : poses.at(0)) {
    const Eigen::Quaterniond quat(X.linear());
    json["links"][link] = {
        {"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
        {"orientation_wxyz", {quat.w(), quat.x(), quat.y(), quat.z()}}};
  }
  out << json.dump(2) << "\n";
  return absl::OkStatus();
}

}  // namespace automoma::cli
