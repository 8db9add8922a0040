// automoma: command-line client of the planning service.
//   automoma [--server host:port] info | health | metrics [--metrics host:port] [--grep PREFIX]
//   automoma inspect FILE.urdf|ROBOT.yaml            (in-process, no server)
//   automoma scene generate --level N [--seed S] [--out FILE] [--objects DIR]   (in-process)
//   automoma load robot|object|scene PATH | cache [--kind K] | evict ID... [--all]   (server)
//   automoma generate JOB.yaml [--local] [--resume] [--out DIR] [--seed S] [--threads N] [--planner P]
//   automoma inspect --vkc ROBOT.yaml OBJECT.yaml [--grasp N]
//   automoma fk FILE.urdf|ROBOT.yaml --joint NAME=VALUE ... [--link L ...]
//   automoma fk --vkc ROBOT.yaml OBJECT.yaml --grasp N [--object-xyz X Y Z] [--object-joint J=V] --joint ...
//   automoma --server host:port fk ROBOT.yaml --joint NAME=VALUE ... [--link L ...]   (ForwardKinematics RPC)
//   automoma [--server host:port] vkc ROBOT.yaml OBJECT.yaml [--grasp N | --grasp-name G] [--object-xyz X Y Z] ...
//   automoma [--server host:port] ik ROBOT.yaml|--model-id ID --xyz X Y Z [--quat W X Y Z] [--link L] ...
//   automoma [--server host:port] plan ROBOT.yaml OBJECT.yaml (--from A --to B | --goal-xyz X Y Z [--goal-rpy R P Y]) [--grasp N] ...
//   automoma [--server host:port] plan --robot-only ROBOT.yaml [--start v1,...] (--goal-joints v1,... | --goal-pose x,y,z,qw,qx,qy,qz [--link L] [--axis-mask 1,1,1,1,1,0]) [--scene S] [--fixed-base] ...
//   automoma [--server host:port] validate ROBOT.yaml OBJECT.yaml TRAJECTORY.json [--grasp N] [--object-xyz X Y Z] ...
// Every command that connects takes [--tls | --tls-ca CA.pem] [--tls-cert C.pem --tls-key K.pem]
// [--tls-server-name NAME] [--token-file FILE] (or $AUTOMOMA_TOKEN) before the command name.

#include <google/protobuf/util/json_util.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "client/client.h"
#include "client/cli/generate_command.h"
#include "client/cli/local_commands.h"
#include "client/cli/scene_commands.h"
#include "client/cli/remote_commands.h"
#include "client/http_get.h"

namespace {

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "automoma: %s: %s\n", absl::StatusCodeToString(status.code()).c_str(),
               std::string(status.message()).c_str());
  return 1;
}

int Exit(const absl::Status& status) { return status.ok() ? 0 : Fail(status); }

void PrintJson(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  std::cout << json;
}

// Every subcommand and the values its options parse into. The subcommands
// bind to these members, so a CommandLine stays where it was built.
struct CommandLine {
  CLI::App app{"AutoMoMa planning service client"};
  automoma::ClientOptions options;
  // TLS and bearer token of every command that connects (ResolveSecurity).
  bool tls = false;
  std::string tls_ca, tls_cert, tls_key, tls_server_name, token_file;
  CLI::Option* server_option = nullptr;
  // Server: info, load, cache, evict, health, metrics.
  CLI::App *info = nullptr, *load = nullptr, *cache = nullptr, *evict = nullptr, *health = nullptr,
           *metrics = nullptr;
  std::string load_kind, load_path, cache_kind, health_service;
  std::vector<std::string> evict_ids;
  bool evict_all = false;
  std::string metrics_address = "127.0.0.1:9464", metrics_grep;
  // Models: inspect, fk (local, or fk on the server), ik (server).
  CLI::App *inspect = nullptr, *fk = nullptr, *ik = nullptr;
  automoma::cli::ModelSource source;
  std::vector<std::string> vkc_files, fk_joints, fk_links;
  automoma::cli::IkCommand ik_command;
  // VKCs on the server: vkc, plan, validate.
  CLI::App *vkc = nullptr, *plan = nullptr, *validate = nullptr;
  automoma::cli::VkcSource vkc_source;
  automoma::cli::PlanCommand plan_command;
  automoma::cli::RobotPlanCommand robot_plan_command;
  bool robot_only = false;
  automoma::cli::ValidateCommand validate_command;
  bool no_limits = false, no_collision = false;
  // Datasets and scenes: generate, scene generate.
  CLI::App *generate = nullptr, *scene_generate = nullptr;
  automoma::cli::GenerateArgs generate_args;
  bool generate_local = false;
  uint64_t generate_seed = 0;
  CLI::Option* generate_seed_option = nullptr;
  automoma::cli::SceneGenerateArgs scene_args;
};

