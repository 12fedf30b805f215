# Integration tests (issue 4): the real pumatune-coordinator, pumatune-worker and pumatune
# binaries as processes on 127.0.0.1, through gRPC, the CLI and the SQLite file.
add_library(pumatune_integration_harness STATIC
  process.cc
  free_port.cc
  cluster.cc
  coordinator_client.cc
  database.cc
  job_specs.cc
  job_result.cc)
target_include_directories(pumatune_integration_harness PUBLIC ${PROJECT_SOURCE_DIR})
# coordinator_client.h is the CLI's typed client (client/rpc/coordinator_client.h) with waits.
target_link_libraries(pumatune_integration_harness PUBLIC pumatune_proto pumatune_cli_rpc
  pumatune_cli  # job_specs.cc: the presets
  gRPC::grpc++ SQLite::SQLite3 absl::status absl::statusor absl::strings absl::time GTest::gtest)
target_compile_definitions(pumatune_integration_harness PRIVATE
  PUMATUNE_COORDINATOR_BINARY="$<TARGET_FILE:pumatune-coordinator>"
  PUMATUNE_WORKER_BINARY="$<TARGET_FILE:pumatune-worker>"
  PUMATUNE_CLI_BINARY="$<TARGET_FILE:pumatune>")
add_dependencies(pumatune_integration_harness pumatune-coordinator pumatune-worker pumatune)

add_executable(integration_test
  determinism_test.cc
  worker_failure_test.cc
  coordinator_restart_test.cc
  bad_input_test.cc
  auth_test.cc
  penalty_test.cc
  cancel_test.cc
  concurrency_test.cc
  paper_preset_test.cc
  portable_libm_test.cc
  tls_test.cc
  verification_test.cc
  validation_test.cc
  seed_from_test.cc
  nsga2_job_test.cc
  rogue_worker_test.cc
  database_guard_test.cc
  storage_fault_test.cc
  backup_test.cc
  reply_size_test.cc
  metrics_test.cc
  dashboard_test.cc
  polish_job_test.cc)
target_link_libraries(integration_test PRIVATE pumatune_integration_harness pumatune_sim pumatune_test_http
  pumatune_test_data nlohmann_json::nlohmann_json GTest::gtest_main)
# A worker that lies, speaking the real protocol (issue 15).
add_executable(rogue_worker rogue_worker.cc)
target_link_libraries(rogue_worker PRIVATE pumatune_problems pumatune_proto gRPC::grpc++)
add_dependencies(integration_test rogue_worker)
target_compile_definitions(integration_test PRIVATE
  ROGUE_WORKER_BINARY="$<TARGET_FILE:rogue_worker>"
  PUMATUNE_TEST_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/dashboard_test_artifacts")
# One at a time: each test runs several processes on the machine's cores, and some wait on
# deadlines.
gtest_discover_tests(integration_test PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "${PUMATUNE_TEST_ENVIRONMENT}"
  RESOURCE_LOCK pumatune_integration DISCOVERY_TIMEOUT 60)

# Path jobs (issue 6): the robot library checks the waypoints' forward kinematics independently.
add_executable(path_job_test path_job_test.cc)
target_link_libraries(path_job_test PRIVATE pumatune_integration_harness pumatune_path
  GTest::gtest_main)
target_compile_definitions(path_job_test PRIVATE PUMATUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(path_job_test PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "${PUMATUNE_TEST_ENVIRONMENT}"
  RESOURCE_LOCK pumatune_integration DISCOVERY_TIMEOUT 60)
