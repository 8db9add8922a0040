#pragma once
// `automoma generate JOB.yaml [--local] [--resume] [--out DIR] [--seed S]
//  [--threads N] [--planner tasks|synthetic]`: runs a dataset job
// in-process (--local, engine/dataset/pipeline.h) or on a server (the
// GenerateDataset RPC), with a live progress line on stderr and a per-scene
// summary table on stdout.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "absl/status/status.h"
#include "client/client.h"

namespace automoma::cli {

struct GenerateArgs {
  std::string job_file;
  bool resume = false;
  std::string output_dir;        // overrides the job's output.dir
  std::optional<uint64_t> seed;  // overrides the job's seed
  int num_threads = 1;
  /// "tasks" (engine/tasks planner) or "synthetic" (pipeline tests only: not
  /// physically valid data).
  std::string planner = "tasks";
  int synthetic_delay_ms = 0;
  /// IK round order of the tasks planner (tasks::PlanOptions::ik_filter_first):
  /// "filter-first" (default) or "costs-first". Local runs only.
  std::string ik_order = "filter-first";
};

/// Validates the whole job first (nothing is planned when a check fails),
/// then runs it. SIGINT/SIGTERM stop it after the current unit (the manifest
/// stays consistent; rerun with --resume).
absl::Status RunGenerate(const GenerateArgs& args, std::ostream& out, std::ostream& err);

/// The same job on a server (GenerateDataset RPC): `args.job_file` and
/// `args.output_dir` are server paths inside its asset roots (relative paths
/// are made absolute against this process's working directory, which is
/// right for a server on the same machine). Live progress on stderr; at the
/// end the totals, and the per-scene table when the manifest is readable
/// here. --threads and --planner are the server's business and ignored.
absl::Status RunGenerateOnServer(Client& client, const GenerateArgs& args, std::ostream& out,
                                 std::ostream& err);

}  // namespace automoma::cli