// ---------------------------------------------------------------- options
void AddServerCommands(CommandLine& c) {
  CLI::App& app = c.app;
  c.info = app.add_subcommand("info", "Print version, build, backend, threads, uptime (JSON)");
  // Cache management on the server: load (prints the id), list, evict.
  c.load = app.add_subcommand(
      "load", "Load a robot, object or scene on the server; prints its id and summary (JSON)");
  c.load->add_option("kind", c.load_kind, "robot | object | scene")
      ->required()
      ->check(CLI::IsMember({"robot", "object", "scene"}));
  c.load
      ->add_option("path", c.load_path,
                   "Server path (inside its asset roots; relative = this directory)")
      ->required();
  c.cache = app.add_subcommand("cache", "List the server's cache entries (JSON)");
  c.cache->add_option("--kind", c.cache_kind, "robot | object | scene | vkc (default: all)");
  c.evict = app.add_subcommand("evict", "Evict cache entries by id (--all: everything not in use)");
  c.evict->add_option("ids", c.evict_ids, "Entry ids");
  c.evict->add_flag("--all", c.evict_all, "Evict every entry no call holds");
  c.health = app.add_subcommand("health", "grpc.health.v1 check; exit 0 only when SERVING");
  c.health->add_option("--service", c.health_service, "Service name ('' = whole server)");
  c.metrics = app.add_subcommand("metrics", "Print /metrics lines of the server");
  c.metrics->add_option("--metrics", c.metrics_address, "Metrics address host:port")
      ->capture_default_str();
  c.metrics->add_option("--grep", c.metrics_grep, "Only lines starting with this prefix");
}

// inspect and fk take the same model source options.
void AddModelSourceOptions(CLI::App* sub, CommandLine& c) {
  automoma::cli::ModelSource& source = c.source;
  sub->add_option("file", source.file, "URDF file or robot config YAML");
  sub->add_option("--vkc", c.vkc_files, "ROBOT.yaml OBJECT.yaml: a virtual kinematic chain")
      ->expected(2);
  sub->add_option("--grasp", source.grasp_index, "Grasp index of the object (with --vkc)");
  sub->add_option("--object-xyz", source.object_xyz,
                  "Object root position in world, m (with --vkc)")
      ->expected(3);
  sub->add_option("--object-yaw", source.object_yaw,
                  "Object root yaw about world z, rad (with --vkc)");
  sub->add_option("--object-rpy", source.object_rpy,
                  "Object root roll pitch yaw, rad (with --vkc; URDF rpy)")
      ->expected(3);
  sub->add_option("--object-joint", source.object_joints,
                  "Object joint NAME=VALUE (with --vkc), repeatable");
}

void AddModelCommands(CommandLine& c) {
  CLI::App& app = c.app;
  c.inspect = app.add_subcommand("inspect",
                                 "Print a model's tree, DoF, limits, meshes and warnings (local)");
  AddModelSourceOptions(c.inspect, c);
  c.fk = app.add_subcommand("fk",
                            "Link poses in world for a joint configuration, as JSON (local; with "
                            "--server: the robot file is loaded "
                            "on the server and the poses come from its ForwardKinematics RPC)");
  AddModelSourceOptions(c.fk, c);
  c.fk->add_option("--joint", c.fk_joints, "NAME=VALUE (rad or m), repeatable");
  c.fk->add_option("--link", c.fk_links, "Only these links (repeatable)");
  c.ik = app.add_subcommand(
      "ik", "IK for a link pose on the server (--server); prints JSON, exit 4 if unsolved");
  automoma::cli::IkCommand& ik = c.ik_command;
  c.ik->add_option("file", ik.robot_file,
                   "Robot config YAML or URDF, loaded on the server (server path)");
  c.ik->add_option("--model-id", ik.model_id, "A robot-/vkc- id already loaded on the server");
  c.ik->add_option("--link", ik.link, "Link whose pose is the target (default: end effector)");
  c.ik->add_option("--xyz", ik.xyz, "Target position in world, m")->expected(3)->required();
  c.ik->add_option("--quat", ik.quat_wxyz, "Target orientation w x y z (omit: position only)")
      ->expected(4);
  c.ik->add_option("--mask", ik.axis_mask, "Axis mask x y z rx ry rz of 0/1")->expected(6);
  c.ik->add_option("--seeds", ik.num_seeds, "Random seeds (0 = server default)");
  c.ik->add_option("--max-solutions", ik.max_solutions, "Stop after this many unique solutions");
  c.ik->add_option("--random-seed", ik.random_seed, "Seed of the random streams");
}

