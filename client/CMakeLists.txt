# The pumatune command-line client: a library of commands and shared pieces, and a thin main.
add_library(pumatune_cli
  cli.cc
  vector_arg.cc
  gains_file.cc
  trajectory_file.cc
  json_output.cc
  text_table.cc
  quantity.cc
  model_queries.cc
  diagnostics_output.cc
  commands/registry.cc
  commands/model_command.cc
  commands/simulate_command.cc
  commands/gains_command.cc)
target_include_directories(pumatune_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_cli PUBLIC pumatune_sim pumatune_control pumatune_robot
                      CLI11::CLI11 nlohmann_json::nlohmann_json absl::status absl::statusor
                      absl::strings absl::str_format)
target_compile_definitions(pumatune_cli PRIVATE PUMATUNE_VERSION="${PROJECT_VERSION}")

add_executable(pumatune main.cc)
target_link_libraries(pumatune PRIVATE pumatune_cli)
