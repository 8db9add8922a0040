#include "client/client.h"

#include "absl/strings/str_cat.h"

namespace automoma {

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

Client::Client(ClientOptions options) : options_(std::move(options)) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options_.max_message_bytes);
  args.SetMaxSendMessageSize(options_.max_message_bytes);
  channel_ = grpc::CreateCustomChannel(options_.address, grpc::InsecureChannelCredentials(), args);
  planner_ = v1::Planner::NewStub(channel_);
  health_ = grpc::health::v1::Health::NewStub(channel_);
}

absl::StatusOr<v1::ServerInfo> Client::GetServerInfo() {
  return Call(*planner_, &v1::Planner::Stub::GetServerInfo, v1::GetServerInfoRequest());
}

absl::StatusOr<HealthState> Client::CheckHealth(const std::string& service) {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  auto response = Call(*health_, &grpc::health::v1::Health::Stub::Check, request);
  if (!response.ok()) {
    if (response.status().code() == absl::StatusCode::kNotFound) return HealthState::kServiceUnknown;
    return response.status();
  }
  return response->status() == grpc::health::v1::HealthCheckResponse::SERVING ? HealthState::kServing
                                                                               : HealthState::kNotServing;
}

absl::StatusOr<v1::LoadRobotResponse> Client::LoadRobot(const std::string& server_path) {
  v1::LoadRobotRequest request;
  request.mutable_config()->set_path(server_path);
  return Call(*planner_, &v1::Planner::Stub::LoadRobot, request);
}

absl::StatusOr<v1::SolveIkRequest> MakeSolveIkRequest(const std::string& model_id,
                                                      const std::vector<std::string>& dof_names,
                                                      const std::vector<IkGoalSpec>& goals,
                                                      const v1::IkOptions& options) {
  v1::SolveIkRequest request;
  request.set_model_id(model_id);
  *request.mutable_options() = options;
  for (size_t g = 0; g < goals.size(); ++g) {
    const IkGoalSpec& spec = goals[g];
    v1::IkGoal* goal = request.add_goals();
    if (spec.X_WL) {
      v1::FramedPose* target = goal->mutable_link_pose();
      target->set_frame(spec.link);
      target->set_parent_frame("world");
      const Eigen::Vector3d p = spec.X_WL->translation();
      target->mutable_pose()->mutable_position()->set_x(p.x());
      target->mutable_pose()->mutable_position()->set_y(p.y());
      target->mutable_pose()->mutable_position()->set_z(p.z());
      const Eigen::Quaterniond q(spec.X_WL->linear());
      target->mutable_pose()->mutable_orientation()->set_w(q.w());
      target->mutable_pose()->mutable_orientation()->set_x(q.x());
      target->mutable_pose()->mutable_orientation()->set_y(q.y());
      target->mutable_pose()->mutable_orientation()->set_z(q.z());
    } else if (!spec.object_state.empty()) {
      for (const auto& [name, value] : spec.object_state) {
        goal->mutable_object_state()->add_names(name);
        goal->mutable_object_state()->add_values(value);
      }
    }
    for (double m : spec.axis_mask) goal->add_axis_mask(m);
    for (size_t k = 0; k < spec.seeds.size(); ++k) {
      if (spec.seeds[k].size() != static_cast<Eigen::Index>(dof_names.size())) {
        return absl::InvalidArgumentError(absl::StrCat("goals[", g, "].seeds[", k, "] has ", spec.seeds[k].size(),
                                                       " values; dof_names has ", dof_names.size()));
      }
      v1::JointVector* seed = goal->add_seeds();
      for (size_t i = 0; i < dof_names.size(); ++i) {
        seed->add_names(dof_names[i]);
        seed->add_values(spec.seeds[k][i]);
      }
    }
  }
  return request;
}

absl::StatusOr<std::vector<IkAnswer>> IkAnswersFromWire(const v1::SolveIkResponse& response,
                                                        const std::vector<std::string>& dof_names) {
  std::vector<IkAnswer> answers;
  for (int g = 0; g < response.results_size(); ++g) {
    const v1::IkResult& r = response.results(g);
    IkAnswer a;
    a.status = r.status();
    a.solve_time_s = r.solve_time_s();
    a.message = r.message();
    for (int k = 0; k < r.solutions_size(); ++k) {
      const v1::JointVector& joints = r.solutions(k);
      std::map<std::string, double> by_name;
      for (int i = 0; i < joints.names_size() && i < joints.values_size(); ++i) by_name[joints.names(i)] = joints.values(i);
      Eigen::VectorXd q(dof_names.size());
      for (size_t i = 0; i < dof_names.size(); ++i) {
        auto it = by_name.find(dof_names[i]);
        if (it == by_name.end()) {
          return absl::InvalidArgumentError(
              absl::StrCat("results[", g, "].solutions[", k, "] has no value for '", dof_names[i], "'"));
        }
        q[i] = it->second;
      }
      a.solutions.push_back(std::move(q));
      a.position_errors.push_back(k < r.position_errors_size() ? r.position_errors(k) : 0.0);
      a.rotation_errors.push_back(k < r.rotation_errors_size() ? r.rotation_errors(k) : 0.0);
    }
    answers.push_back(std::move(a));
  }
  return answers;
}

absl::StatusOr<std::vector<IkAnswer>> Client::SolveIk(const std::string& model_id,
                                                      const std::vector<std::string>& dof_names,
                                                      const std::vector<IkGoalSpec>& goals,
                                                      const v1::IkOptions& options) {
  auto request = MakeSolveIkRequest(model_id, dof_names, goals, options);
  if (!request.ok()) return request.status();
  auto response = Call(*planner_, &v1::Planner::Stub::SolveIk, *request);
  if (!response.ok()) return response.status();
  return IkAnswersFromWire(*response, dof_names);
}

}  // namespace automoma
