#!/usr/bin/env bash
# Fails when a C++ source differs from what clang-format (.clang-format:
# Google style, 100 columns) would write. Fix with:
#   find engine server client tests bench fuzz \( -name '*.cc' -o -name '*.h' -o -name '*.cu' \) | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
find engine server client tests bench fuzz \( -name '*.cc' -o -name '*.h' -o -name '*.cu' \) -print0 |
  xargs -0 clang-format --dry-run --Werror
echo "check_format: every C++ source is formatted"
