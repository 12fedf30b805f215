# The pumatune command-line client: a library of commands and shared pieces, and a thin main.

# The connection and the typed client of the coordinator (rpc/coordinator_client.h): the one
# library of client/ that holds gRPC stubs, which the integration tests use as well.
add_library(pumatune_cli_rpc
  rpc/connection.cc
  rpc/coordinator_client.cc)
target_include_directories(pumatune_cli_rpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_cli_rpc PUBLIC pumatune_proto pumatune_health_proto gRPC::grpc++
                      CLI11::CLI11 absl::status absl::statusor absl::strings absl::time)

add_library(pumatune_cli
  cli.cc
  args/vector_arg.cc
  files/text_file.cc
  files/gains_file.cc
  files/number_csv.cc
  files/trajectory_file.cc
  files/path_file.cc
  output/path_history_rows.cc
  output/json_output.cc
  output/text_table.cc
  output/fitness_text.cc
  output/best_runs.cc
  output/validation_table.cc
  model/quantity.cc
  model/model_queries.cc
  output/diagnostics_output.cc
  args/job_id.cc
  output/job_state.cc
  output/job_summary.cc
  files/job_file.cc
  rpc/job_submission.cc
  rpc/job_target.cc
  files/presets.cc
  output/proto_json.cc
  output/watch_view.cc
  rpc/job_watch.cc
  output/history_rows.cc
  output/search_label.cc
  output/pareto_rows.cc
  args/pick_arg.cc
  rpc/best_gains.cc
  commands/registry.cc
  commands/pareto_command.cc
  commands/model_command.cc
  commands/simulate_command.cc
  commands/gains_command.cc
  commands/submit_command.cc
  commands/plan_command.cc
  commands/watch_command.cc
  commands/jobs_command.cc
  commands/show_command.cc
  commands/history_command.cc
  commands/best_command.cc
  commands/validate_command.cc
  commands/cancel_command.cc
  commands/health_command.cc
  commands/backup_command.cc
  commands/report_command.cc
  report/gnuplot.cc
  report/plot.cc
  report/resimulation.cc
  report/scenario_metrics.cc
  report/mrac_figures.cc
  report/mrac_report.cc
  report/path_report.cc
  report/html.cc
  report/comparison.cc
  report/report.cc)
target_include_directories(pumatune_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_cli PUBLIC pumatune_cli_rpc pumatune_sim pumatune_control
                      pumatune_robot pumatune_proto
                      pumatune_problems  # report/: TuningFromProto, as the worker
                      CLI11::CLI11 nlohmann_json::nlohmann_json absl::status absl::statusor
                      absl::strings absl::str_format absl::random_random absl::time
                      SQLite::SQLite3)  # commands/backup_command.cc: checks the copy
target_compile_definitions(pumatune_cli PRIVATE PUMATUNE_VERSION="${PROJECT_VERSION}")

add_executable(pumatune main.cc)
target_link_libraries(pumatune PRIVATE pumatune_cli)
