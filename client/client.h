#pragma once
// automoma::Client — typed C++ access to the planning service.
//
//   automoma::Client client({.address = "127.0.0.1:50051"});
//   absl::StatusOr<automoma::v1::ServerInfo> info = client.GetServerInfo();
//
// Every call has a deadline (options.deadline_s unless given) and is retried
// with exponential backoff on UNAVAILABLE only (the one code that says "try
// again"); every other failure comes back at once as an absl::Status with the
// server's code and message.

#include <grpcpp/grpcpp.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "automoma/v1/planner.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace automoma {

/// TLS of the channel, as PEM text (LoadClientTls reads the files).
struct ClientTlsOptions {
  bool enabled = false;
  std::string root_certs_pem{};   // CA that signed the server's certificate ("" = system roots)
  std::string cert_chain_pem{};   // client certificate, for a server that wants mTLS
  std::string private_key_pem{};  // its key
  std::string server_name{};      // name checked against the certificate ("" = address host)
};

struct ClientOptions {
  std::string address = "127.0.0.1:50051";
  double deadline_s = 30.0;         // per call
  int max_attempts = 4;             // 1 = no retries
  double initial_backoff_s = 0.05;  // doubled after each UNAVAILABLE
  int max_message_bytes = 64 << 20;
  ClientTlsOptions tls{};
  /// Sent as "authorization: Bearer <token>" on every call ("" = none). Per
  /// call, not as channel call credentials: gRPC drops those on a plaintext
  /// channel, and a loopback server may take tokens without TLS.
  std::string bearer_token{};
};

/// TLS options from PEM files: `ca_file` ("" = system roots), and for mTLS
/// `cert_file` and `key_file` (both or neither). NOT_FOUND names an
/// unreadable file; INVALID_ARGUMENT a cert without a key.
absl::StatusOr<ClientTlsOptions> LoadClientTls(const std::string& ca_file,
                                               const std::string& cert_file,
                                               const std::string& key_file,
                                               const std::string& server_name = "");
/// The first token of a token file (one per line, '#' comments and blank
/// lines ignored, as the server's). NOT_FOUND / INVALID_ARGUMENT (no token).
absl::StatusOr<std::string> LoadBearerToken(const std::string& path);

/// The wait before retrying a call that failed UNAVAILABLE: the server's
/// `grpc-retry-pushback-ms` trailer when it sent one (an overloaded server
/// says how long to stay away), else `backoff_s`; at most `max_s`. A
/// negative or malformed pushback is ignored.
double RetryDelaySeconds(double backoff_s,
                         const std::multimap<grpc::string_ref, grpc::string_ref>& trailers,
                         double max_s = 10.0);

enum class HealthState { kServing, kNotServing, kServiceUnknown };

/// One IK goal: the pose X_WL of `link` in world (empty link = the robot's
/// end effector), or, on a VKC, the object's joints at `object_state`
/// (original object convention) with the chain closed.
struct IkGoalSpec {
  std::string link{};
  std::optional<Eigen::Isometry3d> X_WL{};
  std::map<std::string, double> object_state{};
  std::vector<double> axis_mask{};       // (x, y, z, rx, ry, rz) of 0/1; empty = all six
  std::vector<Eigen::VectorXd> seeds{};  // in the `dof_names` order given to SolveIk
};

/// One Plan item: a start and a goal, each either an object state
/// (original object convention, by joint name) or a full VKC state (in the
/// `dof_names` order given to Plan).
struct PlanItemSpec {
  std::map<std::string, double> start_object{};
  std::optional<Eigen::VectorXd> start_state{};
  std::map<std::string, double> goal_object{};
  std::optional<Eigen::VectorXd> goal_state{};
  /// World pose of the object's world-fixed link at the goal, on a VKC
  /// built with constraint planar (push) or free (carry); without a start
  /// the object starts at the VKC's placement.
  std::optional<Eigen::Isometry3d> goal_object_pose{};
  /// Warm start: n × T (T = the options' num_waypoints) in `dof_names` order.
  std::optional<Eigen::MatrixXd> initial_trajectory{};
};

