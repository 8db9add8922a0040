// bench_motion: robot-only planning over gRPC against the real server
// (PlanMotion with joint goals), on the MotionBenchMaker Panda problems and
// the Franka cluttered table, with OMPL RRTConnect + simplification as the
// peer in the same run, every returned path re-checked by an independent
// exact check in this process.
//
//   build/bin/bench_motion [--mbm FILE.json ...] [--table-problems 100] [--limit N]
//                          [--threads 1] [--server build/bin/automoma-server]
//                          [--srdf FILE] [--ompl-time 1.0] [--repeat 1] [--seed 1]
//                          [--verbose]
//
// Server. build/bin/automoma-server (--server) started here as a child on
// ephemeral localhost ports with a temporary config: worker_threads =
// --threads (1: the "1 core" figures are one worker), asset_roots = the
// shared assets folder and the temporary folder, log level warning.
//
// Robot. The shared cuRobo Franka (franka_panda_curobo/franka_panda.urdf),
// fixed base at the world origin = panda_link0, end effector panda_hand,
// fingers locked. MotionBenchMaker poses the fingers at 0.065 m, beyond the
// URDF's upper limit of 0.04 m: they are clamped to the limit (said in the
// output). A robot config YAML written into the temporary folder names the
// cuRobo YAML (franka_curobo_v2.yml) as `curobo:`, so the server reads its
// collision spheres from it; LoadRobot by server path.
//
// Problem sets (families).
//  - MotionBenchMaker (--mbm; default every *.json in
//    ../shared/benchmarks/motionbenchmaker/, skipped with a message when
//    absent): the file's stem is the family. Per problem: its obstacles as
//    a scene YAML (boxes, cylinders, spheres; quat_wxyz turned into the
//    scene's rpy, R = Rz(y) Ry(p) Rx(r); the text is parsed back here and
//    every pose compared with the quaternion's) sent inline by LoadScene,
//    then PlanMotion(start, goal_joints) with the server's default options
//    (only scene_id set), then the scene is evicted.
//  - table: the cluttered table of bench_plan_franka (bench/franka_planning.h)
//    and its problem generator (uniform configurations free by the
//    independent checker below, pairs whose straight segment collides;
//    --table-problems, --seed). One LoadScene, then one PlanMotion per problem.
//  --limit N keeps the first N problems of every family.
//
// Success = the server answered SUCCESS AND the independent check below
// accepts the returned trajectory (the server validates what it returns;
// this re-checks it with code the server does not run). Independent check,
// the MotionBenchMaker rule: the returned samples (n × K, as received),
// densified by linear interpolation so no joint moves more than 0.01 rad
// between checked states; every state within the hard joint limits and free
// by collision::ExactChecker (FCL on the URDF collision meshes against the
// exact obstacle primitives built from the JSON / the table's shapes, and
// robot against itself); first and last sample at the start and goal
// (1e-6 rad). Self collision: every link pair is checked except the adjacent
// ones (same rigid body or one joint apart: the locked fingers and the hand
// are one body) and the <disable_collisions> pairs of the MoveIt SRDF given
// by --srdf (default: the first *.srdf under
// ../shared/assets/panda_moveit_resources). Without an SRDF only adjacent
// pairs are skipped: stricter than the MBM rule, said in the output. The
// cuRobo YAML's self_collision_ignore is NOT used here (it is the server's
// sphere model's rule, not MBM's).
//
// Timing. RPC ms = wall time of the PlanMotion call measured here (client
// side, over the socket); server ms = PlanResult.plan_time_s. The FIRST
// PlanMotion on a freshly loaded scene builds the server's planning context;
// with --repeat 1 (default) an identical second PlanMotion follows (warm
// context) and the table reports first − second per problem ("first Plan on
// a new scene"). Success and the main latency columns are the first call's.
//
// Peer ("ompl", this process, 1 thread): RRTConnect + simplifySolution over
// the SAME ExactChecker as the independent check (states: Check; edges:
// CheckMotion at 1 cm of robot-point travel), solve limit --ompl-time s,
// the same problems, the same independent check.
//
// Results and reading: bench/RESULTS.md "Robot-only planning:
// MotionBenchMaker and the Franka table over gRPC (issue 15)".

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "absl/strings/numbers.h"
#include "bench/franka_planning.h"
#include "client/client.h"
#include "engine/collision/exact_checker.h"
#include "engine/collision/self_collision.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/srdf.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/scene/scene.h"
#include "tests/service/server_process.h"

#if AUTOMOMA_HAVE_OMPL
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

