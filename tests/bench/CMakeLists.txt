# Benchmarks: executables that print their figures; not tests. Each parses its flags with CLI11
# (pumatune_flags, worker/flags/): --help exits 0, a bad flag or value 2.
add_executable(bench_sim bench_sim.cc)
target_link_libraries(bench_sim PRIVATE pumatune_sim pumatune_test_data pumatune_flags)

# ns per forward-dynamics call for the plant variants (worker/robot/variant.h).
add_executable(bench_dynamics bench_dynamics.cc)
target_link_libraries(bench_dynamics PRIVATE pumatune_sim pumatune_flags)

# A preset's job run in process as the coordinator compiles it, its fitness (preset_run.h).
add_library(pumatune_bench_preset_run STATIC preset_run.cc)
target_link_libraries(pumatune_bench_preset_run PUBLIC pumatune_cli pumatune_jobs pumatune_ga)

add_executable(bench_tune bench_tune.cc)
target_link_libraries(bench_tune PRIVATE pumatune_bench_preset_run nlohmann_json::nlohmann_json
                      pumatune_flags)

# The paper and default presets over seeds on the validation set (issue "Tuning a control
# engineer would deploy").
add_executable(bench_presets bench_presets.cc)
target_link_libraries(bench_presets PRIVATE pumatune_bench_preset_run pumatune_flags)

add_executable(bench_store bench_store.cc)
target_link_libraries(bench_store PRIVATE pumatune_store pumatune_flags)

add_executable(bench_service bench_service.cc)
target_link_libraries(bench_service PRIVATE pumatune_integration_harness nlohmann_json::nlohmann_json
                      pumatune_flags)
target_compile_definitions(bench_service PRIVATE
  PUMATUNE_COORDINATOR_BINARY="$<TARGET_FILE:pumatune-coordinator>"
  PUMATUNE_WORKER_BINARY="$<TARGET_FILE:pumatune-worker>"
  PUMATUNE_BENCH_TUNE_BINARY="$<TARGET_FILE:bench_tune>")
add_dependencies(bench_service pumatune-coordinator pumatune-worker bench_tune)

add_executable(bench_plan bench_plan.cc)
target_link_libraries(bench_plan PRIVATE pumatune_path pumatune_path_planner
                      nlohmann_json::nlohmann_json pumatune_flags)

# Islands with migration against one population of the same total size.
add_executable(bench_ga_functions bench_ga_functions.cc)
target_link_libraries(bench_ga_functions PRIVATE pumatune_ga pumatune_flags)

# The project's search algorithms against pagmo2's on the presets' fitness at equal budgets.
# pagmo (libpagmo-dev) is this benchmark's dependency alone: no library of the project needs it.
find_package(Pagmo CONFIG QUIET)
if(Pagmo_FOUND)
  add_executable(bench_search bench_search.cc search_results.cc search_runs.cc search_budget.cc
                              pagmo_problem.cc)
  target_link_libraries(bench_search PRIVATE pumatune_bench_preset_run Pagmo::pagmo
                        nlohmann_json::nlohmann_json pumatune_flags)

  # bench_search --merge run as a process on files of runs, and on the runs kept in results/.
  pumatune_add_test(bench_search_merge_test
    SOURCES search_merge_test.cc
    LIBS pumatune_integration_harness nlohmann_json::nlohmann_json
    LABELS cli)
  target_compile_definitions(bench_search_merge_test PRIVATE
    BENCH_SEARCH_BINARY="$<TARGET_FILE:bench_search>"
    PUMATUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_search_merge_test bench_search)

  # W virtual workers on a virtual clock, for bench_scaling (issue 37, item 4).
  add_library(pumatune_bench_virtual_cluster STATIC virtual_cluster.cc)
  target_include_directories(pumatune_bench_virtual_cluster PUBLIC ${PROJECT_SOURCE_DIR})
  pumatune_add_test(virtual_cluster_test
    SOURCES virtual_cluster_test.cc
    LIBS pumatune_bench_virtual_cluster)

  # The engine's units on W virtual workers (ga::UnitExecutor), for bench_scaling's default.
  add_library(pumatune_bench_virtual_executor STATIC virtual_executor.cc)
  target_link_libraries(pumatune_bench_virtual_executor PUBLIC pumatune_bench_virtual_cluster
                        pumatune_ga)
  pumatune_add_test(virtual_executor_test
    SOURCES virtual_executor_test.cc
    LIBS pumatune_bench_virtual_executor pumatune_ga)

  # The default preset's search and pagmo2's archipelago on W virtual workers: time to a target
  # on a virtual clock of measured evaluation costs (issue 37, item 4).
  add_executable(bench_scaling bench_scaling.cc scaling_cost.cc scaling_default.cc
                               scaling_pagmo.cc scaling_results.cc scaling_timeline.cc
                               search_budget.cc pagmo_problem.cc)
  target_link_libraries(bench_scaling PRIVATE pumatune_bench_preset_run
                        pumatune_bench_virtual_executor Pagmo::pagmo nlohmann_json::nlohmann_json
                        pumatune_flags)

  # bench_scaling --merge run as a process on files of rows.
  pumatune_add_test(bench_scaling_merge_test
    SOURCES scaling_merge_test.cc
    LIBS pumatune_integration_harness nlohmann_json::nlohmann_json
    LABELS cli)
  target_compile_definitions(bench_scaling_merge_test PRIVATE
    BENCH_SCALING_BINARY="$<TARGET_FILE:bench_scaling>")
  add_dependencies(bench_scaling_merge_test bench_scaling)
else()
  message(STATUS "bench_search and bench_scaling skipped: libpagmo-dev is not installed")
endif()
