#!/usr/bin/env bash
# The main job: builds, starts the server on loopback (built-in default
# config), asks it for its info and health, shows metrics, generates the
# default dataset job (configs/jobs/default.yaml) on the server (GenerateDataset
# RPC) into a temporary directory
# and prints its throughput, then stops the server cleanly. Idempotent: all
# output goes to a fresh temporary directory that is removed at exit.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(scripts/build.sh | tail -n 1)
BIN="$BUILD_DIR/bin"

WORK=$(mktemp -d)
trap 'kill "$SERVER_PID" 2>/dev/null || true; rm -rf "$WORK"' EXIT
"$BIN/automoma-server" --config configs/server.yaml --listen 127.0.0.1:0 --metrics 127.0.0.1:0 \
  --asset-root configs --asset-root "$WORK" \
  --port-file "$WORK/ports" 2> >(tee "$WORK/server.log" >&2) &
SERVER_PID=$!
for _ in $(seq 1 300); do [ -s "$WORK/ports" ] && break; sleep 0.1; done
[ -s "$WORK/ports" ] || { echo "server did not start" >&2; exit 1; }
read -r GRPC_PORT METRICS_PORT < "$WORK/ports"
SERVER="127.0.0.1:$GRPC_PORT"

echo "== automoma info"
"$BIN/automoma" --server "$SERVER" info
echo "== automoma health"
"$BIN/automoma" --server "$SERVER" health
echo "== metrics (automoma_rpc_requests_total, uptime)"
"$BIN/automoma" metrics --metrics "127.0.0.1:$METRICS_PORT" --grep automoma_rpc_requests_total
"$BIN/automoma" metrics --metrics "127.0.0.1:$METRICS_PORT" --grep automoma_process_uptime
echo "== automoma generate configs/jobs/default.yaml (on the server: GenerateDataset RPC)"
# The server writes the dataset; its output folder must be inside an asset
# root, so the server was started with the temp folder as a second root.
"$BIN/automoma" --server "$SERVER" generate configs/jobs/default.yaml --out "$WORK/dataset" \
  > "$WORK/generate.out" 2> "$WORK/generate.err" || { cat "$WORK/generate.err" >&2; exit 1; }
tail -n 1 "$WORK/generate.err" | tr '\r' '\n' | tail -n 1
cat "$WORK/generate.out"
echo "dataset files:"
ls -l "$WORK/dataset"
echo "== metrics after the job (valid trajectories, plan outcomes)"
"$BIN/automoma" metrics --metrics "127.0.0.1:$METRICS_PORT" --grep automoma_valid_trajectories_total
echo "== stopping (SIGTERM)"
kill -TERM "$SERVER_PID"
wait "$SERVER_PID"
echo "server exited with status $?"
