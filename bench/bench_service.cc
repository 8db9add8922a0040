// bench_service: SolveIk throughput (goals/s) and latency (p50/p99) of the
// real server over a real socket, against the number of concurrent clients,
// with dynamic batching on and off in the same run.
//
//   build/bin/bench_service [--clients 1,4,16,64] [--duration-s 3] [--seeds 16]
//                           [--goals-per-call 1] [--threads 2] [--batch-wait-us W] [--plan]
//                           [--plan-clients 1,2,4] [--address HOST:PORT]
//
// --plan adds Plan rows (--plan-clients, default 1, 2, 4): one item per call, the wall-cabinet
// door from 0 to 0.8 rad in free space, 32 IK seeds, random_seed varied.
//
// Without --address it starts build/bin/automoma-server twice (--batching on,
// then off; --threads workers each). With --address it measures that server
// once (whatever its batching). Every call is one SolveIk request of
// `goals-per-call` reachable summit_franka TCP poses (FK of random
// configurations), `seeds` seeds, a 60 s deadline; each client issues calls
// back to back for `duration-s`.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "client/client.h"
#include "engine/kinematics/robot.h"
#include "tests/service/server_process.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::vector<int> clients = {1, 4, 16, 64};
  double duration_s = 3.0;
  int seeds = 16;
  int goals_per_call = 1;
  int threads = 2;
  int batch_wait_us = -1;  // -1 = the server's default
  bool plan = false;       // also measure Plan (door, free space)
  std::vector<int> plan_clients = {1, 2, 4};
  std::string address{};
};

bool ParseArgs(int argc, char** argv, Args& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--clients" || a == "--plan-clients") {
      std::vector<int>& list = a == "--clients" ? args.clients : args.plan_clients;
      list.clear();
      for (auto part : absl::StrSplit(next(), ',')) {
        int c = 0;
        if (!absl::SimpleAtoi(part, &c) || c < 1) return false;
        list.push_back(c);
      }
    } else if (a == "--duration-s") {
      if (!absl::SimpleAtod(next(), &args.duration_s)) return false;
    } else if (a == "--seeds") {
      if (!absl::SimpleAtoi(next(), &args.seeds)) return false;
    } else if (a == "--goals-per-call") {
      if (!absl::SimpleAtoi(next(), &args.goals_per_call)) return false;
    } else if (a == "--threads") {
      if (!absl::SimpleAtoi(next(), &args.threads)) return false;
    } else if (a == "--plan") {
      args.plan = true;
    } else if (a == "--batch-wait-us") {
      if (!absl::SimpleAtoi(next(), &args.batch_wait_us)) return false;
    } else if (a == "--address") {
      args.address = next();
    } else {
      return false;
    }
  }
  return true;
}