/// One item's plan; X is n × T in the `dof_names` order, spaced dt (s).
struct PlanAnswer {
  v1::ItemStatus status = v1::ITEM_STATUS_UNSPECIFIED;
  Eigen::MatrixXd X;
  double dt = 0.0;
  v1::ValidationReport validation;
  double plan_time_s = 0.0;
  std::string message;
  v1::PlanSource source = v1::PLAN_SOURCE_UNSPECIFIED;
  int spline_repairs = 0;
  bool start_exact_override = false, goal_exact_override = false;
};

/// A grasp of a loaded object for PlanMotion (GraspGoal).
struct MotionGraspSpec {
  std::string object_id;
  std::optional<int> grasp_index{};         // into the object's grasps, or
  std::optional<Eigen::Isometry3d> X_HG{};  // an explicit grasp on `grasp_link`
  std::string grasp_link{};
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::map<std::string, double> object_state{};
  double pre_grasp_distance = 0.0;  // m; 0 = server default (0.08)
};

/// One PlanMotion item (robot only): a start state and exactly one goal —
/// a joint state, a link pose (empty link = end effector; axis_mask of
/// (x, y, z, rx, ry, rz), empty = all six) or a grasp. States are in the
/// `dof_names` order given to PlanMotion.
struct MotionItemSpec {
  Eigen::VectorXd start;
  std::optional<Eigen::VectorXd> goal_joints{};
  std::optional<Eigen::Isometry3d> goal_X_WL{};
  std::string goal_link{};
  std::vector<double> axis_mask{};
  std::optional<MotionGraspSpec> goal_grasp{};
  std::optional<Eigen::MatrixXd> initial_trajectory{};  // n × T
};

/// A trajectory for Validate: X is n × T in the `dof_names` order.
struct TrajectorySpec {
  Eigen::MatrixXd X;
  double dt = 0.0;
};

/// One goal's answer; solutions in the `dof_names` order given to SolveIk.
struct IkAnswer {
  v1::ItemStatus status = v1::ITEM_STATUS_UNSPECIFIED;
  std::vector<Eigen::VectorXd> solutions;  // best first
  std::vector<double> position_errors;     // m, per solution
  std::vector<double> rotation_errors;     // rad, per solution
  double solve_time_s = 0.0;
  std::string message;
};

/// A config given by its text instead of a server path (AssetSource
/// inline_text). Files the text names must be absolute server paths inside
/// the asset roots; `package_roots` maps package:// names to server folders.
struct InlineAsset {
  std::string text;
  std::map<std::string, std::string> package_roots{};
};

/// An explicit grasp for BuildVkc: the TCP pose X_HG in the frame of
/// the object link `link` (empty = the object's handle link).
struct GraspPose {
  std::string name{};
  std::string link{};
  Eigen::Isometry3d X_HG = Eigen::Isometry3d::Identity();
};

/// What BuildVkc compiles: robot + inverted object + grasp (DESIGN.md §2).
struct VkcSpec {
  std::string robot_id;      // LoadRobotResponse::robot_id
  std::string object_id;     // LoadObjectResponse::object_id
  uint32_t grasp_index = 0;  // into LoadObjectResponse::grasps (see GraspIndex), unless
  std::optional<GraspPose> grasp_pose{};                   // an explicit grasp is given
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object root in W
  std::map<std::string, double>
      object_state{};  // original object convention; unnamed joints keep their defaults
  std::vector<std::string> task_joints{};  // object joints left actuated; empty = the object's
  v1::ChainConstraint constraint = v1::CHAIN_CONSTRAINT_UNSPECIFIED;  // = the object's declared one
};

/// A compiled VKC on the server: x = [q_B, q_M, q_O] in `dof_names` order.
struct VkcInfo {
  std::string vkc_id;
  std::vector<std::string> dof_names;
  int num_base_dofs = 0, num_arm_dofs = 0, num_object_dofs = 0;
  std::vector<int> object_dof_sign;  // per object DoF, ±1: VKC value = sign × original joint value
  bool cache_hit = false;
};

