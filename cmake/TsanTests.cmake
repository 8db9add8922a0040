# AUTOMOMA_TSAN only: the header-only concurrency tests (StopCondition,
# LruCache, DynamicBatcher) in one binary that links no engine or server
# library, so a ThreadSanitizer run does not need the whole project built
# (scripts/run_sanitizers.sh tsan). The full concurrency tests
# (server_core_test, ik_rpc_test, plan_rpc_test) build as usual.
add_executable(tsan_units_test
  ${PROJECT_SOURCE_DIR}/tests/common/stop_test.cc
  ${PROJECT_SOURCE_DIR}/tests/service/lru_cache_test.cc
  ${PROJECT_SOURCE_DIR}/tests/service/dynamic_batcher_test.cc)
set_target_properties(tsan_units_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
target_link_libraries(tsan_units_test PRIVATE automoma_test_common Threads::Threads
  absl::strings absl::str_format absl::status absl::statusor)
gtest_discover_tests(tsan_units_test TEST_PREFIX "tsan." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "tsan")
