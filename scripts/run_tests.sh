#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs ctest.
# AUTOMOMA_SANITIZE=1 runs it under ASan + UBSan (build-asan/). Without
# arguments it ends with the fuzzers (scripts/run_fuzzers.sh, build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(scripts/build.sh | tail -n 1)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2 --timeout 600 "$@"

# The whole suite (no ctest arguments) also runs the libFuzzer harnesses
# (fuzz/, issue 14): every committed seed of tests/fuzz/corpus/, then a fixed
# number of mutations per harness from a fixed seed, so CI is reproducible.
# AUTOMOMA_SKIP_FUZZ=1 leaves them out; scripts/run_fuzzers.sh SECONDS runs
# them for longer.
if [ $# -eq 0 ] && [ "${AUTOMOMA_SKIP_FUZZ:-0}" != "1" ] && [ "${AUTOMOMA_SANITIZE:-0}" != "1" ]; then
  FUZZ_RUNS="${FUZZ_RUNS:-5000}" scripts/run_fuzzers.sh
fi
