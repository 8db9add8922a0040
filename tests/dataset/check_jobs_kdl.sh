#!/usr/bin/env bash
# Runs each job given with `automoma generate --local` into a fresh folder and
# re-checks its episodes with the independent PyKDL/h5py checker
# (check_episodes_kdl.py: grasp closure ≤ 1 mm / 0.01 rad at every sample,
# eef pose, limits, velocities, task start/goal, manifest hashes). With
# --tamper it also shows that the checker flags a tampered copy.
#   check_jobs_kdl.sh AUTOMOMA_BIN [--tamper] JOB.yaml...
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="$1"; shift
tamper=0
if [ "${1:-}" = "--tamper" ]; then tamper=1; shift; fi
/usr/bin/python3 -c "import PyKDL, h5py, yaml" || { echo "python3-pykdl, python3-h5py, python3-yaml are required"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for job in "$@"; do
  name="$(basename "$job" .yaml)"
  out="$work/$name"
  "$bin" generate "$job" --local --threads 2 --out "$out" 2>/dev/null | grep -E "^(all|kitchen|push|throughput|failures)" || true
  /usr/bin/python3 "$here/check_episodes_kdl.py" "$job" "$out" --quiet
  if [ "$tamper" = 1 ]; then
    for mode in grasp bytes; do
      cp -r "$out" "$out.$mode"
      /usr/bin/python3 "$here/tamper_episode.py" "$out.$mode" "$mode"
      if report="$(/usr/bin/python3 "$here/check_episodes_kdl.py" "$job" "$out.$mode" --quiet)"; then
        echo "the checker passed a tampered dataset ($mode)"; echo "$report"; exit 1
      fi
      case "$mode" in
        grasp) echo "$report" | grep -q "from grasp" || { echo "no grasp finding: $report"; exit 1; } ;;
        bytes) echo "$report" | grep -q "SHA-256 differs" || { echo "no hash finding: $report"; exit 1; } ;;
      esac
      echo "tampered ($mode): flagged"
    done
  fi
done
echo "independent check passed: $*"