/// World poses X_WL of the requested links of one configuration, by link name.
using LinkPoseMap = std::map<std::string, Eigen::Isometry3d>;

/// One cache entry of the server (ListCacheResponse::entries).
struct CacheEntryInfo {
  std::string id;
  std::string kind;     // "robot", "object", "scene", "vkc"
  std::string name;     // human name from the source
  uint64_t bytes = 0;   // estimated resident bytes
  uint32_t in_use = 0;  // in-flight calls holding it
  double last_used_s_ago = 0.0;
  uint64_t hits = 0;
};

/// What Evict did: ids removed, and ids a call still holds (not removed).
struct EvictResult {
  std::vector<std::string> evicted;
  std::vector<std::string> in_use;
};

class Client {
 public:
  explicit Client(ClientOptions options);

  absl::StatusOr<v1::ServerInfo> GetServerInfo();
  /// grpc.health.v1 check of `service` ("" = the whole server).
  absl::StatusOr<HealthState> CheckHealth(const std::string& service = "");

  /// Loads a robot config (or URDF) by its server path; the response has
  /// the id, DoF names (state order), links and limits.
  absl::StatusOr<v1::LoadRobotResponse> LoadRobot(const std::string& server_path);
  absl::StatusOr<v1::LoadRobotResponse> LoadRobot(const InlineAsset& config);

  /// Loads an object config (configs/objects/*.yaml) or a bare URDF; the
  /// response has the id, actuated joint names, links, fixed link and
  /// grasps (indices for VkcSpec::grasp_index). Ids are content hashes: the
  /// same file twice gives the same id (cache_hit on the second).
  absl::StatusOr<v1::LoadObjectResponse> LoadObject(const std::string& server_path);
  absl::StatusOr<v1::LoadObjectResponse> LoadObject(const InlineAsset& config);

  /// Loads a scene YAML and builds its ESDF once (esdf_resolution m per
  /// voxel; 0 = the server default); the response has the id and bounds.
  absl::StatusOr<v1::LoadSceneResponse> LoadScene(const std::string& server_path,
                                                  double esdf_resolution = 0.0);
  absl::StatusOr<v1::LoadSceneResponse> LoadScene(const InlineAsset& scene,
                                                  double esdf_resolution = 0.0);

  /// Compiles a VKC from a loaded robot and object. NOT_FOUND for an
  /// unknown or evicted id; INVALID_ARGUMENT for a grasp index out of range
  /// or an object_state joint the object does not have.
  absl::StatusOr<VkcInfo> BuildVkc(const VkcSpec& spec);

  /// World poses of `links` (empty = all links) of a robot or VKC for each
  /// state; states[k] has dof_names.size() values in `dof_names` order
  /// (every DoF of the model, e.g. LoadRobotResponse/VkcInfo dof_names) and
  /// is sent by name. INVALID_ARGUMENT here for a state of the wrong size,
  /// at the server for names that are not the model's DoF or unknown links.
  absl::StatusOr<std::vector<LinkPoseMap>> ForwardKinematics(
      const std::string& model_id, const std::vector<std::string>& dof_names,
      const std::vector<Eigen::VectorXd>& states, const std::vector<std::string>& links = {});

  /// The server's cache entries of `kind` ("" = all; robot, object, scene, vkc).
  absl::StatusOr<std::vector<CacheEntryInfo>> ListCache(const std::string& kind = "");
  /// Evicts entries by id (NOT_FOUND for an id the server never had), or
  /// every entry no call holds. An evicted id then answers NOT_FOUND.
  absl::StatusOr<EvictResult> Evict(const std::vector<std::string>& ids);
  absl::StatusOr<EvictResult> EvictAll();

