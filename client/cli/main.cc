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
//   automoma [--server host:port] validate ROBOT.yaml OBJECT.yaml TRAJECTORY.json [--grasp N] [--object-xyz X Y Z] ...

#include <google/protobuf/util/json_util.h>

#include <CLI/CLI.hpp>
#include <cstdio>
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoMoMa planning service client"};
  automoma::ClientOptions options;
  auto* server_option =
      app.add_option("--server", options.address, "Server address host:port")->capture_default_str();
  app.add_option("--timeout", options.deadline_s, "Deadline per call, s")->capture_default_str();
  app.require_subcommand(1);

  auto* info = app.add_subcommand("info", "Print version, build, backend, threads, uptime (JSON)");
  // Cache management on the server: load (prints the id), list, evict.
  auto* load = app.add_subcommand("load", "Load a robot, object or scene on the server; prints its id and summary (JSON)");
  std::string load_kind, load_path;
  load->add_option("kind", load_kind, "robot | object | scene")->required()->check(CLI::IsMember({"robot", "object", "scene"}));
  load->add_option("path", load_path, "Server path (inside its asset roots; relative = this directory)")->required();
  auto* cache = app.add_subcommand("cache", "List the server's cache entries (JSON)");
  std::string cache_kind;
  cache->add_option("--kind", cache_kind, "robot | object | scene | vkc (default: all)");
  auto* evict = app.add_subcommand("evict", "Evict cache entries by id (--all: everything not in use)");
  std::vector<std::string> evict_ids;
  bool evict_all = false;
  evict->add_option("ids", evict_ids, "Entry ids");
  evict->add_flag("--all", evict_all, "Evict every entry no call holds");
  auto* health = app.add_subcommand("health", "grpc.health.v1 check; exit 0 only when SERVING");
  std::string health_service;
  health->add_option("--service", health_service, "Service name ('' = whole server)");
  auto* metrics = app.add_subcommand("metrics", "Print /metrics lines of the server");
  std::string metrics_address = "127.0.0.1:9464", metrics_grep;
  metrics->add_option("--metrics", metrics_address, "Metrics address host:port")->capture_default_str();
  metrics->add_option("--grep", metrics_grep, "Only lines starting with this prefix");
  // Both local commands take the same model source options.
  automoma::cli::ModelSource source;
  std::vector<std::string> vkc_files;
  auto add_source_options = [&](CLI::App* sub) {
    sub->add_option("file", source.file, "URDF file or robot config YAML");
    sub->add_option("--vkc", vkc_files, "ROBOT.yaml OBJECT.yaml: a virtual kinematic chain")->expected(2);
    sub->add_option("--grasp", source.grasp_index, "Grasp index of the object (with --vkc)");
    sub->add_option("--object-xyz", source.object_xyz, "Object root position in world, m (with --vkc)")->expected(3);
    sub->add_option("--object-yaw", source.object_yaw, "Object root yaw about world z, rad (with --vkc)");
    sub->add_option("--object-rpy", source.object_rpy, "Object root roll pitch yaw, rad (with --vkc; URDF rpy)")
        ->expected(3);
    sub->add_option("--object-joint", source.object_joints, "Object joint NAME=VALUE (with --vkc), repeatable");
  };
  auto* inspect = app.add_subcommand("inspect", "Print a model's tree, DoF, limits, meshes and warnings (local)");
  add_source_options(inspect);
  auto* fk = app.add_subcommand(
      "fk", "Link poses in world for a joint configuration, as JSON (local; with --server: the robot file is loaded "
            "on the server and the poses come from its ForwardKinematics RPC)");
  add_source_options(fk);
  std::vector<std::string> fk_joints, fk_links;
  fk->add_option("--joint", fk_joints, "NAME=VALUE (rad or m), repeatable");
  fk->add_option("--link", fk_links, "Only these links (repeatable)");
  auto* ik = app.add_subcommand("ik", "IK for a link pose on the server (--server); prints JSON, exit 4 if unsolved");
  automoma::cli::IkCommand ik_command;
  ik->add_option("file", ik_command.robot_file, "Robot config YAML or URDF, loaded on the server (server path)");
  ik->add_option("--model-id", ik_command.model_id, "A robot-/vkc- id already loaded on the server");
  ik->add_option("--link", ik_command.link, "Link whose pose is the target (default: end effector)");
  ik->add_option("--xyz", ik_command.xyz, "Target position in world, m")->expected(3)->required();
  ik->add_option("--quat", ik_command.quat_wxyz, "Target orientation w x y z (omit: position only)")->expected(4);
  ik->add_option("--mask", ik_command.axis_mask, "Axis mask x y z rx ry rz of 0/1")->expected(6);
  ik->add_option("--seeds", ik_command.num_seeds, "Random seeds (0 = server default)");
  ik->add_option("--max-solutions", ik_command.max_solutions, "Stop after this many unique solutions");
  ik->add_option("--random-seed", ik_command.random_seed, "Seed of the random streams");
  // plan / validate: a VKC built on the server from local (absolute) paths.
  auto add_vkc_options = [](CLI::App* sub, automoma::cli::VkcSource& vkc) {
    sub->add_option("robot", vkc.robot_file, "Robot config YAML (server-visible path)")->required();
    sub->add_option("object", vkc.object_file, "Object config YAML (server-visible path)")->required();
    sub->add_option("--grasp", vkc.grasp_index, "Grasp index of the object");
    sub->add_option("--object-xyz", vkc.object_xyz, "Object root position in world, m")->expected(3);
    sub->add_option("--object-yaw", vkc.object_yaw, "Object root yaw about world z, rad");
    sub->add_option("--object-rpy", vkc.object_rpy, "Object root roll pitch yaw, rad (URDF rpy)")->expected(3);
  };
  auto* vkc = app.add_subcommand("vkc", "Load a robot and an object on the server and build their VKC; prints the "
                                        "vkc id and its DoF names (JSON)");
  automoma::cli::VkcSource vkc_source;
  add_vkc_options(vkc, vkc_source);
  vkc->add_option("--grasp-name", vkc_source.grasp_name, "Grasp by name (instead of --grasp)");
  vkc->add_option("--object-joint", vkc_source.object_joints, "Object joint NAME=VALUE at build time, repeatable");
  vkc->add_option("--task-joint", vkc_source.task_joints, "Object joint left actuated, repeatable (default: the object's)");
  vkc->add_option("--constraint", vkc_source.constraint, "Chain constraint: fixed | planar | free (default: the object's declared one)")
      ->check(CLI::IsMember({"fixed", "planar", "free"}));
  auto* plan = app.add_subcommand("plan", "Plan the object's joint --from → --to, or to an object pose --goal-xyz/--goal-rpy, on the server; JSON, exit 4 if unsolved");
  automoma::cli::PlanCommand plan_command;
  add_vkc_options(plan, plan_command.vkc);
  plan->add_option("--joint", plan_command.joint, "Object joint (default: its first joint)");
  plan->add_option("--from", plan_command.from, "Start value of the joint (rad or m)");
  plan->add_option("--to", plan_command.to, "Goal value of the joint (rad or m)");
  plan->add_option("--goal-xyz", plan_command.goal_xyz, "Object pose goal instead: world position (m) of its fixed link")
      ->expected(3);
  plan->add_option("--goal-rpy", plan_command.goal_rpy, "Object pose goal: roll pitch yaw (rad; default 0 0 0)")->expected(3);
  plan->add_option("--seeds", plan_command.num_seeds, "IK seeds (0 = server default)");
  plan->add_option("--random-seed", plan_command.random_seed, "Seed of the random streams");
  plan->add_option("--time-budget", plan_command.time_budget_s, "Per-item budget, s (0 = none)");
  plan->add_option("--scene", plan_command.scene_file, "Scene YAML loaded on the server (default: free space)");
  plan->add_option("--element", plan_command.object_element, "Scene element that is the object");
  auto* validate = app.add_subcommand("validate", "Validate a trajectory JSON (from `plan`) on the server; exit 4 if invalid");
  automoma::cli::ValidateCommand validate_command;
  add_vkc_options(validate, validate_command.vkc);
  validate->add_option("trajectory", validate_command.trajectory_file, "Trajectory JSON")->required();
  bool no_limits = false, no_collision = false;
  validate->add_flag("--no-limits", no_limits, "Skip position/velocity/acceleration limits");
  validate->add_flag("--no-collision", no_collision, "Skip exact collision checks");
  validate->add_flag("--strict", validate_command.strict, "1 mm / 0.01 rad drift thresholds");
  validate->add_option("--scene", validate_command.scene_file, "Scene YAML loaded on the server (default: free space)");
  validate->add_option("--element", validate_command.object_element, "Scene element that is the object");
  auto* generate = app.add_subcommand("generate", "Run a dataset job (configs/jobs/*.yaml); --local: in-process");
  automoma::cli::GenerateArgs generate_args;
  bool generate_local = false;
  uint64_t generate_seed = 0;
  generate->add_option("job", generate_args.job_file, "Job YAML")->required();
  generate->add_flag("--local", generate_local, "Run in this process instead of on --server");
  generate->add_flag("--resume", generate_args.resume, "Continue the job in its output directory");
  generate->add_option("--out", generate_args.output_dir, "Output directory (overrides output.dir)");
  auto* generate_seed_option = generate->add_option("--seed", generate_seed, "Base seed (overrides seed)");
  generate->add_option("--threads", generate_args.num_threads, "Units planned concurrently")->capture_default_str();
  generate->add_option("--planner", generate_args.planner, "tasks | synthetic (pipeline tests: stand-in data)")
      ->capture_default_str();
  generate->add_option("--synthetic-delay-ms", generate_args.synthetic_delay_ms, "Sleep per synthetic item (tests)");
  generate->add_option("--ik-order", generate_args.ik_order,
                       "IK rounds of the tasks planner: costs-first | filter-first (local runs)");
  // automoma scene generate --level N --seed S [--out FILE]: procedural kitchens (local).
  auto* scene = app.add_subcommand("scene", "Scene tools (local)");
  scene->require_subcommand(1);
  auto* scene_generate = scene->add_subcommand("generate", "Procedural kitchen (levels 1-6) as scene YAML (local)");
  automoma::cli::SceneGenerateArgs scene_args;
  scene_generate->add_option("--level", scene_args.level, "Complexity level 1..6")->required();
  scene_generate->add_option("--seed", scene_args.seed, "Layout seed")->capture_default_str();
  scene_generate->add_option("--out", scene_args.out, "Output YAML file (default: stdout)");
  scene_generate->add_option("--objects", scene_args.objects_dir, "Object config directory (default: configs/objects)");
  CLI11_PARSE(app, argc, argv);

  if (*scene_generate) {
    const absl::Status status = automoma::cli::SceneGenerate(scene_args, std::cout, std::cerr);
    return status.ok() ? 0 : Fail(status);
  }

  if (*generate) {
    if (*generate_seed_option) generate_args.seed = generate_seed;
    if (!generate_local) {  // server mode: the GenerateDataset RPC
      automoma::Client client(options);
      const absl::Status status = automoma::cli::RunGenerateOnServer(client, generate_args, std::cout, std::cerr);
      return status.ok() ? 0 : Fail(status);
    }
    const absl::Status status = automoma::cli::RunGenerate(generate_args, std::cout, std::cerr);
    return status.ok() ? 0 : Fail(status);
  }

  if (*fk && server_option->count() > 0) {  // server mode: the ForwardKinematics RPC
    if (!vkc_files.empty()) {
      return Fail(absl::InvalidArgumentError(
          "fk --server takes a robot file; --vkc is local only (drop --server)"));
    }
    automoma::Client client(options);
    const absl::Status status =
        automoma::cli::ForwardKinematicsOnServer(client, {source.file, fk_joints, fk_links}, std::cout);
    return status.ok() ? 0 : Fail(status);
  }
  if (*inspect || *fk) {
    if (vkc_files.size() == 2) {
      source.vkc_robot = vkc_files[0];
      source.vkc_object = vkc_files[1];
    } else if (source.file.empty()) {
      return Fail(absl::InvalidArgumentError("give a URDF/robot YAML file, or --vkc ROBOT.yaml OBJECT.yaml"));
    }
    const absl::Status status = *inspect ? automoma::cli::Inspect(source, std::cout)
                                         : automoma::cli::ForwardKinematicsJson(source, fk_joints, fk_links, std::cout);
    return status.ok() ? 0 : Fail(status);
  }

  automoma::Client client(options);
  if (*info) {
    auto result = client.GetServerInfo();
    if (!result.ok()) return Fail(result.status());
    std::string json;
    google::protobuf::util::JsonPrintOptions print;
    print.add_whitespace = true;
    print.preserve_proto_field_names = true;
    (void)google::protobuf::util::MessageToJsonString(*result, &json, print);
    std::cout << json;
    return 0;
  }
  if (*health) {
    auto result = client.CheckHealth(health_service);
    if (!result.ok()) return Fail(result.status());
    const char* names[] = {"SERVING", "NOT_SERVING", "SERVICE_UNKNOWN"};
    std::cout << names[static_cast<int>(*result)] << "\n";
    return *result == automoma::HealthState::kServing ? 0 : 3;
  }
  if (*load || *cache || *evict) {
    auto print = [](const google::protobuf::Message& message) {
      std::string json;
      google::protobuf::util::JsonPrintOptions options;
      options.add_whitespace = true;
      options.preserve_proto_field_names = true;
      (void)google::protobuf::util::MessageToJsonString(message, &json, options);
      std::cout << json;
    };
    if (*load) {
      const std::string path = std::filesystem::absolute(load_path).lexically_normal().string();
      absl::Status status;
      if (load_kind == "robot") {
        auto r = client.LoadRobot(path);
        status = r.status();
        if (r.ok()) print(*r);
      } else if (load_kind == "object") {
        auto r = client.LoadObject(path);
        status = r.status();
        if (r.ok()) print(*r);
      } else {
        auto r = client.LoadScene(path);
        status = r.status();
        if (r.ok()) print(*r);
      }
      return status.ok() ? 0 : Fail(status);
    }
    if (*cache) {
      automoma::v1::ListCacheRequest request;
      request.set_kind(cache_kind);
      auto r = client.Call(client.stub(), &automoma::v1::Planner::Stub::ListCache, request);
      if (!r.ok()) return Fail(r.status());
      print(*r);
      return 0;
    }
    if (evict_ids.empty() && !evict_all) return Fail(absl::InvalidArgumentError("give entry ids or --all"));
    automoma::v1::EvictRequest request;
    for (const std::string& id : evict_ids) request.add_ids(id);
    request.set_all(evict_all);
    auto r = client.Call(client.stub(), &automoma::v1::Planner::Stub::Evict, request);
    if (!r.ok()) return Fail(r.status());
    print(*r);
    return 0;
  }
  if (*vkc) {
    const absl::Status status = automoma::cli::BuildVkcCommand(client, vkc_source, std::cout);
    return status.ok() ? 0 : Fail(status);
  }
  if (*ik) {
    bool solved = false;
    const absl::Status status = automoma::cli::SolveIkCommand(client, ik_command, std::cout, &solved);
    if (!status.ok()) return Fail(status);
    return solved ? 0 : 4;
  }
  if (*plan || *validate) {
    validate_command.check_limits = !no_limits;
    validate_command.check_collision = !no_collision;
    bool ok = false;
    const absl::Status status = *plan ? automoma::cli::PlanCommandRun(client, plan_command, std::cout, &ok)
                                      : automoma::cli::ValidateCommandRun(client, validate_command, std::cout, &ok);
    if (!status.ok()) return Fail(status);
    return ok ? 0 : 4;
  }
  if (*metrics) {
    auto body = automoma::HttpGet(metrics_address, "/metrics");
    if (!body.ok()) return Fail(body.status());
    std::istringstream lines(*body);
    for (std::string line; std::getline(lines, line);) {
      if (metrics_grep.empty() || line.rfind(metrics_grep, 0) == 0) std::cout << line << "\n";
    }
    return 0;
  }
  return 0;
}
