# Unit tests of the client's parsers, and CLI tests that run the real pumatune binary.
pumatune_add_test(client_test
  SOURCES args/vector_arg_test.cc files/text_file_test.cc files/gains_file_test.cc
          files/trajectory_file_test.cc
          files/path_file_test.cc output/text_table_test.cc report/mrac_figures_test.cc
          report/scenario_metrics_test.cc report/resimulation_test.cc
  LIBS pumatune_cli)

pumatune_add_test(client_jobs_test
  SOURCES files/presets_test.cc files/job_file_test.cc rpc/connection_test.cc
          rpc/best_gains_test.cc output/watch_view_test.cc output/history_rows_test.cc
          output/job_state_test.cc output/job_summary_test.cc output/best_runs_test.cc
          output/fitness_text_test.cc
  LIBS pumatune_cli)

pumatune_add_test(client_cli_test
  SOURCES cli_test.cc subprocess.cc
  LIBS nlohmann_json::nlohmann_json absl::strings
  LABELS cli)
target_include_directories(client_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(client_cli_test PRIVATE
  PUMATUNE_BINARY="$<TARGET_FILE:pumatune>"
  PUMATUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(client_cli_test pumatune)

# The job commands against the real coordinator and workers, started as processes on 127.0.0.1
# by the integration harness; one at a time, like tests/integration.
add_executable(client_jobs_cli_test jobs_cli_test.cc)
target_link_libraries(client_jobs_cli_test PRIVATE pumatune_integration_harness
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(client_jobs_cli_test PRIVATE PUMATUNE_BINARY="$<TARGET_FILE:pumatune>")
add_dependencies(client_jobs_cli_test pumatune)
gtest_discover_tests(client_jobs_cli_test PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "${PUMATUNE_TEST_ENVIRONMENT}"
  RESOURCE_LOCK pumatune_integration DISCOVERY_TIMEOUT 60)

# `pumatune report` against the real coordinator and workers (as client_jobs_cli_test), gnuplot
# and headless Chromium; the reports and screenshots are kept in report_test_artifacts/.
add_executable(client_report_test report/report_test.cc)
target_link_libraries(client_report_test PRIVATE pumatune_integration_harness pumatune_cli
  GTest::gtest_main)
target_compile_definitions(client_report_test PRIVATE
  PUMATUNE_TEST_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/report_test_artifacts")
add_dependencies(client_report_test pumatune)
gtest_discover_tests(client_report_test PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "${PUMATUNE_TEST_ENVIRONMENT}"
  RESOURCE_LOCK pumatune_integration DISCOVERY_TIMEOUT 60)