  /// Batched IK on a robot or VKC. `dof_names` fixes the order of seeds and
  /// solutions (normally LoadRobotResponse/BuildVkcResponse dof_names); the
  /// server's answer is mapped by name. Per-goal failures are IkAnswer
  /// statuses; the Status is the RPC's (INVALID_ARGUMENT, NOT_FOUND, ...).
  absl::StatusOr<std::vector<IkAnswer>> SolveIk(const std::string& model_id,
                                                const std::vector<std::string>& dof_names,
                                                const std::vector<IkGoalSpec>& goals,
                                                const v1::IkOptions& options = {});

  /// Plans items on a VKC (BuildVkcResponse::vkc_id, dof_names). Per-item
  /// failures are PlanAnswer statuses; the Status is the RPC's.
  absl::StatusOr<std::vector<PlanAnswer>> Plan(const std::string& vkc_id,
                                               const std::vector<std::string>& dof_names,
                                               const std::vector<PlanItemSpec>& items,
                                               const v1::PlanOptions& options = {});

  /// Robot-only plans (PlanMotion) for a robot (LoadRobotResponse::robot_id,
  /// dof_names); answers as Plan's.
  absl::StatusOr<std::vector<PlanAnswer>> PlanMotion(const std::string& robot_id,
                                                     const std::vector<std::string>& dof_names,
                                                     const std::vector<MotionItemSpec>& items,
                                                     const v1::PlanOptions& options = {});

  /// Validates trajectories of a VKC (in a scene when scene_id is set).
  absl::StatusOr<std::vector<v1::ValidationReport>> Validate(
      const std::string& vkc_id, const std::vector<std::string>& dof_names,
      const std::vector<TrajectorySpec>& trajectories, const v1::ValidationOptions& options = {},
      const std::string& scene_id = "");

  /// Runs a dataset job on the server (GenerateDataset, server streaming):
  /// `job_path` and `output_dir` are server paths inside its asset roots
  /// (output_dir "" = the job's). `on_progress` sees every message, the last
  /// one with finished = true, which is also returned. No deadline unless
  /// `deadline_s` > 0 (a job may run for hours); not retried (a job is not
  /// idempotent without resume).
  absl::StatusOr<v1::DatasetProgress> GenerateDataset(
      const std::string& job_path, const std::string& output_dir, bool resume, uint64_t seed,
      const std::function<void(const v1::DatasetProgress&)>& on_progress, double deadline_s = 0.0);

  /// Direct stub access for RPCs the typed API does not wrap yet.
  v1::Planner::Stub& stub() { return *planner_; }
  const ClientOptions& options() const { return options_; }

  /// Sets what every call of this client carries: the deadline (`deadline_s`
  /// from now; <= 0: none) and the bearer token. For callers of stub().
  void PrepareContext(grpc::ClientContext& context, double deadline_s) const;

  /// Unary call with deadline and UNAVAILABLE retries.
  template <typename Stub, typename Request, typename Response>
  absl::StatusOr<Response> Call(Stub& stub,
                                grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&,
                                                             Response*),
                                const Request& request);

  /// Sends every request, keeping at most `max_in_flight` calls outstanding
  /// (each a Call() with its deadline and retries; a finished call's slot
  /// takes the next request at once). Results in request order, one Status
  /// per request; the channel and stub are shared (gRPC stubs are
  /// thread-safe). Use it to keep a server's dynamic batcher fed:
  ///   auto answers = client.CallInFlight(client.stub(), &v1::Planner::Stub::SolveIk, requests, 16);
  template <typename Stub, typename Request, typename Response>
  std::vector<absl::StatusOr<Response>> CallInFlight(
      Stub& stub, grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
      const std::vector<Request>& requests, int max_in_flight);

 private:
  ClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Planner::Stub> planner_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

/// grpc::Status → absl::Status, keeping code and message.
absl::Status FromGrpcStatus(const grpc::Status& status);

