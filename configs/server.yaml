# automoma-server configuration. Every key may be overridden by a flag
# (automoma-server --help). Unknown keys are an error; numbers outside the
# range in [brackets] are refused at start-up.
listen_address: 127.0.0.1:50051   # gRPC, host:port (port 0 = ephemeral)
metrics_address: 127.0.0.1:9464   # Prometheus text format at /metrics (plain HTTP, no auth)
worker_threads: 0                 # [0, 1024]; 0 = all cores
asset_roots: [.]                  # relative to this file: the configs/ folder
cache_budget_mb: 2048             # [0.01, 1048576]; robots + objects + scenes/ESDFs + VKCs
max_message_mb: 64                # [1, 2047]
max_batch_size: 4096              # [1, 1048576] items per request
batching: true                    # IK/Plan items of concurrent calls solved together
solver_batch_size: 64             # [1, 65536] items per engine call
batch_wait_us: 0                  # [0, 1000000]; 0: batch only what queues while workers are busy
max_queued_items: 65536           # [1, 16777216]; beyond: UNAVAILABLE with a retry pushback
max_inflight_calls: 0             # [0, 65536] unbatched calls at once; 0 = 4 × worker threads
max_concurrent_jobs: 2            # [1, 64] GenerateDataset jobs at once; beyond: RESOURCE_EXHAUSTED
drain_grace_s: 10                 # [0, 3600] SIGTERM: time for in-flight calls
log_level: info

# Security. The default is plaintext on loopback only: a non-loopback
# listen_address (0.0.0.0, [::], a LAN address or a host name) is refused
# without TLS unless allow_insecure_remote is true (a trusted network, or
# TLS ending in a proxy in front). Relative paths are relative to this file.
allow_insecure_remote: false      # --allow-insecure-remote
tls:
  cert_file: ""                   # --tls-cert: PEM chain; with key_file, gRPC is served over TLS
  key_file: ""                    # --tls-key
  client_ca_file: ""              # --tls-client-ca: PEM CA of client certificates (mTLS)
  require_client_cert: true       # --require-client-cert on|off: with client_ca_file, refuse
                                  # clients without a certificate (off: verify only when sent)
auth:
  # Bearer tokens, one per line (>= 16 characters; '#' comments). With a
  # file set, every call needs 'authorization: Bearer <token>' (UNAUTHENTICATED
  # otherwise) except grpc.health.v1.Health and server reflection.
  tokens_file: ""                 # --tokens-file
  # Admin tokens (also valid as user tokens). When set, the RPCs that change
  # what the server holds or write files on it need one (PERMISSION_DENIED
  # otherwise): LoadRobot, LoadObject, LoadScene, Evict, GenerateDataset.
  # BuildVkc, FK, IK, Plan, Validate, ListCache, GetServerInfo take user tokens.
  admin_tokens_file: ""           # --admin-tokens-file