namespace {

using namespace automoma;
using bench::Percentile;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Args {
  std::vector<std::string> mbm;
  bool mbm_given = false;
  int table_problems = 100;
  int limit = -1;  // per family; -1 = all
  int threads = 1;
  std::string server;
  std::string srdf;
  double ompl_time = 1.0;
  bool repeat = true;
  unsigned seed = 1;
  bool verbose = false;
};

bool ParseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](auto& out) {
      if (i + 1 >= argc) return false;
      const std::string v = argv[++i];
      if constexpr (std::is_same_v<std::decay_t<decltype(out)>, std::string>) {
        out = v;
        return true;
      } else if constexpr (std::is_same_v<std::decay_t<decltype(out)>, double>) {
        return absl::SimpleAtod(v, &out);
      } else {
        return absl::SimpleAtoi(v, &out);
      }
    };
    bool ok = true;
    if (k == "--mbm") {
      a.mbm_given = true;
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
        a.mbm.push_back(argv[++i]);
    } else if (k == "--table-problems") {
      ok = value(a.table_problems);
    } else if (k == "--limit") {
      ok = value(a.limit);
    } else if (k == "--threads") {
      ok = value(a.threads);
    } else if (k == "--server") {
      ok = value(a.server);
    } else if (k == "--srdf") {
      ok = value(a.srdf);
    } else if (k == "--ompl-time") {
      ok = value(a.ompl_time);
    } else if (k == "--repeat") {
      int r = 1;
      ok = value(r);
      a.repeat = r != 0;
    } else if (k == "--seed") {
      ok = value(a.seed);
    } else if (k == "--verbose") {
      a.verbose = true;
    } else {
      ok = false;
    }
    if (!ok) {
      std::fprintf(stderr, "bad or unknown option %s\n", k.c_str());
      return false;
    }
  }
  return true;
}

template <typename T>
T OrDie(absl::StatusOr<T> v, const std::string& what) {
  if (!v.ok()) {
    std::fprintf(stderr, "%s: %s\n", what.c_str(), v.status().ToString().c_str());
    std::exit(1);
  }
  return *std::move(v);
}

// A folder under the system temp dir, removed with its contents at exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "bench_motion_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::exit(1);
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::string path_;
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// rpy with R = Rz(y) Ry(p) Rx(r) (the scene's URDF convention).
Eigen::Vector3d Rpy(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return {ypr[2], ypr[1], ypr[0]};
}

// The scene YAML (engine/scene/scene.h) of a world of primitives.
std::string SceneYaml(const std::string& name, const collision::CollisionWorld& world) {
  std::ostringstream y;
  y << "name: " << name << "\nelements:\n";
  for (const collision::WorldElement& e : world.elements) {
    const Eigen::Vector3d p = e.X_WG.translation(), rpy = Rpy(e.X_WG.rotation());
    y << "  - {name: " << e.name << ", ";
    const Geometry& g = e.geometry;
    switch (g.kind) {
      case Geometry::Kind::kBox:
        y << "type: box, size: [" << Num(g.box_size.x()) << ", " << Num(g.box_size.y()) << ", "
          << Num(g.box_size.z()) << "]";
        break;
      case Geometry::Kind::kCylinder:
        y << "type: cylinder, radius: " << Num(g.radius) << ", length: " << Num(g.length);
        break;
      case Geometry::Kind::kSphere:
        y << "type: sphere, radius: " << Num(g.radius);
        break;
      case Geometry::Kind::kMesh:
        std::fprintf(stderr, "SceneYaml: meshes are not written\n");
        std::exit(1);
    }
    y << ", xyz: [" << Num(p.x()) << ", " << Num(p.y()) << ", " << Num(p.z()) << "], rpy: ["
      << Num(rpy.x()) << ", " << Num(rpy.y()) << ", " << Num(rpy.z()) << "]}\n";
  }
  return y.str();
}

// Largest pose difference (m for the position; rad-ish: Frobenius norm of
// the rotation difference) between the world and the scene parsed back.
double SceneRoundTripError(const std::string& yaml, const collision::CollisionWorld& world) {
  const SceneDescription scene = OrDie(ParseScene(yaml, "", "bench_motion scene"), "ParseScene");
  double worst = 0.0;
  for (const collision::WorldElement& e : world.elements) {
    const SceneElement* s = scene.FindElement(e.name);
    if (s == nullptr) return INFINITY;
    worst = std::max({worst, (s->X_WE.translation() - e.X_WG.translation()).norm(),
                      (s->X_WE.rotation() - e.X_WG.rotation()).norm()});
  }
  return worst;
}

struct Problem {
  int index = 0;  // MBM file number, or the table problem's number
  Eigen::VectorXd start, goal;
  // The JSON's checks.straight_line_exact: "free", "world_collision", ...
  // ("" when absent), to cross-check the independent check.
  std::string straight_line;
};

struct Family {
  std::string name;
  bool per_problem_scene = true;                  // MBM: a scene per problem; table: one
  std::vector<collision::CollisionWorld> worlds;  // one per problem, or one
  std::vector<Problem> problems;
  const collision::CollisionWorld& World(size_t i) const {
    return per_problem_scene ? worlds[i] : worlds[0];
  }
};

