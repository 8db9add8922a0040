#include "client/cli/generate_command.h"

#include <atomic>
#include <csignal>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/dataset/job.h"
#include "engine/dataset/manifest.h"
#include "engine/dataset/pipeline.h"
#include "engine/dataset/task_planner.h"

namespace automoma::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int) { g_stop = true; }

std::string Duration(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const int total = static_cast<int>(s + 0.5);
  if (total >= 3600)
    return absl::StrFormat("%d:%02d:%02d", total / 3600, total / 60 % 60, total % 60);
  return absl::StrFormat("%02d:%02d", total / 60, total % 60);
}

absl::StatusOr<UnitPlanner> MakePlanner(const GenerateArgs& args, const ValidatedJob& job) {
  if (args.planner == "synthetic") return MakeSyntheticPlanner(args.synthetic_delay_ms);
  if (args.planner == "tasks") {
    TaskPlannerOptions options;
    if (args.ik_order == "costs-first") {
      options.plan.ik_filter_first = false;
    } else if (args.ik_order != "filter-first") {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown --ik-order '", args.ik_order, "' (costs-first | filter-first)"));
    }
    return MakeTaskPlanner(job, options);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown --planner '", args.planner, "' (tasks | synthetic)"));
}

void PrintSceneTable(const std::vector<SceneSummary>& scenes, const SceneSummary* total,
                     std::ostream& out) {
  out << absl::StrFormat("%-18s %6s %15s %9s %8s %12s %22s %22s\n", "scene", "units",
                         "valid/attempted", "rechecked", "success", "valid/s/thr",
                         "base travel m (±std)", "arm rotation rad (±)");
  auto row = [&](const SceneSummary& r) {
    out << absl::StrFormat(
        "%-18s %6d %15s %9d %7.1f%% %12.3f %22s %22s\n", r.scene, r.units,
        absl::StrCat(r.valid, "/", r.attempted), r.planner_valid - r.valid, 100.0 * r.success_rate,
        r.valid_per_s, absl::StrFormat("%.3f ± %.3f", r.base_travel_m.mean, r.base_travel_m.stddev),
        absl::StrFormat("%.3f ± %.3f", r.arm_rotation_rad.mean, r.arm_rotation_rad.stddev));
  };
  for (const auto& scene : scenes) row(scene);
  if (total != nullptr && scenes.size() > 1) row(*total);
  // Why items gave no episode, per scene: counts by status and the most
  // frequent message, so a 0-valid job says what to fix.
  for (const auto& scene : scenes) {
    if (scene.failures.empty()) continue;
    std::vector<std::string> parts;
    for (const auto& [status, count] : scene.failures)
      parts.push_back(absl::StrCat(status, " ", count));
    out << absl::StrFormat("failures %-9s %s; most frequent: %s\n", scene.scene,
                           absl::StrJoin(parts, ", "), scene.top_failure);
  }
}

void PrintProgressLine(int units_done, int units_total, int64_t valid, int64_t attempted,
                       double valid_per_s, double eta_s, const std::string& unit,
                       std::ostream& err) {
  err << absl::StrFormat("\r[%d/%d units] valid %d/%d | %.2f valid/s | ETA %s | %s\033[K",
                         units_done, units_total, valid, attempted, valid_per_s, Duration(eta_s),
                         unit)
      << std::flush;
}

void PrintSummary(const JobSummary& s, int threads, std::ostream& out) {
  PrintSceneTable(s.scenes, &s.total, out);
  out << absl::StrFormat(
      "throughput: %d valid in %.2f s wall (%d thread%s) = %.3f valid/s = %.0f valid/h; units run "
      "%d, skipped %d%s\n",
      s.valid_this_run, s.elapsed_s, threads, threads == 1 ? "" : "s", s.valid_per_s, s.valid_per_h,
      s.units_run, s.units_skipped, s.cancelled ? " (stopped early: rerun with --resume)" : "");
  out << "output: " << s.output_dir << " (manifest " << s.manifest_path << ")\n";
}

}  // namespace

absl::Status RunGenerate(const GenerateArgs& args, std::ostream& out, std::ostream& err) {
  AUTOMOMA_ASSIGN_OR_RETURN(JobConfig config, LoadJob(args.job_file));
  if (!args.output_dir.empty()) config.output_dir = args.output_dir;
  if (args.seed) config.seed = *args.seed;
  AUTOMOMA_ASSIGN_OR_RETURN(const ValidatedJob job, ValidateJob(config));
  AUTOMOMA_ASSIGN_OR_RETURN(UnitPlanner planner, MakePlanner(args, job));
  err << "job '" << config.name << "': " << job.units.size() << " units × "
      << config.trajectories_per_unit << " trajectories, planner " << args.planner << ", "
      << args.num_threads << " thread(s) → " << config.output_dir << "\n";

  RunOptions options;
  options.resume = args.resume;
  options.num_threads = args.num_threads;
  options.planner = std::move(planner);
  options.planner_name = args.planner;
  options.stop.flag = &g_stop;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  bool printed = false;
  auto progress = [&](const JobProgress& p) {
    PrintProgressLine(p.units_done, p.units_total, p.valid, p.attempted, p.valid_per_s, p.eta_s,
                      p.unit, err);
    printed = true;
  };
  auto summary = RunJob(job, options, progress);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (printed) err << "\n";
  if (!summary.ok()) return summary.status();
  PrintSummary(*summary, args.num_threads, out);
  if (summary->cancelled)
    return absl::CancelledError("stopped by a signal; rerun with --resume to finish");
  return absl::OkStatus();
}

absl::Status RunGenerateOnServer(Client& client, const GenerateArgs& args, std::ostream& out,
                                 std::ostream& err) {
  auto absolute = [](const std::string& path) {
    return path.empty() ? path : std::filesystem::absolute(path).lexically_normal().string();
  };
  const auto t0 = std::chrono::steady_clock::now();
  bool printed = false;
  auto final_message = client.GenerateDataset(
      absolute(args.job_file), absolute(args.output_dir), args.resume, args.seed.value_or(0),
      [&](const v1::DatasetProgress& p) {
        if (p.finished()) return;
        PrintProgressLine(p.units_done(), p.units_total(), p.valid_trajectories(),
                          p.attempted_trajectories(), p.valid_per_second(), p.eta_s(),
                          p.current_unit(), err);
        printed = true;
      });
  if (printed) err << "\n";
  if (!final_message.ok()) return final_message.status();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const std::string& file : final_message->output_files()) {
    auto manifest = ReadManifest(file);
    if (manifest.ok()) {
      PrintSceneTable(SummarizeManifest(*manifest), nullptr, out);
    } else {
      out << "(manifest " << file << " is not readable here: " << manifest.status().message()
          << ")\n";
    }
  }
  out << absl::StrFormat(
      "throughput (server): %d valid of %d attempted in %.2f s wall = %.3f valid/s = %.0f "
      "valid/h\n",
      final_message->valid_trajectories(), final_message->attempted_trajectories(), wall_s,
      final_message->valid_per_second(), 3600.0 * final_message->valid_per_second());
  out << final_message->message() << "\n";
  return absl::OkStatus();
}

}  // namespace automoma::cli
