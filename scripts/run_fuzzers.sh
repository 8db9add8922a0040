#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang-14, ASan + UBSan) in
# build-fuzz/ and runs each one: first every committed seed of
# tests/fuzz/corpus/ once at full length (the regression inputs: deep
# nesting, alias bombs, NaN / huge numbers, tiny interpolation_dt), then
# SECONDS of mutation on a copy of the corpus (new corpus entries stay in
# build-fuzz/fuzz-run/, never in the repo).
#
#   scripts/run_fuzzers.sh [SECONDS per harness, default 30] [harness...]
#   AUTOMOMA_JOBS=2 (build parallelism)   FUZZ_BUILD_ONLY=1 (build, run nothing)
#   FUZZ_RUNS=N: N mutations per harness from a fixed seed instead of SECONDS,
#   so a run is reproducible (what scripts/run_tests.sh uses in CI).
#
# Exits non-zero when any harness crashes (crash, sanitizer report, leak,
# > 10 s per mutated input or > 5 s per committed seed, > 2 GB RSS); prints
# each crashing input's path. Leaks inside third-party libraries are
# suppressed by fuzz/lsan.supp (each entry names its input).
# Reproduce one: build-fuzz/fuzz/<harness> <input>.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache (when installed) keys objects by paths relative to the checkout, so
# fresh clones and worktrees reuse each other's objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
SECONDS_PER_HARNESS="${1:-30}"
shift || true
BUILD_DIR=build-fuzz
JOBS="${AUTOMOMA_JOBS:-2}"
CORPUS=tests/fuzz/corpus

# Harness → its seed folders and the longest mutated input (bytes).
declare -A SEEDS=(
  [fuzz_urdf]="urdf"
  [fuzz_robot_yaml]="robot_yaml yaml"
  [fuzz_object_yaml]="object_yaml yaml"
  [fuzz_scene_yaml]="scene_yaml yaml"
  [fuzz_job_yaml]="job_yaml yaml"
  [fuzz_mesh]="mesh"
  [fuzz_wire]="wire"
)
declare -A MAX_LEN=(
  [fuzz_urdf]=32768 [fuzz_robot_yaml]=8192 [fuzz_object_yaml]=8192 [fuzz_scene_yaml]=8192
  [fuzz_job_yaml]=8192 [fuzz_mesh]=16384 [fuzz_wire]=4096
)
HARNESSES=(fuzz_urdf fuzz_robot_yaml fuzz_object_yaml fuzz_scene_yaml fuzz_job_yaml fuzz_mesh fuzz_wire)
[ $# -gt 0 ] && HARNESSES=("$@")

scripts/install_deps.sh
if ! ls /usr/lib/llvm-14/lib/clang/14*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "run_fuzzers: libclang_rt.fuzzer missing (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi

if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  # -O1 with line tables: fast enough to fuzz, readable stacks; asserts stay on (no NDEBUG).
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -DAUTOMOMA_FUZZ=ON \
    -DAUTOMOMA_BUILD_TESTS=OFF -DAUTOMOMA_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" >/dev/null
fi
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${HARNESSES[@]}"
[ "${FUZZ_BUILD_ONLY:-0}" = "1" ] && exit 0

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
COMMON=(-timeout=10 -rss_limit_mb=2048 -print_final_stats=0)
failures=()
report() {  # the sanitizer / libFuzzer report of a log, its first stack frames only
  grep -m 1 -A 24 -E '^==[0-9]+==.*(ERROR|ALARM|WARNING)|runtime error|deadly signal' "$1" || tail -n 25 "$1"
}
for h in "${HARNESSES[@]}"; do
  bin="$BUILD_DIR/fuzz/$h"
  work="$BUILD_DIR/fuzz-run/$h"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  seeds=()
  for d in ${SEEDS[$h]}; do
    [ -d "$CORPUS/$d" ] || continue
    while IFS= read -r -d '' f; do seeds+=("$f"); done < <(find "$CORPUS/$d" -type f -print0 | sort -z)
    cp -r "$CORPUS/$d/." "$work/corpus/"
  done
  if [ -n "${FUZZ_RUNS:-}" ]; then budget_text="$FUZZ_RUNS runs"; else budget_text="${SECONDS_PER_HARNESS}s"; fi
  echo "=== $h: ${#seeds[@]} seeds, then $budget_text (max_len ${MAX_LEN[$h]})"
  # 1. Every committed seed once, untruncated (libFuzzer runs file arguments one by one).
  #    A crash here is recorded and the mutation still runs (its corpus copy
  #    holds the same seed, truncated to max_len).
  #    Timeout 5 s: every seed parses in well under 1 s (0.6 s on a loaded
  #    2-core machine), and the deep-nesting seed must fail also on an idle one.
  if [ ${#seeds[@]} -gt 0 ] && ! "$bin" "${COMMON[@]}" -timeout=5 "${seeds[@]}" >"$work/replay.log" 2>&1; then
    crashing=$(grep -o 'Running: .*' "$work/replay.log" | tail -n 1 | cut -d' ' -f2-)
    report "$work/replay.log"
    echo "run_fuzzers: $h CRASHED on committed seed: $crashing (log: $work/replay.log)" >&2
    failures+=("$h: $crashing")
  fi
  # 2. Mutation on the copy. In CI mode (FUZZ_RUNS) the mesh harness only
  #    replays its seeds: its mutations explore assimp itself, which aborts
  #    or hangs on new inputs every few thousand runs (each finding becomes a
  #    guard in engine/geometry/mesh.cc and a seed here), and CI must not go
  #    red on a bug it did not bring. Run it with SECONDS to explore.
  if [ -n "${FUZZ_RUNS:-}" ] && [ "$h" = fuzz_mesh ]; then
    echo "(CI mode: seeds replayed, no mutation)"
    continue
  fi
  if [ -n "${FUZZ_RUNS:-}" ]; then
    budget=(-runs="$FUZZ_RUNS" -seed=1)
  else
    budget=(-max_total_time="$SECONDS_PER_HARNESS")
  fi
  if ! "$bin" "${COMMON[@]}" "${budget[@]}" -max_len="${MAX_LEN[$h]}" \
      -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/fuzz.log" 2>&1; then
    crashing=$(grep -o 'Test unit written to .*' "$work/fuzz.log" | tail -n 1 | cut -d' ' -f5-)
    report "$work/fuzz.log"
    echo "run_fuzzers: $h CRASHED: ${crashing:-see log} (log: $work/fuzz.log)" >&2
    failures+=("$h: ${crashing:-$work/fuzz.log}")
    continue
  fi
  grep -E '^#[0-9]+.*DONE' "$work/fuzz.log" | tail -n 1 || tail -n 1 "$work/fuzz.log"
done

if [ ${#failures[@]} -gt 0 ]; then
  echo "run_fuzzers: ${#failures[@]} harness(es) failed:" >&2
  printf '  %s\n' "${failures[@]}" >&2
  exit 1
fi
echo "run_fuzzers: all ${#HARNESSES[@]} harnesses ran clean"