// plan / validate: a VKC built on the server from local (absolute) paths.
void AddVkcOptions(CLI::App* sub, automoma::cli::VkcSource& vkc, bool object_required = true) {
  sub->add_option("robot", vkc.robot_file, "Robot config YAML (server-visible path)")->required();
  auto* object =
      sub->add_option("object", vkc.object_file,
                      object_required ? "Object config YAML (server-visible path)"
                                      : "Object config YAML (server-visible path; not with "
                                        "--robot-only)");
  if (object_required) object->required();
  sub->add_option("--grasp", vkc.grasp_index, "Grasp index of the object");
  sub->add_option("--object-xyz", vkc.object_xyz, "Object root position in world, m")->expected(3);
  sub->add_option("--object-yaw", vkc.object_yaw, "Object root yaw about world z, rad");
  sub->add_option("--object-rpy", vkc.object_rpy, "Object root roll pitch yaw, rad (URDF rpy)")
      ->expected(3);
}

void AddVkcCommands(CommandLine& c) {
  CLI::App& app = c.app;
  c.vkc =
      app.add_subcommand("vkc",
                         "Load a robot and an object on the server and build their VKC; prints the "
                         "vkc id and its DoF names (JSON)");
  automoma::cli::VkcSource& vkc_source = c.vkc_source;
  AddVkcOptions(c.vkc, vkc_source);
  c.vkc->add_option("--grasp-name", vkc_source.grasp_name, "Grasp by name (instead of --grasp)");
  c.vkc->add_option("--object-joint", vkc_source.object_joints,
                    "Object joint NAME=VALUE at build time, repeatable");
  c.vkc->add_option("--task-joint", vkc_source.task_joints,
                    "Object joint left actuated, repeatable (default: the object's)");
  c.vkc
      ->add_option("--constraint", vkc_source.constraint,
                   "Chain constraint: fixed | planar | free (default: the object's declared one)")
      ->check(CLI::IsMember({"fixed", "planar", "free"}));
  c.plan = app.add_subcommand(
      "plan",
      "Plan the object's joint --from → --to, or to an object pose --goal-xyz/--goal-rpy, "
      "on the server; JSON, exit 4 if unsolved");
  automoma::cli::PlanCommand& plan = c.plan_command;
  AddVkcOptions(c.plan, plan.vkc, /*object_required=*/false);
  c.plan->add_option("--joint", plan.joint, "Object joint (default: its first joint)");
  c.plan->add_option("--from", plan.from, "Start value of the joint (rad or m)");
  c.plan->add_option("--to", plan.to, "Goal value of the joint (rad or m)");
  c.plan
      ->add_option("--goal-xyz", plan.goal_xyz,
                   "Object pose goal instead: world position (m) of its fixed link")
      ->expected(3);
  c.plan
      ->add_option("--goal-rpy", plan.goal_rpy,
                   "Object pose goal: roll pitch yaw (rad; default 0 0 0)")
      ->expected(3);
  c.plan->add_option("--seeds", plan.num_seeds, "IK seeds (0 = server default)");
  c.plan->add_option("--random-seed", plan.random_seed, "Seed of the random streams");
  c.plan->add_option("--time-budget", plan.time_budget_s, "Per-item budget, s (0 = none)")
      ->check(CLI::Range(0.0, 86400.0));
  c.plan->add_option("--scene", plan.scene_file,
                     "Scene YAML loaded on the server (default: free space)");
  c.plan->add_option("--element", plan.object_element, "Scene element that is the object");
  c.plan->add_option("--trajopt-seeds", plan.trajopt_seeds,
                     "Trajopt seeds per start/goal pair (0 = server default)");
  c.plan->add_flag("--fixed-base", plan.fixed_base, "Hold the base at the start (arm only)");
  // Robot only (PlanMotion): the robot alone to a joint state or a link pose.
  automoma::cli::RobotPlanCommand& robot = c.robot_plan_command;
  c.plan->add_flag("--robot-only", c.robot_only,
                   "Plan the robot alone (PlanMotion): no object, a joint or link-pose goal");
  c.plan
      ->add_option("--start", robot.start,
                   "Robot start, every DoF in LoadRobot's order, comma-separated (default: 0 "
                   "clamped into the limits)")
      ->delimiter(',');
  c.plan
      ->add_option("--goal-joints", robot.goal_joints,
                   "Robot goal state, every DoF in LoadRobot's order, comma-separated")
      ->delimiter(',');
  c.plan
      ->add_option("--goal-pose", robot.goal_pose,
                   "Link goal pose in world: x,y,z,qw,qx,qy,qz (m, unit quaternion)")
      ->delimiter(',');
  c.plan->add_option("--link", robot.link, "Link of --goal-pose (default: the end effector)");
  c.plan
      ->add_option("--axis-mask", robot.axis_mask,
                   "Constrained axes of --goal-pose: x,y,z,rx,ry,rz of 0/1 (default all six)")
      ->delimiter(',');
  c.plan->add_flag("--no-geometric-seeds", robot.no_geometric_seeds,
                   "No RRT-Connect seeds when trajopt fails (robot only)");
  c.plan
      ->add_option("--geometric-budget", robot.geometric_budget_s,
                   "RRT-Connect time per item, s (0 = server default; robot only)")
      ->check(CLI::Range(0.0, 3600.0));
  c.validate = app.add_subcommand(
      "validate", "Validate a trajectory JSON (from `plan`) on the server; exit 4 if invalid");
  automoma::cli::ValidateCommand& validate = c.validate_command;
  AddVkcOptions(c.validate, validate.vkc);
  c.validate->add_option("trajectory", validate.trajectory_file, "Trajectory JSON")->required();
  c.validate->add_flag("--no-limits", c.no_limits, "Skip position/velocity/acceleration limits");
  c.validate->add_flag("--no-collision", c.no_collision, "Skip exact collision checks");
  c.validate->add_flag("--strict", validate.strict, "1 mm / 0.01 rad drift thresholds");
  c.validate->add_option("--scene", validate.scene_file,
                         "Scene YAML loaded on the server (default: free space)");
  c.validate->add_option("--element", validate.object_element, "Scene element that is the object");
}