// Reads one MotionBenchMaker JSON file (format mbm-heldout-v1, README beside it).
Family ReadMbm(const std::string& path, const Model& model, double* finger_value) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.contains("problems")) {
    std::fprintf(stderr, "%s: not an MBM JSON file\n", path.c_str());
    std::exit(1);
  }
  Family f;
  f.name = fs::path(path).stem().string();
  std::vector<int> dof_of;  // JSON joint k → model DoF
  for (const auto& name : j.at("joint_names")) {
    const int d = model.DofIndex(name.get<std::string>());
    if (d < 0) {
      std::fprintf(stderr, "%s: joint %s is not a DoF of the robot\n", path.c_str(),
                   name.get<std::string>().c_str());
      std::exit(1);
    }
    dof_of.push_back(d);
  }
  if (static_cast<int>(dof_of.size()) != model.num_dofs) {
    std::fprintf(stderr, "%s: %zu joints, the robot has %d DoF\n", path.c_str(), dof_of.size(),
                 model.num_dofs);
    std::exit(1);
  }
  for (const auto& p : j.at("problems")) {
    Problem pr;
    pr.index = p.at("index").get<int>();
    pr.start.resize(model.num_dofs);
    pr.goal.resize(model.num_dofs);
    for (size_t k = 0; k < dof_of.size(); ++k) {
      pr.start[dof_of[k]] = p.at("start")[k].get<double>();
      pr.goal[dof_of[k]] = p.at("goal")[k].get<double>();
    }
    if (p.contains("checks") && p.at("checks").contains("straight_line_exact"))
      pr.straight_line = p.at("checks").at("straight_line_exact").get<std::string>();
    if (p.contains("start_other_joints")) {
      for (const auto& [joint, v] : p.at("start_other_joints").items()) {
        if (joint.find("finger") != std::string::npos) *finger_value = v.get<double>();
      }
    }
    collision::CollisionWorld w;
    for (const auto& o : p.at("obstacles")) {
      const auto& q = o.at("quat_wxyz");
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                      q[3].get<double>())
                       .normalized()
                       .toRotationMatrix();
      X.translation() = Eigen::Vector3d(o.at("xyz")[0].get<double>(), o.at("xyz")[1].get<double>(),
                                        o.at("xyz")[2].get<double>());
      const std::string type = o.at("type").get<std::string>();
      const std::string name = o.at("name").get<std::string>();
      if (type == "box") {
        const auto& s = o.at("size");
        w.AddBox(name, {s[0].get<double>(), s[1].get<double>(), s[2].get<double>()}, X);
      } else if (type == "cylinder") {
        w.AddCylinder(name, o.at("radius").get<double>(), o.at("length").get<double>(), X);
      } else if (type == "sphere") {
        w.AddSphere(name, o.at("radius").get<double>(), X);
      } else {
        std::fprintf(stderr, "%s: problem %d: unknown obstacle type %s\n", path.c_str(), pr.index,
                     type.c_str());
        std::exit(1);
      }
    }
    f.worlds.push_back(std::move(w));
    f.problems.push_back(std::move(pr));
  }
  return f;
}

// ---- The independent check (header comment).
struct PathVerdict {
  bool valid = false;
  std::string why;  // category of the first violation ("" when valid)
  std::string detail;
  int states = 0;
};

PathVerdict CheckPath(const collision::ExactChecker& checker, const Problem& p,
                      const Eigen::MatrixXd& X, Data& data, double max_step = 0.01) {
  const Model& m = checker.model();
  PathVerdict v;
  if (X.rows() != m.num_dofs || X.cols() < 1) {
    v.why = "empty";
    return v;
  }
  const double e0 = (X.col(0) - p.start).cwiseAbs().maxCoeff();
  const double e1 = (X.col(X.cols() - 1) - p.goal).cwiseAbs().maxCoeff();
  if (e0 > 1e-6 || e1 > 1e-6) {
    v.why = "endpoint";
    v.detail = "start off by " + Num(e0) + " rad, goal by " + Num(e1);
    return v;
  }
  auto check_state = [&](const Eigen::VectorXd& q) -> bool {
    ++v.states;
    for (int d = 0; d < m.num_dofs; ++d) {
      if (!(q[d] >= m.lower[d] && q[d] <= m.upper[d])) {
        v.why = "limits";
        v.detail = m.dof_names[d] + " = " + Num(q[d]);
        return false;
      }
    }
    const collision::CheckResult r = checker.Check(q, data);
    if (!r.in_collision) return true;
    const std::string a = r.pair.link_a_name, b = r.pair.name_b;
    v.why = r.pair.self ? "self " + std::min(a, b) + "-" + std::max(a, b) : "world";
    v.detail = a + " vs " + b + ", depth " + Num(r.penetration_depth) + " m";
    return false;
  };
  if (!check_state(X.col(0))) return v;
  for (Eigen::Index k = 0; k + 1 < X.cols(); ++k) {
    const Eigen::VectorXd d = X.col(k + 1) - X.col(k);
    const int n = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / max_step)));
    for (int i = 1; i <= n; ++i) {
      if (!check_state(X.col(k) + (static_cast<double>(i) / n) * d)) {
        v.detail = "segment " + std::to_string(k) + ": " + v.detail;
        return v;
      }
    }
  }
  v.valid = true;
  return v;
}

