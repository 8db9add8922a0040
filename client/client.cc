#include "client/client.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace automoma {

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

namespace {

absl::StatusOr<std::string> ReadText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    return absl::NotFoundError(
        absl::StrCat("cannot read ", what, " '", path, "': ", std::strerror(errno)));
  }
  return text.str();
}

}  // namespace

absl::StatusOr<ClientTlsOptions> LoadClientTls(const std::string& ca_file,
                                               const std::string& cert_file,
                                               const std::string& key_file,
                                               const std::string& server_name) {
  if (cert_file.empty() != key_file.empty()) {
    return absl::InvalidArgumentError(
        "a client certificate and its key go together (--tls-cert with --tls-key)");
  }
  ClientTlsOptions tls;
  tls.enabled = true;
  tls.server_name = server_name;
  if (!ca_file.empty()) {
    auto ca = ReadText(ca_file, "TLS CA file");
    if (!ca.ok()) return ca.status();
    tls.root_certs_pem = *std::move(ca);
  }
  if (!cert_file.empty()) {
    auto cert = ReadText(cert_file, "TLS client certificate");
    if (!cert.ok()) return cert.status();
    auto key = ReadText(key_file, "TLS client key");
    if (!key.ok()) return key.status();
    tls.cert_chain_pem = *std::move(cert);
    tls.private_key_pem = *std::move(key);
  }
  return tls;
}

double RetryDelaySeconds(double backoff_s,
                         const std::multimap<grpc::string_ref, grpc::string_ref>& trailers,
                         double max_s) {
  double wait_s = backoff_s;
  const auto pushback = trailers.find("grpc-retry-pushback-ms");
  if (pushback != trailers.end()) {
    int64_t ms = 0;
    const std::string text(pushback->second.data(), pushback->second.size());
    if (absl::SimpleAtoi(text, &ms) && ms >= 0) wait_s = static_cast<double>(ms) / 1000.0;
  }
  return std::min(wait_s, max_s);
}

absl::StatusOr<std::string> LoadBearerToken(const std::string& path) {
  auto text = ReadText(path, "token file");
  if (!text.ok()) return text.status();
  std::istringstream lines(*text);
  for (std::string line; std::getline(lines, line);) {
    const std::string token(absl::StripAsciiWhitespace(line));
    if (!token.empty() && token.front() != '#') return token;
  }
  return absl::InvalidArgumentError(absl::StrCat("token file '", path, "' has no token"));
}

void Client::PrepareContext(grpc::ClientContext& context, double deadline_s) const {
  if (deadline_s > 0) {
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(deadline_s)));
  }
  if (!options_.bearer_token.empty()) {
    context.AddMetadata("authorization", "Bearer " + options_.bearer_token);
  }
}

Client::Client(ClientOptions options) : options_(std::move(options)) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options_.max_message_bytes);
  args.SetMaxSendMessageSize(options_.max_message_bytes);
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (options_.tls.enabled) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options_.tls.root_certs_pem;
    ssl.pem_cert_chain = options_.tls.cert_chain_pem;
    ssl.pem_private_key = options_.tls.private_key_pem;
    credentials = grpc::SslCredentials(ssl);
    if (!options_.tls.server_name.empty()) {
      args.SetSslTargetNameOverride(options_.tls.server_name);
    }
  }
  channel_ = grpc::CreateCustomChannel(options_.address, credentials, args);
  planner_ = v1::Planner::NewStub(channel_);
  health_ = grpc::health::v1::Health::NewStub(channel_);
}

absl::StatusOr<v1::ServerInfo> Client::GetServerInfo() {
  return Call(*planner_, &v1::Planner::Stub::GetServerInfo, v1::GetServerInfoRequest());
}

absl::StatusOr<v1::DatasetProgress> Client::GenerateDataset(
    const std::string& job_path, const std::string& output_dir, bool resume, uint64_t seed,
    const std::function<void(const v1::DatasetProgress&)>& on_progress, double deadline_s) {
  v1::GenerateDatasetRequest request;
  request.mutable_job()->set_path(job_path);
  request.set_output_dir(output_dir);
  request.set_resume(resume);
  request.set_seed(seed);
  grpc::ClientContext context;
  PrepareContext(context, deadline_s);
  std::unique_ptr<grpc::ClientReader<v1::DatasetProgress>> reader =
      planner_->GenerateDataset(&context, request);
  v1::DatasetProgress message, last;
  bool finished = false;
  while (reader->Read(&message)) {
    if (on_progress) on_progress(message);
    finished = finished || message.finished();
    last = message;
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) return FromGrpcStatus(status);
  if (!finished)
    return absl::InternalError("GenerateDataset ended without a final progress message");
  return last;
}

