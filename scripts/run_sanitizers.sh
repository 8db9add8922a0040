#!/usr/bin/env bash
# Sanitizer runs of issue 14 (too heavy for every CI run on 2 cores; results
# are recorded in bench/RESULTS.md, "Sanitizers and fuzzers (issue 14)"):
#   asan: ASan + UBSan build (build-asan/, AUTOMOMA_SANITIZE=1 scripts/build.sh)
#         of the parser and service tests;
#   tsan: ThreadSanitizer build (build-tsan/, -DAUTOMOMA_TSAN=ON) of the
#         concurrency tests (stop, LRU cache, dynamic batcher, ServerCore,
#         SolveIk / Plan RPCs with concurrent calls).
#
#   scripts/run_sanitizers.sh [asan|tsan|all]   (default all)
#   AUTOMOMA_JOBS=2 (build parallelism)
#   SANITIZE_QUICK=1: only the tests that need no server build (asan: the
#     parser tests; tsan: tsan_units_test = stop + LRU cache + batcher tests,
#     cmake/TsanTests.cmake), for a loaded machine.
#
# Builds only the test targets below (and what they link), runs each test
# binary from its ctest working folder, and writes every sanitizer report of
# the tests AND of the server processes they start to
# <build>/sanitizer-logs/<test>.<pid>. Exits non-zero when a test fails or any
# report was written.
set -euo pipefail
cd "$(dirname "$0")/.."
MODE="${1:-all}"
JOBS="${AUTOMOMA_JOBS:-2}"

# <binary>:<folder under tests/> — parsers (every config reader, URDF, mesh,
# YAML, file policy) and the service (units, core, every RPC test).
ASAN_TESTS=(
  common_yaml_reader_test:common common_file_access_test:common
  kinematics_urdf_loader_test:kinematics kinematics_robot_test:kinematics
  object_config_test:objects scene_test:scene mesh_test:geometry dataset_job_test:dataset
)
ASAN_SERVICE_TESTS=(
  server_units_test:service server_core_test:service model_rpc_test:service
  ik_rpc_test:service plan_rpc_test:service dataset_rpc_test:service
  server_integration_test:service
)
# The concurrency tests: StopCondition, LruCache + DynamicBatcher
# (server_units_test), ServerCore, and the RPC tests that race calls.
TSAN_TESTS=(tsan_units_test:.)
TSAN_SERVICE_TESTS=(server_core_test:service ik_rpc_test:service plan_rpc_test:service)
SERVER=(automoma-server)
if [ "${SANITIZE_QUICK:-0}" != "1" ]; then
  ASAN_TESTS+=("${ASAN_SERVICE_TESTS[@]}")
  TSAN_TESTS+=("${TSAN_SERVICE_TESTS[@]}")
else
  SERVER=()
fi

run_tests() {  # <build dir> <sanitizer options var> <tests...>
  local build="$1" var="$2"
  shift 2
  local root logs failed=0 passed=0 t name dir start
  root=$(cd "$build" && pwd)
  logs="$root/sanitizer-logs"
  rm -rf "$logs"
  mkdir -p "$logs"
  for t in "$@"; do
    name="${t%%:*}"
    dir="${t##*:}"
    start=$(date +%s)
    # log_path: reports of the test and of every server process it starts.
    if (cd "$root/tests/$dir" && env "$var=${!var}:log_path=$logs/$name" \
          timeout 1800 "$root/tests/$name" --gtest_brief=1 >"$logs/$name.out" 2>&1); then
      passed=$((passed + 1))
      echo "  PASS $name ($(($(date +%s) - start)) s: $(grep -o 'PASSED  \] [0-9]* tests\?' "$logs/$name.out" | awk '{print $3}') tests)"
    else
      failed=$((failed + 1))
      echo "  FAIL $name ($(($(date +%s) - start)) s): $logs/$name.out"
      grep -E '^\[  FAILED  \]' "$logs/$name.out" | head -n 20 || true
    fi
  done
  local reports
  reports=$(find "$logs" -name '*.[0-9]*' -type f | wc -l)
  echo "$build: $passed passed, $failed failed, $reports sanitizer report file(s) in $logs"
  [ "$failed" -eq 0 ] && [ "$reports" -eq 0 ]
}

targets() { local t; for t in "$@"; do echo "${t%%:*}"; done; }

status=0
if [ "$MODE" = asan ] || [ "$MODE" = all ]; then
  start=$(date +%s)
  # shellcheck disable=SC2046
  AUTOMOMA_SANITIZE=1 AUTOMOMA_JOBS="$JOBS" scripts/build.sh --target $(targets "${ASAN_TESTS[@]}") "${SERVER[@]}" >/dev/null
  echo "asan: build $(($(date +%s) - start)) s"
  export ASAN_RUN_OPTIONS="detect_leaks=1:halt_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export ASAN_OPTIONS="$ASAN_RUN_OPTIONS"
  start=$(date +%s)
  run_tests build-asan ASAN_OPTIONS "${ASAN_TESTS[@]}" || status=1
  echo "asan: tests $(($(date +%s) - start)) s"
fi
if [ "$MODE" = tsan ] || [ "$MODE" = all ]; then
  start=$(date +%s)
  scripts/install_deps.sh
  if [ ! -f build-tsan/CMakeCache.txt ]; then
    cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUTOMOMA_TSAN=ON \
      -DAUTOMOMA_BUILD_BENCH=OFF >/dev/null
  fi
  # shellcheck disable=SC2046
  cmake --build build-tsan -j"$JOBS" --target $(targets "${TSAN_TESTS[@]}") "${SERVER[@]}" >/dev/null
  echo "tsan: build $(($(date +%s) - start)) s"
  # second_deadlock_stack: both stacks of a lock-order report.
  export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1"
  start=$(date +%s)
  run_tests build-tsan TSAN_OPTIONS "${TSAN_TESTS[@]}" || status=1
  echo "tsan: tests $(($(date +%s) - start)) s"
fi
exit "$status"