// The problem itself by the independent check: its start and goal (limits
// and collision; one it rejects makes the problem unsolvable under this
// rule), and the straight joint-space line between them, densified like a
// returned path, against the file's own straight_line_exact verdict.
struct ProblemAudit {
  std::map<std::string, int> endpoint_issues;  // category → count
  int endpoints_rejected = 0, endpoints = 0;
  int lines_checked = 0, lines_agree = 0;
  std::map<std::string, int> line_disagreements;  // "ours/file: category" → count
};

void AuditProblem(const collision::ExactChecker& checker, const Problem& p, Data& data,
                  const std::string& family, bool verbose, ProblemAudit& audit) {
  for (const Eigen::VectorXd* q : {&p.start, &p.goal}) {
    ++audit.endpoints;
    Eigen::MatrixXd one(q->size(), 1);
    one.col(0) = *q;
    Problem at = p;
    at.start = at.goal = *q;
    const PathVerdict v = CheckPath(checker, at, one, data);
    if (v.valid) continue;
    ++audit.endpoints_rejected;
    ++audit.endpoint_issues[(q == &p.start ? "start " : "goal ") + v.why];
    if (verbose)
      std::printf("  %s %d: %s rejected: %s\n", family.c_str(), p.index,
                  q == &p.start ? "start" : "goal", v.detail.c_str());
  }
  if (p.straight_line.empty()) return;
  Eigen::MatrixXd line(p.start.size(), 2);
  line << p.start, p.goal;
  const PathVerdict v = CheckPath(checker, p, line, data);
  const bool file_free = p.straight_line == "free";
  ++audit.lines_checked;
  audit.lines_agree += v.valid == file_free;
  if (v.valid != file_free) {
    ++audit.line_disagreements[v.valid ? "free here, " + p.straight_line + " in the file"
                                       : v.why + " here, free in the file"];
    if (verbose)
      std::printf("  %s %d: straight line %s here (%s), %s in the file\n", family.c_str(), p.index,
                  v.valid ? "free" : "rejected", v.detail.c_str(), p.straight_line.c_str());
  }
}

// ---- One family's outcomes.
struct Outcome {
  bool rpc_ok = false;
  std::string status;  // ItemStatus name, or "RPC <code>"
  std::string source;  // PlanSource name of a SUCCESS
  bool server_success = false;
  PathVerdict verdict;  // of a SUCCESS
  double rpc_ms = NAN, server_ms = NAN;
  double warm_rpc_ms = NAN, warm_server_ms = NAN;
  double load_scene_ms = NAN;
  bool warm_success = false;
  int spline_repairs = 0;
  bool endpoint_override = false;
  // Peer.
  bool peer_solved = false;
  PathVerdict peer_verdict;
  double peer_ms = NAN;
};

bool Valid(const Outcome& o) { return o.server_success && o.verdict.valid; }

struct Aggregate {
  std::string name;
  std::vector<const Outcome*> all;
};

std::string Counts(const std::map<std::string, int>& c) {
  std::string s;
  for (const auto& [k, n] : c) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(n);
  return s.empty() ? "-" : s;
}

std::vector<double> Collect(const Aggregate& a, double Outcome::*field) {
  std::vector<double> v;
  for (const Outcome* o : a.all) {
    if (std::isfinite(o->*field)) v.push_back(o->*field);
  }
  return v;
}

void PrintServerRow(const Aggregate& a) {
  const int n = static_cast<int>(a.all.size());
  int ok = 0, server_ok = 0, rejected = 0;
  std::map<std::string, int> failures, sources, rejected_why;
  for (const Outcome* o : a.all) {
    ok += Valid(*o);
    server_ok += o->server_success;
    if (o->server_success) {
      ++sources[o->source];
      if (!o->verdict.valid) {
        ++rejected;
        ++rejected_why[o->verdict.why];
      }
    } else {
      ++failures[o->status];
    }
  }
  if (rejected > 0)
    failures["SUCCESS rejected by the independent check: " + Counts(rejected_why)] = rejected;
  const auto rpc = Collect(a, &Outcome::rpc_ms), srv = Collect(a, &Outcome::server_ms),
             warm = Collect(a, &Outcome::warm_rpc_ms);
  std::printf(
      "| %s | %d | %.2f %% | %.2f %% | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %s | %s |\n",
      a.name.c_str(), n, 100.0 * ok / std::max(1, n), 100.0 * server_ok / std::max(1, n),
      Percentile(rpc, 0.5), Percentile(rpc, 0.95), Percentile(srv, 0.5), Percentile(srv, 0.95),
      Percentile(warm, 0.5), Percentile(warm, 0.95), Counts(failures).c_str(),
      Counts(sources).c_str());
}