absl::StatusOr<HealthState> Client::CheckHealth(const std::string& service) {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  auto response = Call(*health_, &grpc::health::v1::Health::Stub::Check, request);
  if (!response.ok()) {
    if (response.status().code() == absl::StatusCode::kNotFound)
      return HealthState::kServiceUnknown;
    return response.status();
  }
  return response->status() == grpc::health::v1::HealthCheckResponse::SERVING
             ? HealthState::kServing
             : HealthState::kNotServing;
}

absl::StatusOr<v1::LoadRobotResponse> Client::LoadRobot(const std::string& server_path) {
  v1::LoadRobotRequest request;
  request.mutable_config()->set_path(server_path);
  return Call(*planner_, &v1::Planner::Stub::LoadRobot, request);
}

namespace {

v1::AssetSource InlineToWire(const InlineAsset& asset) {
  v1::AssetSource source;
  source.set_inline_text(asset.text);
  for (const auto& [name, dir] : asset.package_roots) (*source.mutable_package_roots())[name] = dir;
  return source;
}

}  // namespace

absl::StatusOr<v1::LoadRobotResponse> Client::LoadRobot(const InlineAsset& config) {
  v1::LoadRobotRequest request;
  *request.mutable_config() = InlineToWire(config);
  return Call(*planner_, &v1::Planner::Stub::LoadRobot, request);
}

absl::StatusOr<v1::LoadObjectResponse> Client::LoadObject(const std::string& server_path) {
  v1::LoadObjectRequest request;
  request.mutable_config()->set_path(server_path);
  return Call(*planner_, &v1::Planner::Stub::LoadObject, request);
}

absl::StatusOr<v1::LoadObjectResponse> Client::LoadObject(const InlineAsset& config) {
  v1::LoadObjectRequest request;
  *request.mutable_config() = InlineToWire(config);
  return Call(*planner_, &v1::Planner::Stub::LoadObject, request);
}

absl::StatusOr<v1::LoadSceneResponse> Client::LoadScene(const std::string& server_path,
                                                        double esdf_resolution) {
  v1::LoadSceneRequest request;
  request.mutable_scene()->set_path(server_path);
  request.set_esdf_resolution(esdf_resolution);
  return Call(*planner_, &v1::Planner::Stub::LoadScene, request);
}

absl::StatusOr<v1::LoadSceneResponse> Client::LoadScene(const InlineAsset& scene,
                                                        double esdf_resolution) {
  v1::LoadSceneRequest request;
  *request.mutable_scene() = InlineToWire(scene);
  request.set_esdf_resolution(esdf_resolution);
  return Call(*planner_, &v1::Planner::Stub::LoadScene, request);
}

v1::Pose PoseToWire(const Eigen::Isometry3d& X_AB) {
  v1::Pose pose;
  const Eigen::Vector3d p = X_AB.translation();
  pose.mutable_position()->set_x(p.x());
  pose.mutable_position()->set_y(p.y());
  pose.mutable_position()->set_z(p.z());
  Eigen::Quaterniond q(X_AB.linear());
  if (q.w() < 0) q.coeffs() *= -1;  // q and -q are the same rotation; w >= 0 is canonical
  pose.mutable_orientation()->set_w(q.w());
  pose.mutable_orientation()->set_x(q.x());
  pose.mutable_orientation()->set_y(q.y());
  pose.mutable_orientation()->set_z(q.z());
  return pose;
}