/// The wire form of typed IK goals and back (SolveIk uses them; exposed for
/// callers that batch requests themselves). InvalidArgument on a seed whose
/// size is not dof_names.size(), or an answer missing a DoF.
absl::StatusOr<v1::SolveIkRequest> MakeSolveIkRequest(const std::string& model_id,
                                                      const std::vector<std::string>& dof_names,
                                                      const std::vector<IkGoalSpec>& goals,
                                                      const v1::IkOptions& options);
/// X_AB ↔ the wire's Pose (position, unit quaternion w x y z with w >= 0).
/// PoseFromWire: INVALID_ARGUMENT for a non-finite value or a quaternion
/// norm outside [0.9, 1.1] (it is normalised); no orientation = identity.
v1::Pose PoseToWire(const Eigen::Isometry3d& X_AB);
absl::StatusOr<Eigen::Isometry3d> PoseFromWire(const v1::Pose& pose);
/// The index of the grasp called `name` in a LoadObject answer (for
/// VkcSpec::grasp_index); NOT_FOUND lists the names it has.
absl::StatusOr<uint32_t> GraspIndex(const v1::LoadObjectResponse& object, const std::string& name);
/// The wire form of FK states (dof_names order) and the answer back, one
/// LinkPoseMap per configuration. INVALID_ARGUMENT on a state of the wrong
/// size, or an answer whose count does not match.
absl::StatusOr<v1::ForwardKinematicsRequest> MakeForwardKinematicsRequest(
    const std::string& model_id, const std::vector<std::string>& dof_names,
    const std::vector<Eigen::VectorXd>& states, const std::vector<std::string>& links);
absl::StatusOr<std::vector<LinkPoseMap>> LinkPosesFromWire(
    const v1::ForwardKinematicsResponse& response, size_t num_states);
/// X (n × T, dof_names order) ↔ the wire's row-major trajectory.
v1::Trajectory TrajectoryToWire(const Eigen::MatrixXd& X, double dt,
                                const std::vector<std::string>& dof_names);
absl::StatusOr<Eigen::MatrixXd> TrajectoryFromWire(const v1::Trajectory& trajectory,
                                                   const std::vector<std::string>& dof_names);
/// Plan / PlanMotion answers in the `dof_names` order (mapped by name).
/// INVALID_ARGUMENT when a trajectory lacks one of them.
absl::StatusOr<std::vector<PlanAnswer>> PlanAnswersFromWire(
    const v1::PlanResponse& response, const std::vector<std::string>& dof_names);
absl::StatusOr<std::vector<IkAnswer>> IkAnswersFromWire(const v1::SolveIkResponse& response,
                                                        const std::vector<std::string>& dof_names);

template <typename Stub, typename Request, typename Response>
absl::StatusOr<Response> Client::Call(Stub& stub,
                                      grpc::Status (Stub::*method)(grpc::ClientContext*,
                                                                   const Request&, Response*),
                                      const Request& request) {
  double backoff = options_.initial_backoff_s;
  grpc::Status status;
  for (int attempt = 1;; ++attempt) {
    grpc::ClientContext context;
    PrepareContext(context, options_.deadline_s);
    Response response;
    status = (stub.*method)(&context, request, &response);
    if (status.ok()) return response;
    if (status.error_code() != grpc::StatusCode::UNAVAILABLE || attempt >= options_.max_attempts)
      break;
    const double wait_s = RetryDelaySeconds(backoff, context.GetServerTrailingMetadata());
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(wait_s * 1e6)));
    backoff *= 2.0;
  }
  return FromGrpcStatus(status);
}

template <typename Stub, typename Request, typename Response>
std::vector<absl::StatusOr<Response>> Client::CallInFlight(
    Stub& stub, grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
    const std::vector<Request>& requests, int max_in_flight) {
  std::vector<absl::StatusOr<Response>> results(requests.size(), absl::UnknownError("not sent"));
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < requests.size();)
      results[i] = Call(stub, method, requests[i]);
  };
  const size_t lanes = std::min<size_t>(std::max(max_in_flight, 1), requests.size());
  std::vector<std::thread> threads;
  for (size_t t = 1; t < lanes; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  return results;
}

}  // namespace automoma