void PrintPeerRow(const Aggregate& a) {
  const int n = static_cast<int>(a.all.size());
  int solved = 0, valid = 0;
  std::map<std::string, int> rejected_why;
  std::vector<double> ms_valid;
  for (const Outcome* o : a.all) {
    solved += o->peer_solved;
    valid += o->peer_solved && o->peer_verdict.valid;
    if (o->peer_solved && !o->peer_verdict.valid) ++rejected_why[o->peer_verdict.why];
    if (o->peer_solved && o->peer_verdict.valid) ms_valid.push_back(o->peer_ms);
  }
  const auto ms = Collect(a, &Outcome::peer_ms);
  std::printf("| %s | %d | %.2f %% | %.2f %% | %.1f | %.1f | %.1f | %s |\n", a.name.c_str(), n,
              100.0 * valid / std::max(1, n), 100.0 * solved / std::max(1, n), Percentile(ms, 0.5),
              Percentile(ms, 0.95), Percentile(ms_valid, 0.5), Counts(rejected_why).c_str());
}

void PrintFirstPlanRow(const Aggregate& a) {
  std::vector<double> diff, first_rpc, warm_rpc, diff_server;
  int same_status = 0;
  for (const Outcome* o : a.all) {
    // Only first calls that followed a LoadScene.
    if (!std::isfinite(o->warm_rpc_ms) || !std::isfinite(o->load_scene_ms)) continue;
    first_rpc.push_back(o->rpc_ms);
    warm_rpc.push_back(o->warm_rpc_ms);
    diff.push_back(o->rpc_ms - o->warm_rpc_ms);
    diff_server.push_back(o->server_ms - o->warm_server_ms);
    same_status += o->warm_success == o->server_success;
  }
  const auto load = Collect(a, &Outcome::load_scene_ms);
  std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d |\n", a.name.c_str(),
              diff.size(), Percentile(load, 0.5), Percentile(first_rpc, 0.5),
              Percentile(warm_rpc, 0.5), Percentile(diff, 0.5), Percentile(diff, 0.95),
              Percentile(diff_server, 0.5), same_status);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!ParseArgs(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: bench_motion [--mbm FILE.json ...] [--table-problems N] [--limit N] "
                 "[--threads T] [--server PATH] [--srdf FILE] [--ompl-time S] [--repeat 0|1] "
                 "[--seed S] [--verbose]\n");
    return 2;
  }
  const char* env = std::getenv("AUTOMOMA_SHARED_ASSETS");
  const std::string assets = env && *env ? env : AUTOMOMA_SHARED_ASSETS_DIR;
  const std::string urdf = assets + "/franka_panda_curobo/franka_panda.urdf";
  const std::string curobo = assets + "/franka_panda_curobo/franka_curobo_v2.yml";
  if (!fs::exists(urdf) || !fs::exists(curobo)) {
    std::printf(
        "bench_motion: skipped, %s or its cuRobo YAML not found (set AUTOMOMA_SHARED_ASSETS)\n",
        urdf.c_str());
    return 0;
  }
  if (args.server.empty()) args.server = automoma::testing::ServerBinary();
  if (!args.mbm_given) {
    const fs::path dir = fs::path(assets).parent_path() / "benchmarks" / "motionbenchmaker";
    if (fs::is_directory(dir)) {
      for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".json") args.mbm.push_back(e.path().string());
      }
      std::sort(args.mbm.begin(), args.mbm.end());
    }
    if (args.mbm.empty())
      std::printf("MotionBenchMaker: skipped, no *.json in %s\n", dir.string().c_str());
  }
  if (args.srdf.empty()) {
    const fs::path dir = fs::path(assets) / "panda_moveit_resources";
    std::vector<std::string> found;
    if (fs::is_directory(dir)) {
      for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().extension() == ".srdf") found.push_back(e.path().string());
      }
    }
    std::sort(found.begin(), found.end());
    if (!found.empty()) args.srdf = found.front();
  }