absl::StatusOr<Eigen::Isometry3d> PoseFromWire(const v1::Pose& pose) {
  const Eigen::Vector3d p(pose.position().x(), pose.position().y(), pose.position().z());
  if (!p.allFinite()) return absl::InvalidArgumentError("pose position has a non-finite component");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  if (pose.has_orientation()) {
    const v1::Quaternion& o = pose.orientation();
    const Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
    if (!q.coeffs().allFinite())
      return absl::InvalidArgumentError("pose orientation has a non-finite component");
    if (q.norm() < 0.9 || q.norm() > 1.1) {
      return absl::InvalidArgumentError(absl::StrCat("pose orientation (w, x, y, z) has norm ",
                                                     q.norm(), "; expected a unit quaternion"));
    }
    X.linear() = q.normalized().toRotationMatrix();
  }
  return X;
}

absl::StatusOr<uint32_t> GraspIndex(const v1::LoadObjectResponse& object, const std::string& name) {
  std::string names;
  for (int i = 0; i < object.grasps_size(); ++i) {
    if (object.grasps(i).name() == name) return static_cast<uint32_t>(i);
    absl::StrAppend(&names, i == 0 ? "" : ", ", object.grasps(i).name());
  }
  return absl::NotFoundError(absl::StrCat("object ", object.object_id(), " has no grasp '", name,
                                          "' (it has: ", names.empty() ? "none" : names, ")"));
}

absl::StatusOr<VkcInfo> Client::BuildVkc(const VkcSpec& spec) {
  v1::BuildVkcRequest request;
  request.set_robot_id(spec.robot_id);
  request.set_object_id(spec.object_id);
  if (spec.grasp_pose) {
    v1::Grasp* grasp = request.mutable_grasp_pose();
    grasp->set_name(spec.grasp_pose->name);
    grasp->set_link(spec.grasp_pose->link);
    *grasp->mutable_x_hg() = PoseToWire(spec.grasp_pose->X_HG);
  } else {
    request.set_grasp_index(spec.grasp_index);
  }
  *request.mutable_x_wo() = PoseToWire(spec.X_WO);
  for (const auto& [name, value] : spec.object_state) {
    request.mutable_object_state()->add_names(name);
    request.mutable_object_state()->add_values(value);
  }
  for (const auto& joint : spec.task_joints) request.add_task_joints(joint);
  request.set_constraint(spec.constraint);
  auto response = Call(*planner_, &v1::Planner::Stub::BuildVkc, request);
  if (!response.ok()) return response.status();
  VkcInfo info;
  info.vkc_id = response->vkc_id();
  info.dof_names.assign(response->dof_names().begin(), response->dof_names().end());
  info.num_base_dofs = static_cast<int>(response->num_base_dofs());
  info.num_arm_dofs = static_cast<int>(response->num_arm_dofs());
  info.num_object_dofs = static_cast<int>(response->num_object_dofs());
  info.object_dof_sign.assign(response->object_dof_sign().begin(),
                              response->object_dof_sign().end());
  info.cache_hit = response->cache_hit();
  return info;
}

absl::StatusOr<v1::ForwardKinematicsRequest> MakeForwardKinematicsRequest(
    const std::string& model_id, const std::vector<std::string>& dof_names,
    const std::vector<Eigen::VectorXd>& states, const std::vector<std::string>& links) {
  v1::ForwardKinematicsRequest request;
  request.set_model_id(model_id);
  for (size_t k = 0; k < states.size(); ++k) {
    if (states[k].size() != static_cast<Eigen::Index>(dof_names.size())) {
      return absl::InvalidArgumentError(absl::StrCat("states[", k, "] has ", states[k].size(),
                                                     " values; dof_names has ", dof_names.size()));
    }
    v1::JointVector* configuration = request.add_configurations();
    for (size_t i = 0; i < dof_names.size(); ++i) {
      configuration->add_names(dof_names[i]);
      configuration->add_values(states[k][i]);
    }
  }
  for (const auto& link : links) request.add_links(link);
  return request;
}

absl::StatusOr<std::vector<LinkPoseMap>> LinkPosesFromWire(
    const v1::ForwardKinematicsResponse& response, size_t num_states) {
  if (static_cast<size_t>(response.results_size()) != num_states) {
    return absl::InvalidArgumentError(absl::StrCat("ForwardKinematics answered ",
                                                   response.results_size(), " configurations for ",
                                                   num_states));
  }
  std::vector<LinkPoseMap> poses(num_states);
  for (size_t k = 0; k < num_states; ++k) {
    for (const v1::FramedPose& framed : response.results(k).poses()) {
      auto X = PoseFromWire(framed.pose());
      if (!X.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("results[", k, "] pose of '", framed.frame(),
                                                       "': ", X.status().message()));
      }
      poses[k][framed.frame()] = *X;
    }
  }
  return poses;
}

