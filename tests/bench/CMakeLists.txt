# Benchmarks: executables that print their figures; not tests.
add_executable(bench_sim bench_sim.cc)
target_link_libraries(bench_sim PRIVATE pumatune_sim pumatune_test_data)

# ns per forward-dynamics call for the plant variants (worker/robot/variant.h).
add_executable(bench_dynamics bench_dynamics.cc)
target_link_libraries(bench_dynamics PRIVATE pumatune_sim)

add_executable(bench_tune bench_tune.cc)
target_link_libraries(bench_tune PRIVATE pumatune_cli pumatune_jobs pumatune_ga nlohmann_json::nlohmann_json)

add_executable(bench_store bench_store.cc)
target_link_libraries(bench_store PRIVATE pumatune_store)

add_executable(bench_service bench_service.cc)
target_link_libraries(bench_service PRIVATE pumatune_integration_harness nlohmann_json::nlohmann_json)
target_compile_definitions(bench_service PRIVATE
  PUMATUNE_COORDINATOR_BINARY="$<TARGET_FILE:pumatune-coordinator>"
  PUMATUNE_WORKER_BINARY="$<TARGET_FILE:pumatune-worker>"
  PUMATUNE_BENCH_TUNE_BINARY="$<TARGET_FILE:bench_tune>")
add_dependencies(bench_service pumatune-coordinator pumatune-worker bench_tune)

add_executable(bench_plan bench_plan.cc)
target_link_libraries(bench_plan PRIVATE pumatune_path pumatune_path_planner
                      nlohmann_json::nlohmann_json)

# Islands with migration against one population of the same total size.
add_executable(bench_ga_functions bench_ga_functions.cc)
target_link_libraries(bench_ga_functions PRIVATE pumatune_ga)
