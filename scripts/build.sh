#!/usr/bin/env bash
# Configures (once) and builds incrementally. Build folder: build/ (Release),
# or build-asan/ when AUTOMOMA_SANITIZE=1 (ASan + UBSan).
#   scripts/build.sh [cmake --build args...]
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache (when installed) keys objects by paths relative to the checkout, so
# fresh clones and worktrees reuse each other's objects.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
scripts/install_deps.sh

if [ "${AUTOMOMA_SANITIZE:-0}" = "1" ]; then
  BUILD_DIR=build-asan
  CONFIG_ARGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DAUTOMOMA_SANITIZE=ON)
else
  BUILD_DIR=build
  CONFIG_ARGS=(-DCMAKE_BUILD_TYPE=Release)
fi
JOBS="${AUTOMOMA_JOBS:-2}"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" "${CONFIG_ARGS[@]}"
fi
cmake --build "$BUILD_DIR" -j"$JOBS" "$@"
echo "$BUILD_DIR"