absl::StatusOr<std::vector<LinkPoseMap>> Client::ForwardKinematics(
    const std::string& model_id, const std::vector<std::string>& dof_names,
    const std::vector<Eigen::VectorXd>& states, const std::vector<std::string>& links) {
  auto request = MakeForwardKinematicsRequest(model_id, dof_names, states, links);
  if (!request.ok()) return request.status();
  auto response = Call(*planner_, &v1::Planner::Stub::ForwardKinematics, *request);
  if (!response.ok()) return response.status();
  return LinkPosesFromWire(*response, states.size());
}

absl::StatusOr<std::vector<CacheEntryInfo>> Client::ListCache(const std::string& kind) {
  v1::ListCacheRequest request;
  request.set_kind(kind);
  auto response = Call(*planner_, &v1::Planner::Stub::ListCache, request);
  if (!response.ok()) return response.status();
  std::vector<CacheEntryInfo> entries;
  for (const v1::CacheEntry& e : response->entries()) {
    entries.push_back({.id = e.id(),
                       .kind = e.kind(),
                       .name = e.name(),
                       .bytes = e.bytes(),
                       .in_use = e.in_use(),
                       .last_used_s_ago = e.last_used_s_ago(),
                       .hits = e.hits()});
  }
  return entries;
}

namespace {

absl::StatusOr<EvictResult> EvictResultFromWire(const absl::StatusOr<v1::EvictResponse>& response) {
  if (!response.ok()) return response.status();
  return EvictResult{{response->evicted().begin(), response->evicted().end()},
                     {response->in_use().begin(), response->in_use().end()}};
}

}  // namespace

absl::StatusOr<EvictResult> Client::Evict(const std::vector<std::string>& ids) {
  if (ids.empty())
    return absl::InvalidArgumentError("Evict needs at least one id (EvictAll evicts everything)");
  v1::EvictRequest request;
  for (const auto& id : ids) request.add_ids(id);
  return EvictResultFromWire(Call(*planner_, &v1::Planner::Stub::Evict, request));
}