void AddGenerateCommands(CommandLine& c) {
  CLI::App& app = c.app;
  c.generate = app.add_subcommand("generate",
                                  "Run a dataset job (configs/jobs/*.yaml); --local: in-process");
  automoma::cli::GenerateArgs& args = c.generate_args;
  c.generate->add_option("job", args.job_file, "Job YAML")->required();
  c.generate->add_flag("--local", c.generate_local, "Run in this process instead of on --server");
  c.generate->add_flag("--resume", args.resume, "Continue the job in its output directory");
  c.generate->add_option("--out", args.output_dir, "Output directory (overrides output.dir)");
  c.generate_seed_option =
      c.generate->add_option("--seed", c.generate_seed, "Base seed (overrides seed)");
  c.generate->add_option("--threads", args.num_threads, "Units planned concurrently")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  c.generate
      ->add_option("--planner", args.planner, "tasks | synthetic (pipeline tests: stand-in data)")
      ->capture_default_str();
  c.generate
      ->add_option("--synthetic-delay-ms", args.synthetic_delay_ms,
                   "Sleep per synthetic item (tests)")
      ->check(CLI::Range(0, 3600000));
  c.generate->add_option("--ik-order", args.ik_order,
                         "IK rounds of the tasks planner: costs-first | filter-first (local runs)");
  // automoma scene generate --level N --seed S [--out FILE]: procedural kitchens (local).
  auto* scene = app.add_subcommand("scene", "Scene tools (local)");
  scene->require_subcommand(1);
  c.scene_generate =
      scene->add_subcommand("generate", "Procedural kitchen (levels 1-6) as scene YAML (local)");
  automoma::cli::SceneGenerateArgs& scene_args = c.scene_args;
  c.scene_generate->add_option("--level", scene_args.level, "Complexity level 1..6")->required();
  c.scene_generate->add_option("--seed", scene_args.seed, "Layout seed")->capture_default_str();
  c.scene_generate->add_option("--out", scene_args.out, "Output YAML file (default: stdout)");
  c.scene_generate->add_option("--objects", scene_args.objects_dir,
                               "Object config directory (default: configs/objects)");
}

