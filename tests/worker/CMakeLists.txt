pumatune_add_test(robot_test SOURCES robot/robot_test.cc LIBS pumatune_robot)
pumatune_add_test(variant_test SOURCES robot/variant_test.cc LIBS pumatune_robot)
pumatune_add_test(control_test SOURCES control/control_test.cc LIBS pumatune_sim)
pumatune_add_test(sim_test SOURCES sim/sim_test.cc LIBS pumatune_sim)

# The worker sources again, compiled with Eigen's run-time allocation check and assertions on.
add_library(pumatune_worker_no_malloc STATIC
  ${PUMATUNE_ROBOT_SOURCES} ${PUMATUNE_CONTROL_SOURCES} ${PUMATUNE_SIM_SOURCES})
target_include_directories(pumatune_worker_no_malloc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_worker_no_malloc PUBLIC ${PUMATUNE_WORKER_DEPS})
set_source_files_properties(sim/no_malloc_test.cc PROPERTIES COMPILE_OPTIONS -Wno-mismatched-new-delete)
target_compile_definitions(pumatune_worker_no_malloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(pumatune_worker_no_malloc PUBLIC -UNDEBUG)
pumatune_add_test(no_malloc_test SOURCES sim/no_malloc_test.cc LIBS pumatune_worker_no_malloc)
pumatune_add_test(tuning_test SOURCES sim/tuning_test.cc LIBS pumatune_sim)
pumatune_add_test(problem_registry_test SOURCES problems/problem_registry_test.cc
                  LIBS pumatune_problems)
pumatune_add_test(service_flags_test SOURCES service/flags_test.cc LABELS cli)
target_compile_definitions(service_flags_test PRIVATE
  PUMATUNE_WORKER_BINARY="$<TARGET_FILE:pumatune-worker>")
add_dependencies(service_flags_test pumatune-worker)
pumatune_add_test(service_worker_client_test SOURCES service/worker_client_test.cc
                  LIBS pumatune_worker_service)
pumatune_add_test(path_test SOURCES path/path_test.cc LIBS pumatune_path)
pumatune_add_test(solver_test SOURCES sim/solver_test.cc LIBS pumatune_sim pumatune_test_data)
pumatune_add_test(adaptation_test SOURCES sim/adaptation_test.cc LIBS pumatune_sim pumatune_test_data)
pumatune_add_test(validation_test SOURCES sim/validation_test.cc LIBS pumatune_sim pumatune_test_data)
pumatune_add_test(metrics_test SOURCES metrics/metrics_test.cc
                  LIBS pumatune_metrics pumatune_test_http absl::strings)