absl::StatusOr<EvictResult> Client::EvictAll() {
  v1::EvictRequest request;
  request.set_all(true);
  return EvictResultFromWire(Call(*planner_, &v1::Planner::Stub::Evict, request));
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
      *target->mutable_pose() = PoseToWire(*spec.X_WL);
    } else if (!spec.object_state.empty()) {
      for (const auto& [name, value] : spec.object_state) {
        goal->mutable_object_state()->add_names(name);
        goal->mutable_object_state()->add_values(value);
      }
    }
    for (double m : spec.axis_mask) goal->add_axis_mask(m);
    for (size_t k = 0; k < spec.seeds.size(); ++k) {
      if (spec.seeds[k].size() != static_cast<Eigen::Index>(dof_names.size())) {
        return absl::InvalidArgumentError(
            absl::StrCat("goals[", g, "].seeds[", k, "] has ", spec.seeds[k].size(),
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
      for (int i = 0; i < joints.names_size() && i < joints.values_size(); ++i)
        by_name[joints.names(i)] = joints.values(i);
      Eigen::VectorXd q(dof_names.size());
      for (size_t i = 0; i < dof_names.size(); ++i) {
        auto it = by_name.find(dof_names[i]);
        if (it == by_name.end()) {
          return absl::InvalidArgumentError(absl::StrCat(
              "results[", g, "].solutions[", k, "] has no value for '", dof_names[i], "'"));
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

v1::Trajectory TrajectoryToWire(const Eigen::MatrixXd& X, double dt,
                                const std::vector<std::string>& dof_names) {
  v1::Trajectory t;
  for (const auto& name : dof_names) t.add_joint_names(name);
  t.set_num_waypoints(X.cols());
  t.set_dt(dt);
  for (Eigen::Index k = 0; k < X.cols(); ++k) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) t.add_positions(X(i, k));
  }
  return t;
}

absl::StatusOr<Eigen::MatrixXd> TrajectoryFromWire(const v1::Trajectory& t,
                                                   const std::vector<std::string>& dof_names) {
  const int n = t.joint_names_size();
  if (static_cast<int64_t>(t.positions_size()) != static_cast<int64_t>(n) * t.num_waypoints()) {
    return absl::InvalidArgumentError(absl::StrCat("trajectory has ", t.positions_size(),
                                                   " positions for ", t.num_waypoints(),
                                                   " waypoints × ", n, " joints"));
  }
  Eigen::MatrixXd X(dof_names.size(), t.num_waypoints());
  for (size_t i = 0; i < dof_names.size(); ++i) {
    int column = -1;
    for (int c = 0; c < n; ++c) {
      if (t.joint_names(c) == dof_names[i]) column = c;
    }
    if (column < 0)
      return absl::InvalidArgumentError(
          absl::StrCat("trajectory has no joint '", dof_names[i], "'"));
    for (uint32_t k = 0; k < t.num_waypoints(); ++k) X(i, k) = t.positions(k * n + column);
  }
  return X;
}

namespace {

void JointsToWire(const std::map<std::string, double>& values, v1::JointVector* out) {
  for (const auto& [name, value] : values) {
    out->add_names(name);
    out->add_values(value);
  }
}

absl::Status StateToWire(const Eigen::VectorXd& x, const std::vector<std::string>& dof_names,
                         v1::JointVector* out, const std::string& field) {
  if (x.size() != static_cast<Eigen::Index>(dof_names.size())) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " has ", x.size(), " values; dof_names has ", dof_names.size()));
  }
  for (size_t i = 0; i < dof_names.size(); ++i) {
    out->add_names(dof_names[i]);
    out->add_values(x[i]);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<PlanAnswer>> PlanAnswersFromWire(
    const v1::PlanResponse& response, const std::vector<std::string>& dof_names) {
  std::vector<PlanAnswer> answers;
  for (const v1::PlanResult& r : response.results()) {
    PlanAnswer a;
    a.status = r.status();
    a.dt = r.trajectory().dt();
    a.validation = r.validation();
    a.plan_time_s = r.plan_time_s();
    a.message = r.message();
    a.source = r.source();
    a.spline_repairs = static_cast<int>(r.spline_repairs());
    a.start_exact_override = r.start_exact_override();
    a.goal_exact_override = r.goal_exact_override();
    if (r.trajectory().num_waypoints() > 0) {
      auto X = TrajectoryFromWire(r.trajectory(), dof_names);
      if (!X.ok()) return X.status();
      a.X = *std::move(X);
    }
    answers.push_back(std::move(a));
  }
  return answers;
}

absl::StatusOr<std::vector<PlanAnswer>> Client::Plan(const std::string& vkc_id,
                                                     const std::vector<std::string>& dof_names,
                                                     const std::vector<PlanItemSpec>& items,
                                                     const v1::PlanOptions& options) {
  v1::PlanRequest request;
  request.set_vkc_id(vkc_id);
  *request.mutable_options() = options;
  for (size_t i = 0; i < items.size(); ++i) {
    const PlanItemSpec& spec = items[i];
    v1::PlanItem* item = request.add_items();
    if (spec.start_state) {
      auto s = StateToWire(*spec.start_state, dof_names, item->mutable_start_state(),
                           absl::StrCat("items[", i, "].start_state"));
      if (!s.ok()) return s;
    } else if (!spec.start_object.empty()) {
      JointsToWire(spec.start_object, item->mutable_start_object());
    }
    if (spec.goal_state) {
      auto s = StateToWire(*spec.goal_state, dof_names, item->mutable_goal_state(),
                           absl::StrCat("items[", i, "].goal_state"));
      if (!s.ok()) return s;
    } else if (spec.goal_object_pose) {
      *item->mutable_goal_object_pose()->mutable_pose() = PoseToWire(*spec.goal_object_pose);
    } else if (!spec.goal_object.empty()) {
      JointsToWire(spec.goal_object, item->mutable_goal_object());
    }
    if (spec.initial_trajectory) {
      if (spec.initial_trajectory->rows() != static_cast<int>(dof_names.size())) {
        return absl::InvalidArgumentError(
            absl::StrCat("items[", i, "].initial_trajectory has ", spec.initial_trajectory->rows(),
                         " rows; expected ", dof_names.size(), " (dof_names)"));
      }
      *item->mutable_initial_trajectory() =
          TrajectoryToWire(*spec.initial_trajectory, 1.0, dof_names);
    }
  }
  auto response = Call(*planner_, &v1::Planner::Stub::Plan, request);
  if (!response.ok()) return response.status();
  return PlanAnswersFromWire(*response, dof_names);
}

absl::StatusOr<std::vector<PlanAnswer>> Client::PlanMotion(
    const std::string& robot_id, const std::vector<std::string>& dof_names,
    const std::vector<MotionItemSpec>& items, const v1::PlanOptions& options) {
  v1::PlanMotionRequest request;
  request.set_robot_id(robot_id);
  *request.mutable_options() = options;
  for (size_t i = 0; i < items.size(); ++i) {
    const MotionItemSpec& spec = items[i];
    const std::string field = absl::StrCat("items[", i, "]");
    v1::MotionItem* item = request.add_items();
    auto s = StateToWire(spec.start, dof_names, item->mutable_start(), field + ".start");
    if (!s.ok()) return s;
    const int goals =
        spec.goal_joints.has_value() + spec.goal_X_WL.has_value() + spec.goal_grasp.has_value();
    if (goals != 1) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, " has ", goals, " goals; set exactly one of goal_joints, goal_X_WL, goal_grasp"));
    }
    v1::MotionGoal* goal = item->mutable_goal();
    if (spec.goal_joints) {
      s = StateToWire(*spec.goal_joints, dof_names, goal->mutable_joints(), field + ".goal_joints");
      if (!s.ok()) return s;
    } else if (spec.goal_X_WL) {
      v1::FramedPose* pose = goal->mutable_link_pose();
      pose->set_frame(spec.goal_link);
      pose->set_parent_frame("world");
      *pose->mutable_pose() = PoseToWire(*spec.goal_X_WL);
    } else {
      const MotionGraspSpec& g = *spec.goal_grasp;
      v1::GraspGoal* grasp = goal->mutable_grasp();
      grasp->set_object_id(g.object_id);
      if (g.X_HG) {
        grasp->mutable_grasp_pose()->set_link(g.grasp_link);
        *grasp->mutable_grasp_pose()->mutable_x_hg() = PoseToWire(*g.X_HG);
      } else {
        grasp->set_grasp_index(static_cast<uint32_t>(std::max(g.grasp_index.value_or(0), 0)));
      }
      *grasp->mutable_x_wo() = PoseToWire(g.X_WO);
      JointsToWire(g.object_state, grasp->mutable_object_state());
      grasp->set_pre_grasp_distance(g.pre_grasp_distance);
    }
    for (const double m : spec.axis_mask) goal->add_axis_mask(m);
    if (spec.initial_trajectory) {
      if (spec.initial_trajectory->rows() != static_cast<int>(dof_names.size())) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".initial_trajectory has ", spec.initial_trajectory->rows(),
                         " rows; expected ", dof_names.size(), " (dof_names)"));
      }
      *item->mutable_initial_trajectory() =
          TrajectoryToWire(*spec.initial_trajectory, 1.0, dof_names);
    }
  }
  auto response = Call(*planner_, &v1::Planner::Stub::PlanMotion, request);
  if (!response.ok()) return response.status();
  return PlanAnswersFromWire(*response, dof_names);
}

absl::StatusOr<std::vector<v1::ValidationReport>> Client::Validate(
    const std::string& vkc_id, const std::vector<std::string>& dof_names,
    const std::vector<TrajectorySpec>& trajectories, const v1::ValidationOptions& options,
    const std::string& scene_id) {
  v1::ValidateRequest request;
  request.set_vkc_id(vkc_id);
  request.set_scene_id(scene_id);
  *request.mutable_options() = options;
  for (const TrajectorySpec& t : trajectories)
    *request.add_trajectories() = TrajectoryToWire(t.X, t.dt, dof_names);
  auto response = Call(*planner_, &v1::Planner::Stub::Validate, request);
  if (!response.ok()) return response.status();
  return std::vector<v1::ValidationReport>(response->reports().begin(), response->reports().end());
}

}  // namespace automoma