#if AUTOMOMA_HAVE_OMPL
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(args.seed);
#endif

  // ---- The robot: finger value clamped to the URDF, config written for the server.
  const ScratchDir scratch;
  UrdfLoadOptions uo;
  uo.load_visuals = false;
  const KinematicTree urdf_tree = OrDie(LoadUrdfFile(urdf, uo), "LoadUrdfFile");
  const JointDescription* finger = urdf_tree.FindJoint("panda_finger_joint1");
  if (finger == nullptr || !finger->limits) {
    std::fprintf(stderr, "%s: no panda_finger_joint1 with limits\n", urdf.c_str());
    return 1;
  }
  double mbm_finger = 0.065;  // the MBM value (the JSON's start_other_joints overrides it)
  std::vector<Family> families;
  std::vector<std::string> probe_dofs;
  // The Model for reading the JSON joint order; the same config is compiled
  // again below once the finger value is known (joints do not depend on it).
  {
    RobotConfig probe;
    probe.urdf = urdf;
    probe.urdf_options = uo;
    probe.end_effector_link = "panda_hand";
    probe.locked_joints = {{"panda_finger_joint1", 0.0}, {"panda_finger_joint2", 0.0}};
    const RobotDescription r = OrDie(AssembleRobot(probe), "AssembleRobot");
    probe_dofs = r.model.dof_names;
    for (const std::string& file : args.mbm)
      families.push_back(ReadMbm(file, r.model, &mbm_finger));
  }
  const double finger_value = std::clamp(mbm_finger, finger->limits->lower, finger->limits->upper);
  const std::string robot_yaml =
      scratch.Write("franka_mbm.yaml",
                    "# written by bench_motion\nname: franka_panda_mbm\nurdf: " + urdf +
                        "\nmissing_meshes: warn  # the visual .dae files are not shipped\n"
                        "end_effector_link: panda_hand\nlocked_joints: {panda_finger_joint1: " +
                        Num(finger_value) + ", panda_finger_joint2: " + Num(finger_value) +
                        "}\ncurobo: {file: " + curobo + ", lock_joints: false}\n");
  RobotConfig cfg = OrDie(ReadRobotConfigFile(robot_yaml), "ReadRobotConfigFile");
  cfg.urdf_options.load_visuals = false;
  const RobotDescription robot = OrDie(AssembleRobot(cfg), "AssembleRobot");
  const Model& model = robot.model;
  if (model.dof_names != probe_dofs) {
    std::fprintf(stderr, "the robot's DoF order changed with the finger value\n");
    return 1;
  }

  // ---- The independent checker's self rule.
  collision::LinkPairMask mask = collision::AdjacentLinkMask(model);
  std::string self_rule = "adjacent links";
  if (!args.srdf.empty()) {
    const auto entries = OrDie(ReadSrdfDisabledCollisions(args.srdf), "SRDF " + args.srdf);
    std::vector<std::string> warnings;
    collision::IgnoreSrdfPairs(model, entries, mask, &warnings);
    self_rule +=
        " + the " + std::to_string(entries.size()) + " <disable_collisions> of " + args.srdf;
    for (const std::string& w : warnings) std::printf("SRDF: %s\n", w.c_str());
  } else {
    self_rule +=
        " only (no MoveIt SRDF found: stricter than the MBM rule, which also skips the SRDF's "
        "disable_collisions)";
  }
  auto make_checker = [&](const collision::CollisionWorld& world) {
    return OrDie(collision::ExactChecker::Create(robot.tree, model, world, &mask),
                 "ExactChecker::Create");
  };

  // ---- The table family (problems drawn free by the independent checker).
  collision::MotionCheckOptions motion;
  motion.resolution = 0.01;
  int table_drawn = 0;
  if (args.table_problems > 0) {
    Family t;
    t.name = "table";
    t.per_problem_scene = false;
    t.worlds.push_back(bench::FrankaTableScene());
    const collision::ExactChecker checker = make_checker(t.worlds[0]);
    const auto problems = bench::MakeFreeSegmentProblems(checker, args.table_problems, args.seed,
                                                         motion, &table_drawn);
    for (size_t i = 0; i < problems.size(); ++i)
      t.problems.push_back({static_cast<int>(i), problems[i].start, problems[i].goal, ""});
    families.push_back(std::move(t));
  }
  if (args.limit >= 0) {
    for (Family& f : families) {
      if (static_cast<int>(f.problems.size()) > args.limit) {
        f.problems.resize(args.limit);
        if (f.per_problem_scene) f.worlds.resize(args.limit);
      }
    }
  }

  // ---- The server.
  const std::string server_yaml = scratch.Write(
      "server.yaml", "worker_threads: " + std::to_string(args.threads) + "\nasset_roots: [\"" +
                         assets + "\", \"" + scratch.path() + "\"]\nlog_level: warning\n");
  automoma::testing::ServerProcess server({"--config", server_yaml}, args.server);
  if (!server.started()) {
    std::fprintf(stderr, "server %s: %s\n", args.server.c_str(), server.error().c_str());
    return 1;
  }
  Client client({.address = server.grpc_address(), .deadline_s = 120});
  const v1::ServerInfo info = OrDie(client.GetServerInfo(), "GetServerInfo");
  const v1::LoadRobotResponse loaded = OrDie(client.LoadRobot(robot_yaml), "LoadRobot");
  const std::vector<std::string> dof_names(loaded.dof_names().begin(), loaded.dof_names().end());
  if (dof_names != model.dof_names) {
    std::fprintf(stderr, "LoadRobot: the server's DoF order differs from the local model's\n");
    return 1;
  }

  std::printf(
      "bench_motion: server %s (version %s, %u worker thread(s), %s), robot %s: %d DoF, %d "
      "links, fingers locked at %.3f m (MBM: %.3f m, URDF upper limit %.3f m), spheres %s (%u)\n",
      args.server.c_str(), info.version().c_str(), info.worker_threads(), info.backend().c_str(),
      loaded.robot_id().substr(0, 12).c_str(), model.num_dofs, model.num_links, finger_value,
      mbm_finger, finger->limits->upper, loaded.sphere_source().c_str(), loaded.num_spheres());
  std::printf(
      "independent check: 0.01 rad joint steps, limits, ExactChecker world + self (%s; %d robot "
      "geometry pairs checked)\n",
      self_rule.c_str(), make_checker({}).num_self_pairs());
  std::printf(
      "PlanMotion: one item per call, server default options (scene_id only)%s; peer: OMPL "
      "RRTConnect + simplifySolution, %.1f s limit, ExactChecker states, CheckMotion edges at "
      "%.0f mm, 1 thread%s\n",
      args.repeat ? ", each call repeated once (warm context)" : "", args.ompl_time,
      1e3 * motion.resolution,
#if AUTOMOMA_HAVE_OMPL
      ""
#else
      " (NOT BUILT: no OMPL)"
#endif
  );
  for (const Family& f : families) {
    std::printf("family %s: %zu problems%s\n", f.name.c_str(), f.problems.size(),
                f.per_problem_scene
                    ? ", one scene each"
                    : (", one scene; problems drawn from " + std::to_string(table_drawn) +
                       " configurations, seed " + std::to_string(args.seed))
                          .c_str());
  }

  // ---- Runs.
  std::vector<std::vector<Outcome>> outcomes(families.size());
  std::vector<ProblemAudit> audits(families.size());
  double worst_round_trip = 0.0;
  Data data(model);
  for (size_t fi = 0; fi < families.size(); ++fi) {
    const Family& f = families[fi];
    outcomes[fi].resize(f.problems.size());
    std::string scene_id;
    std::optional<collision::ExactChecker> checker;
#if AUTOMOMA_HAVE_OMPL
    std::unique_ptr<bench::OmplPeer> peer;
#endif
    for (size_t i = 0; i < f.problems.size(); ++i) {
      const Problem& p = f.problems[i];
      Outcome& o = outcomes[fi][i];
      if (f.per_problem_scene || i == 0) {
        const std::string yaml = SceneYaml(f.name + "_" + std::to_string(p.index), f.World(i));
        worst_round_trip = std::max(worst_round_trip, SceneRoundTripError(yaml, f.World(i)));
        const auto t0 = Clock::now();
        const v1::LoadSceneResponse scene =
            OrDie(client.LoadScene(InlineAsset{yaml, {}}), "LoadScene " + f.name);
        o.load_scene_ms = MsSince(t0);
        scene_id = scene.scene_id();
#if AUTOMOMA_HAVE_OMPL
        peer.reset();  // it holds the previous checker
#endif
        checker.emplace(make_checker(f.World(i)));
        if (f.per_problem_scene) AuditProblem(*checker, p, data, f.name, args.verbose, audits[fi]);
#if AUTOMOMA_HAVE_OMPL
        peer = std::make_unique<bench::OmplPeer>(*checker,
                                                 bench::OmplPeerOptions{.time_s = args.ompl_time,
                                                                        .motion_validator = "exact",
                                                                        .resolution = 0.005,
                                                                        .motion = motion});
#endif
      }
      v1::PlanOptions options;
      options.set_scene_id(scene_id);
      const std::vector<MotionItemSpec> items = {
          MotionItemSpec{.start = p.start, .goal_joints = p.goal}};
      // The repeat follows the first call on a freshly loaded scene only
      // (the table's later problems find the context warm already).
      const bool repeat = args.repeat && std::isfinite(o.load_scene_ms);
      for (int call = 0; call < (repeat ? 2 : 1); ++call) {
        const auto t0 = Clock::now();
        const auto answers = client.PlanMotion(loaded.robot_id(), dof_names, items, options);
        const double ms = MsSince(t0);
        if (call == 1) {
          o.warm_rpc_ms = ms;
          if (answers.ok() && answers->size() == 1) {
            o.warm_server_ms = 1e3 * (*answers)[0].plan_time_s;
            o.warm_success = (*answers)[0].status == v1::SUCCESS;
          }
          break;
        }
        o.rpc_ms = ms;
        if (!answers.ok()) {
          o.status = "RPC " + std::string(absl::StatusCodeToString(answers.status().code()));
          if (args.verbose || i == 0)
            std::printf("  %s %d: %s\n", f.name.c_str(), p.index,
                        answers.status().ToString().c_str());
          break;
        }
        const PlanAnswer& a = (*answers)[0];
        o.rpc_ok = true;
        o.status = v1::ItemStatus_Name(a.status);
        o.server_ms = 1e3 * a.plan_time_s;
        o.server_success = a.status == v1::SUCCESS;
        o.spline_repairs = a.spline_repairs;
        o.endpoint_override = a.start_exact_override || a.goal_exact_override;
        if (o.server_success) {
          o.source = v1::PlanSource_Name(a.source);
          o.verdict = CheckPath(*checker, p, a.X, data);
        }
        if (args.verbose) {
          std::printf("  %s %d: %s %s %.1f ms (server %.1f ms)%s%s%s%s\n", f.name.c_str(), p.index,
                      o.status.c_str(), o.source.c_str(), o.rpc_ms, o.server_ms,
                      o.server_success
                          ? (o.verdict.valid ? ", independently valid" : ", REJECTED: ")
                          : (": " + a.message).c_str(),
                      o.server_success && !o.verdict.valid ? o.verdict.detail.c_str() : "",
                      o.endpoint_override ? ", exact override" : "",
                      o.spline_repairs ? ", spline repaired" : "");
        }
      }
      if (!repeat) {  // the context was warm already: the first call is the warm figure
        o.warm_rpc_ms = o.rpc_ms;
        o.warm_server_ms = o.server_ms;
        o.warm_success = o.server_success;
      }
#if AUTOMOMA_HAVE_OMPL
      {
        bench::OmplPeerResult r = peer->Plan(p.start, p.goal);
        o.peer_solved = r.solved;
        o.peer_ms = r.ms;
        if (r.solved) o.peer_verdict = CheckPath(*checker, p, r.path, data);
        if (args.verbose) {
          std::printf("  %s %d: ompl %s %.1f ms%s%s\n", f.name.c_str(), p.index,
                      r.solved ? "solved" : "failed", r.ms,
                      r.solved && !o.peer_verdict.valid ? ", REJECTED: " : "",
                      r.solved && !o.peer_verdict.valid ? o.peer_verdict.detail.c_str() : "");
        }
      }
#endif
      if (f.per_problem_scene) (void)client.Evict({scene_id});
    }
    if (!f.per_problem_scene && !scene_id.empty()) (void)client.Evict({scene_id});
  }

  // ---- Tables.
  std::vector<Aggregate> rows;
  Aggregate mbm{"MBM (all files)", {}}, all{"all", {}};
  int num_mbm = 0;
  for (size_t fi = 0; fi < families.size(); ++fi) {
    Aggregate a{families[fi].name, {}};
    for (const Outcome& o : outcomes[fi]) {
      a.all.push_back(&o);
      all.all.push_back(&o);
      if (families[fi].per_problem_scene) mbm.all.push_back(&o);
    }
    num_mbm += families[fi].per_problem_scene;
    rows.push_back(std::move(a));
  }
  if (num_mbm > 1) rows.push_back(mbm);
  if (rows.size() > 1) rows.push_back(all);
  std::printf("scene YAML round trip: largest pose difference %.2g\n", worst_round_trip);
  for (size_t fi = 0; fi < families.size(); ++fi) {
    const ProblemAudit& a = audits[fi];
    if (!families[fi].per_problem_scene) continue;  // the table's: drawn free by this checker
    std::printf(
        "family %s by the independent check: %d of %d starts and goals rejected (%s); the "
        "straight start-goal line agrees with the file's straight_line_exact on %d of %d (%s)\n",
        families[fi].name.c_str(), a.endpoints_rejected, a.endpoints,
        Counts(a.endpoint_issues).c_str(), a.lines_agree, a.lines_checked,
        Counts(a.line_disagreements).c_str());
  }
  std::printf("\n");

  std::printf(
      "PlanMotion over gRPC (success = SUCCESS and independently valid, of the first call on "
      "each scene; ms over all problems; RPC ms of a first call include the server's planning "
      "context build; warm = the repeated call on MBM scenes, the table's later problems)\n");
  std::printf(
      "| family | problems | success | server SUCCESS | median RPC ms | p95 RPC ms | median "
      "server ms | p95 server ms | median warm RPC ms | p95 warm RPC ms | failures | source of "
      "successes |\n");
  std::printf(
      "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |\n");
  for (const Aggregate& a : rows) PrintServerRow(a);

#if AUTOMOMA_HAVE_OMPL
  std::printf(
      "\nPeer: OMPL RRTConnect + simplifySolution, this process, 1 thread (success = solved and "
      "independently valid; ms over all problems)\n");
  std::printf(
      "| family | problems | success | solved | median ms | p95 ms | median ms of successes | "
      "rejected by the independent check |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
  for (const Aggregate& a : rows) PrintPeerRow(a);
#endif

  if (args.repeat) {
    std::printf(
        "\nFirst PlanMotion on a new scene vs an identical second one (warm context), per "
        "problem that follows a LoadScene (the table: its first problem only)\n");
    std::printf(
        "| family | pairs | median LoadScene ms | median first RPC ms | median second RPC ms | "
        "median first − second ms | p95 first − second ms | median first − second server ms | "
        "pairs with the same SUCCESS verdict |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    for (const Aggregate& a : rows) PrintFirstPlanRow(a);
  }
  return 0;
}