void DefineCommandLine(CommandLine& c) {
  c.server_option = c.app.add_option("--server", c.options.address, "Server address host:port")
                        ->capture_default_str();
  c.app.add_option("--timeout", c.options.deadline_s, "Deadline per call, s")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 86400.0));
  c.app.add_flag("--tls", c.tls, "Connect over TLS, verifying the server with the system CAs");
  c.app.add_option("--tls-ca", c.tls_ca, "PEM CA of the server's certificate (implies --tls)");
  c.app.add_option("--tls-cert", c.tls_cert, "PEM client certificate, for mTLS (implies --tls)");
  c.app.add_option("--tls-key", c.tls_key, "PEM key of --tls-cert");
  c.app.add_option("--tls-server-name", c.tls_server_name,
                   "Name to check in the server's certificate (default: --server's host)");
  c.app.add_option("--token-file", c.token_file,
                   "Bearer token file (first token line; default: $AUTOMOMA_TOKEN)");
  c.app.require_subcommand(1);
  AddServerCommands(c);
  AddModelCommands(c);
  AddVkcCommands(c);
  AddGenerateCommands(c);
}

// ---------------------------------------------------------------- commands without a server client
int RunSceneGenerate(CommandLine& c) {
  return Exit(automoma::cli::SceneGenerate(c.scene_args, std::cout, std::cerr));
}

int RunDatasetGenerate(CommandLine& c) {
  if (*c.generate_seed_option) c.generate_args.seed = c.generate_seed;
  if (!c.generate_local) {  // server mode: the GenerateDataset RPC
    automoma::Client client(c.options);
    return Exit(automoma::cli::RunGenerateOnServer(client, c.generate_args, std::cout, std::cerr));
  }
  return Exit(automoma::cli::RunGenerate(c.generate_args, std::cout, std::cerr));
}

bool FkOnServerSelected(const CommandLine& c) { return *c.fk && c.server_option->count() > 0; }

int RunFkOnServer(CommandLine& c) {  // the ForwardKinematics RPC
  if (!c.vkc_files.empty()) {
    return Fail(absl::InvalidArgumentError(
        "fk --server takes a robot file; --vkc is local only (drop --server)"));
  }
  automoma::Client client(c.options);
  return Exit(automoma::cli::ForwardKinematicsOnServer(
      client, {c.source.file, c.fk_joints, c.fk_links}, std::cout));
}

int RunInspectOrFk(CommandLine& c) {
  if (c.vkc_files.size() == 2) {
    c.source.vkc_robot = c.vkc_files[0];
    c.source.vkc_object = c.vkc_files[1];
  } else if (c.source.file.empty()) {
    return Fail(
        absl::InvalidArgumentError("give a URDF/robot YAML file, or --vkc ROBOT.yaml OBJECT.yaml"));
  }
  return Exit(*c.inspect ? automoma::cli::Inspect(c.source, std::cout)
                         : automoma::cli::ForwardKinematicsJson(c.source, c.fk_joints, c.fk_links,
                                                                std::cout));
}

// ---------------------------------------------------------------- commands on the server
int RunInfo(CommandLine&, automoma::Client& client) {
  auto result = client.GetServerInfo();
  if (!result.ok()) return Fail(result.status());
  PrintJson(*result);
  return 0;
}

