# Service tests: the real server binary over real sockets.
automoma_add_test(NAME server_integration_test
  SOURCES server_integration_test.cc server_process.cc
  LIBS automoma_client automoma_version
  LABELS service)
add_dependencies(server_integration_test automoma-server)

automoma_add_test(NAME server_units_test
  SOURCES asset_policy_test.cc lru_cache_test.cc dynamic_batcher_test.cc cache_budget_test.cc
  LIBS automoma_server_lib
  LABELS service)

automoma_add_test(NAME model_rpc_test
  SOURCES model_rpc_test.cc server_process.cc
  LIBS automoma_client automoma_kinematics automoma_objects automoma_vkc
  LABELS service)
add_dependencies(model_rpc_test automoma-server)

automoma_add_test(NAME ik_rpc_test
  SOURCES ik_rpc_test.cc server_process.cc
  LIBS automoma_client automoma_tasks automoma_ik automoma_kinematics automoma_objects automoma_vkc
  LABELS service)
add_dependencies(ik_rpc_test automoma-server)

automoma_add_test(NAME plan_rpc_test
  SOURCES plan_rpc_test.cc server_process.cc
  LIBS automoma_client automoma_tasks automoma_validate automoma_kinematics automoma_objects automoma_vkc
  LABELS service)
add_dependencies(plan_rpc_test automoma-server)

# PlanMotion (robot-only planning, grasp goals) and LoadRobot.collision_spheres (issue 15).
automoma_add_test(NAME motion_rpc_test
  SOURCES motion_rpc_test.cc server_process.cc
  LIBS automoma_client automoma_tasks automoma_validate automoma_kinematics automoma_objects automoma_vkc automoma_scene
  LABELS service)
add_dependencies(motion_rpc_test automoma-server)

automoma_add_test(NAME dataset_rpc_test
  SOURCES dataset_rpc_test.cc server_process.cc
  LIBS automoma_client
  LABELS service)
add_dependencies(dataset_rpc_test automoma-server)

# ServerCore in-process (no sockets, no gRPC).
automoma_add_test(NAME server_core_test
  SOURCES server_core_test.cc sandbox_test.cc
  LIBS automoma_server_core
  LABELS service)

# Security (issue #14): token policy, config ranges, TLS/auth keys, metric
# labels without sockets; then TLS, mTLS, tokens, the CLI and bad flags against
# the real binaries (certificates made by openssl at test time).
automoma_add_test(NAME security_config_test
  SOURCES security_config_test.cc
  LIBS automoma_server_lib
  LABELS service)

automoma_add_test(NAME tls_auth_test
  SOURCES tls_auth_test.cc server_process.cc
  LIBS automoma_client
  LABELS service)
add_dependencies(tls_auth_test automoma-server automoma)

# Parser limits of inline YAML/URDF through ServerCore (issue #14).
automoma_add_test(NAME parse_limits_test
  SOURCES parse_limits_test.cc
  LIBS automoma_server_core
  LABELS service)

# One cache budget over ServerCore's caches and derived contexts, in-process.
automoma_add_test(NAME memory_budget_test
  SOURCES memory_budget_test.cc
  LIBS automoma_server_core
  LABELS service)

# Load shedding and two-phase drain, over a socket to an in-process server.
automoma_add_test(NAME overload_rpc_test
  SOURCES overload_rpc_test.cc
  LIBS automoma_server_lib automoma_client
  LABELS service)

# Issue #14: request-driven sizes and the call's stop in LoadScene / Validate,
# in-process (bounds_core_test) and over a real socket (bounds_rpc_test).
automoma_add_test(NAME bounds_core_test
  SOURCES bounds_core_test.cc
  LIBS automoma_server_core
  LABELS service)

automoma_add_test(NAME bounds_rpc_test
  SOURCES bounds_rpc_test.cc server_process.cc
  LIBS automoma_client
  LABELS service)
add_dependencies(bounds_rpc_test automoma-server)
