#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs ctest.
# AUTOMOMA_SANITIZE=1 runs it under ASan + UBSan (build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(scripts/build.sh | tail -n 1)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2 --timeout 600 "$@"