int RunHealth(CommandLine& c, automoma::Client& client) {
  auto result = client.CheckHealth(c.health_service);
  if (!result.ok()) return Fail(result.status());
  const char* names[] = {"SERVING", "NOT_SERVING", "SERVICE_UNKNOWN"};
  std::cout << names[static_cast<int>(*result)] << "\n";
  return *result == automoma::HealthState::kServing ? 0 : 3;
}

int RunLoad(CommandLine& c, automoma::Client& client) {
  const std::string path = std::filesystem::absolute(c.load_path).lexically_normal().string();
  absl::Status status;
  if (c.load_kind == "robot") {
    auto r = client.LoadRobot(path);
    status = r.status();
    if (r.ok()) PrintJson(*r);
  } else if (c.load_kind == "object") {
    auto r = client.LoadObject(path);
    status = r.status();
    if (r.ok()) PrintJson(*r);
  } else {
    auto r = client.LoadScene(path);
    status = r.status();
    if (r.ok()) PrintJson(*r);
  }
  return Exit(status);
}

int RunCache(CommandLine& c, automoma::Client& client) {
  automoma::v1::ListCacheRequest request;
  request.set_kind(c.cache_kind);
  auto r = client.Call(client.stub(), &automoma::v1::Planner::Stub::ListCache, request);
  if (!r.ok()) return Fail(r.status());
  PrintJson(*r);
  return 0;
}

int RunEvict(CommandLine& c, automoma::Client& client) {
  if (c.evict_ids.empty() && !c.evict_all)
    return Fail(absl::InvalidArgumentError("give entry ids or --all"));
  automoma::v1::EvictRequest request;
  for (const std::string& id : c.evict_ids) request.add_ids(id);
  request.set_all(c.evict_all);
  auto r = client.Call(client.stub(), &automoma::v1::Planner::Stub::Evict, request);
  if (!r.ok()) return Fail(r.status());
  PrintJson(*r);
  return 0;
}

int RunVkc(CommandLine& c, automoma::Client& client) {
  return Exit(automoma::cli::BuildVkcCommand(client, c.vkc_source, std::cout));
}

int RunIk(CommandLine& c, automoma::Client& client) {
  bool solved = false;
  const absl::Status status =
      automoma::cli::SolveIkCommand(client, c.ik_command, std::cout, &solved);
  if (!status.ok()) return Fail(status);
  return solved ? 0 : 4;
}

// `plan --robot-only`: the plan command's shared options into the robot's.
absl::Status RunRobotPlan(CommandLine& c, automoma::Client& client, bool* ok) {
  const automoma::cli::PlanCommand& plan = c.plan_command;
  if (!plan.vkc.object_file.empty() || plan.from || plan.to || !plan.goal_xyz.empty() ||
      !plan.object_element.empty()) {
    return absl::InvalidArgumentError(
        "--robot-only plans the robot alone: no OBJECT.yaml, --from/--to, --goal-xyz or --element");
  }
  automoma::cli::RobotPlanCommand& robot = c.robot_plan_command;
  robot.robot_file = plan.vkc.robot_file;
  robot.scene_file = plan.scene_file;
  robot.fixed_base = plan.fixed_base;
  robot.num_seeds = plan.num_seeds;
  robot.trajopt_seeds = plan.trajopt_seeds;
  robot.random_seed = plan.random_seed;
  robot.time_budget_s = plan.time_budget_s;
  return automoma::cli::RobotPlanCommandRun(client, robot, std::cout, ok);
}

int RunPlanOrValidate(CommandLine& c, automoma::Client& client) {
  c.validate_command.check_limits = !c.no_limits;
  c.validate_command.check_collision = !c.no_collision;
  bool ok = false;
  const automoma::cli::RobotPlanCommand& robot = c.robot_plan_command;
  const bool robot_flags = !robot.start.empty() || !robot.goal_joints.empty() ||
                           !robot.goal_pose.empty() || !robot.link.empty() ||
                           !robot.axis_mask.empty() || robot.no_geometric_seeds ||
                           robot.geometric_budget_s != 0.0;
  absl::Status status;
  if (*c.plan && c.robot_only) {
    status = RunRobotPlan(c, client, &ok);
  } else if (*c.plan && robot_flags) {
    status = absl::InvalidArgumentError(
        "--start, --goal-joints, --goal-pose, --link, --axis-mask and the geometric-seed flags "
        "need --robot-only");
  } else if (*c.plan && c.plan_command.vkc.object_file.empty()) {
    status = absl::InvalidArgumentError("plan needs OBJECT.yaml (or --robot-only)");
  } else {
    status = *c.plan
                 ? automoma::cli::PlanCommandRun(client, c.plan_command, std::cout, &ok)
                 : automoma::cli::ValidateCommandRun(client, c.validate_command, std::cout, &ok);
  }
  if (!status.ok()) return Fail(status);
  return ok ? 0 : 4;
}

