# automoma-server configuration. Every key may be overridden by a flag
# (automoma-server --help). Unknown keys are an error.
listen_address: 127.0.0.1:50051   # gRPC, host:port (port 0 = ephemeral)
metrics_address: 127.0.0.1:9464   # Prometheus text format at /metrics
worker_threads: 0                 # 0 = all cores
asset_roots: [.]                  # relative to this file: the configs/ folder
cache_budget_mb: 2048             # robots + objects + scenes/ESDFs + VKCs
max_message_mb: 64
max_batch_size: 4096              # items per request
batching: true                    # IK/Plan items of concurrent calls solved together
solver_batch_size: 64             # items per engine call
batch_wait_us: 0                  # 0: batch only what queues while workers are busy
max_queued_items: 65536           # beyond: UNAVAILABLE with a retry pushback
max_inflight_calls: 0             # unbatched calls at once; 0 = 4 × worker threads
drain_grace_s: 10                 # SIGTERM: time for in-flight calls
log_level: info