struct Row {
  std::string mode;
  int clients = 0;
  int64_t calls = 0, goals = 0, errors = 0;
  double seconds = 0, p50_ms = 0, p99_ms = 0, success = 0;
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

template <typename Request, typename Response>
Row Measure(const std::string& address, const std::string& mode, int clients,
            const std::vector<Request>& requests, const Args& args,
            grpc::Status (automoma::v1::Planner::Stub::*method)(grpc::ClientContext*,
                                                                const Request&, Response*)) {
  std::vector<std::vector<double>> latencies(clients);
  std::vector<int64_t> goals(clients, 0), errors(clients, 0), solved(clients, 0);
  const auto start = Clock::now();
  const auto stop = start + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(args.duration_s));
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      automoma::Client client({.address = address, .deadline_s = 60, .max_attempts = 1});
      for (size_t k = c; Clock::now() < stop; k += clients) {
        const auto& request = requests[k % requests.size()];
        const auto t0 = Clock::now();
        auto response = client.Call(client.stub(), method, request);
        latencies[c].push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!response.ok()) {
          ++errors[c];
          continue;
        }
        goals[c] += response->results_size();
        for (const auto& r : response->results()) solved[c] += r.status() == automoma::v1::SUCCESS;
      }
    });
  }
  for (auto& t : threads) t.join();
  Row row;
  row.mode = mode;
  row.clients = clients;
  row.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<double> all;
  for (int c = 0; c < clients; ++c) {
    all.insert(all.end(), latencies[c].begin(), latencies[c].end());
    row.goals += goals[c];
    row.errors += errors[c];
    row.success += solved[c];
  }
  row.calls = all.size();
  row.success = row.goals ? row.success / row.goals : 0;
  row.p50_ms = Percentile(all, 0.50);
  row.p99_ms = Percentile(all, 0.99);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!ParseArgs(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: bench_service [--clients 1,4,16,64] [--duration-s S] [--seeds N] "
                 "[--goals-per-call G] "
                 "[--threads T] [--batch-wait-us W] [--plan] [--plan-clients 1,2,4] [--address "
                 "HOST:PORT]\n");
    return 2;
  }
  const std::string robot_yaml =
      std::string(AUTOMOMA_SOURCE_DIR) + "/configs/robots/summit_franka.yaml";
  auto config = automoma::ReadRobotConfigFile(robot_yaml);
  if (!config.ok())
    return std::fprintf(stderr, "%s\n", std::string(config.status().message()).c_str()), 1;
  auto robot = automoma::AssembleRobot(*config);
  if (!robot.ok())
    return std::fprintf(stderr, "%s\n", std::string(robot.status().message()).c_str()), 1;

  // Reachable targets: TCP poses at random configurations (fixed seed).
  const automoma::Model& model = robot->model;
  automoma::Data data(model);
  std::mt19937 rng(1);
  std::vector<Eigen::Isometry3d> targets;
  for (int k = 0; k < 256; ++k) {
    Eigen::VectorXd q(model.num_dofs);
    for (int i = 0; i < model.num_dofs; ++i) {
      const double lo = std::isfinite(model.lower[i]) ? model.lower[i] : -3.0;
      const double hi = std::isfinite(model.upper[i]) ? model.upper[i] : 3.0;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    automoma::ForwardKinematics(model, data, q);
    targets.push_back(data.X_WL[robot->end_effector]);
  }

  std::vector<Row> rows;
  auto run_against = [&](const std::string& address, const std::string& mode) -> bool {
    automoma::Client client({.address = address, .deadline_s = 30});
    auto loaded = client.LoadRobot(robot_yaml);
    if (!loaded.ok()) {
      std::fprintf(stderr, "LoadRobot: %s\n", std::string(loaded.status().message()).c_str());
      return false;
    }
    std::vector<automoma::v1::SolveIkRequest> requests;
    for (size_t k = 0; k + args.goals_per_call <= targets.size(); k += args.goals_per_call) {
      std::vector<automoma::IkGoalSpec> goals;
      for (int g = 0; g < args.goals_per_call; ++g)
        goals.push_back({.link = "panda_tcp", .X_WL = targets[k + g]});
      automoma::v1::IkOptions options;
      options.set_num_seeds(args.seeds);
      options.set_random_seed(k);
      auto request = automoma::MakeSolveIkRequest(loaded->robot_id(), {}, goals, options);
      if (!request.ok()) return false;
      requests.push_back(*request);
    }
    const auto solve_ik = &automoma::v1::Planner::Stub::SolveIk;
    (void)Measure(address, mode, 1, requests, Args{.duration_s = 0.3}, solve_ik);  // warm-up
    for (int c : args.clients) rows.push_back(Measure(address, mode, c, requests, args, solve_ik));
    if (!args.plan) return true;
    // Plan: the wall-cabinet door (front_center grasp, cabinet at (1.1, 0, 0.9)) from 0 to 0.8 rad, free space.
    automoma::v1::LoadObjectRequest load;
    load.mutable_config()->set_path(std::string(AUTOMOMA_SOURCE_DIR) +
                                    "/configs/objects/wall_cabinet.yaml");
    auto object = client.Call(client.stub(), &automoma::v1::Planner::Stub::LoadObject, load);
    if (!object.ok()) return false;
    automoma::v1::BuildVkcRequest build;
    build.set_robot_id(loaded->robot_id());
    build.set_object_id(object->object_id());
    for (int g = 0; g < object->grasps_size(); ++g) {
      if (object->grasps(g).name() == "front_center") build.set_grasp_index(g);
    }
    build.mutable_x_wo()->mutable_position()->set_x(1.1);
    build.mutable_x_wo()->mutable_position()->set_z(0.9);
    auto vkc = client.Call(client.stub(), &automoma::v1::Planner::Stub::BuildVkc, build);
    if (!vkc.ok()) return false;
    std::vector<automoma::v1::PlanRequest> plans;
    for (int k = 0; k < 64; ++k) {
      automoma::v1::PlanRequest plan;
      plan.set_vkc_id(vkc->vkc_id());
      auto* item = plan.add_items();
      item->mutable_start_object()->add_names(object->joint_names(0));
      item->mutable_start_object()->add_values(0.0);
      item->mutable_goal_object()->add_names(object->joint_names(0));
      item->mutable_goal_object()->add_values(0.8);
      plan.mutable_options()->set_num_seeds(32);
      plan.mutable_options()->set_random_seed(k);
      plans.push_back(plan);
    }
    const auto plan_method = &automoma::v1::Planner::Stub::Plan;
    (void)Measure(address, mode, 1, plans, Args{.duration_s = 0.5},
                  plan_method);  // builds the planning context
    for (int c : args.plan_clients) {
      Row row = Measure(address, mode, c, plans, args, plan_method);
      row.mode += " (Plan)";
      rows.push_back(row);
    }
    return true;
  };

  if (!args.address.empty()) {
    if (!run_against(args.address, "external")) return 1;
  } else {
    for (const char* batching : {"on", "off"}) {
      std::vector<std::string> flags = {
          "--config",    std::string(AUTOMOMA_SOURCE_DIR) + "/configs/server.yaml",
          "--threads",   std::to_string(args.threads),
          "--batching",  batching,
          "--log-level", "warning"};
      if (args.batch_wait_us >= 0)
        flags.insert(flags.end(), {"--batch-wait-us", std::to_string(args.batch_wait_us)});
      automoma::testing::ServerProcess server(flags);
      if (!server.started()) {
        std::fprintf(stderr, "server: %s\n", server.error().c_str());
        return 1;
      }
      if (!run_against(server.grpc_address(), std::string("batching ") + batching)) return 1;
    }
  }

  std::printf(
      "SolveIk, summit_franka TCP pose goals, %d seeds/goal, %d goal(s)/call, %.1f s per row, "
      "server threads %d, "
      "batch wait %s us\n",
      args.seeds, args.goals_per_call, args.duration_s, args.threads,
      args.batch_wait_us >= 0 ? std::to_string(args.batch_wait_us).c_str()
                              : "the server default (0)");
  std::printf("| mode | clients | calls | items/s | p50 ms | p99 ms | solved | errors |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (const Row& r : rows) {
    std::printf("| %s | %d | %lld | %.0f | %.2f | %.2f | %.1f %% | %lld |\n", r.mode.c_str(),
                r.clients, static_cast<long long>(r.calls), r.goals / r.seconds, r.p50_ms, r.p99_ms,
                100.0 * r.success, static_cast<long long>(r.errors));
  }
  return 0;
}