int RunMetrics(CommandLine& c, automoma::Client&) {
  auto body = automoma::HttpGet(c.metrics_address, "/metrics");
  if (!body.ok()) return Fail(body.status());
  std::istringstream lines(*body);
  for (std::string line; std::getline(lines, line);) {
    if (c.metrics_grep.empty() || line.rfind(c.metrics_grep, 0) == 0) std::cout << line << "\n";
  }
  return 0;
}

// The commands in the order they are tried: the first selected one runs.
// Local ones first (fk goes to the server only with --server); the others
// share one client of the server.
struct LocalCommand {
  bool (*selected)(const CommandLine&);
  int (*run)(CommandLine&);
};
struct ServerCommand {
  bool (*selected)(const CommandLine&);
  int (*run)(CommandLine&, automoma::Client&);
};

constexpr LocalCommand kLocalCommands[] = {
    {[](const CommandLine& c) { return static_cast<bool>(*c.scene_generate); }, RunSceneGenerate},
    {[](const CommandLine& c) { return static_cast<bool>(*c.generate); }, RunDatasetGenerate},
    {FkOnServerSelected, RunFkOnServer},
    {[](const CommandLine& c) { return *c.inspect || *c.fk; }, RunInspectOrFk},
};

constexpr ServerCommand kServerCommands[] = {
    {[](const CommandLine& c) { return static_cast<bool>(*c.info); }, RunInfo},
    {[](const CommandLine& c) { return static_cast<bool>(*c.health); }, RunHealth},
    {[](const CommandLine& c) { return static_cast<bool>(*c.load); }, RunLoad},
    {[](const CommandLine& c) { return static_cast<bool>(*c.cache); }, RunCache},
    {[](const CommandLine& c) { return static_cast<bool>(*c.evict); }, RunEvict},
    {[](const CommandLine& c) { return static_cast<bool>(*c.vkc); }, RunVkc},
    {[](const CommandLine& c) { return static_cast<bool>(*c.ik); }, RunIk},
    {[](const CommandLine& c) { return *c.plan || *c.validate; }, RunPlanOrValidate},
    {[](const CommandLine& c) { return static_cast<bool>(*c.metrics); }, RunMetrics},
};

int Dispatch(CommandLine& c) {
  for (const LocalCommand& command : kLocalCommands) {
    if (command.selected(c)) return command.run(c);
  }
  automoma::Client client(c.options);
  for (const ServerCommand& command : kServerCommands) {
    if (command.selected(c)) return command.run(c, client);
  }
  return 0;
}

// TLS files and the bearer token into c.options (flags first, then
// $AUTOMOMA_TOKEN); read once, before any command connects.
absl::Status ResolveSecurity(CommandLine& c) {
  if (c.tls || !c.tls_ca.empty() || !c.tls_cert.empty() || !c.tls_key.empty() ||
      !c.tls_server_name.empty()) {
    auto tls = automoma::LoadClientTls(c.tls_ca, c.tls_cert, c.tls_key, c.tls_server_name);
    if (!tls.ok()) return tls.status();
    c.options.tls = *std::move(tls);
  }
  if (!c.token_file.empty()) {
    auto token = automoma::LoadBearerToken(c.token_file);
    if (!token.ok()) return token.status();
    c.options.bearer_token = *std::move(token);
  } else if (const char* env = std::getenv("AUTOMOMA_TOKEN"); env != nullptr && *env != '\0') {
    c.options.bearer_token = env;
  }
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine command_line;
  DefineCommandLine(command_line);
  CLI::App& app = command_line.app;
  CLI11_PARSE(app, argc, argv);
  if (absl::Status status = ResolveSecurity(command_line); !status.ok()) return Fail(status);
  return Dispatch(command_line);
}
