# Robot physics and the MRAC closed loop: plain libraries (Eigen, Abseil), no gRPC.
set(PUMATUNE_ROBOT_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/model.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/puma560.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/kinematics.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/dynamics.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/variant.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/closed_form/puma560_closed_form.cc
  CACHE INTERNAL "")
set(PUMATUNE_CONTROL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/control/reference_model.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/control/gains.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/control/adaptation.cc
  CACHE INTERNAL "")
set(PUMATUNE_SIM_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/trajectory.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/scenario.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/dopri5.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/closed_loop.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/simulator.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/trace.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/objective.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/diagnostics_layout.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/tuning.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/validation.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/portable_libm.cc
  CACHE INTERNAL "")
# GA path planning (SPEC 6): the built-in paths, the per-point fitness and the tracking loop.
set(PUMATUNE_PATH_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/path/shapes.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/path/point_fitness.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/path/tracking.cc
  CACHE INTERNAL "")
set(PUMATUNE_WORKER_DEPS Eigen3::Eigen absl::status absl::statusor absl::strings
    absl::str_format absl::time absl::span CACHE INTERNAL "")

add_library(pumatune_robot ${PUMATUNE_ROBOT_SOURCES})
add_library(pumatune_control ${PUMATUNE_CONTROL_SOURCES})
add_library(pumatune_sim ${PUMATUNE_SIM_SOURCES})
add_library(pumatune_path ${PUMATUNE_PATH_SOURCES})
foreach(lib pumatune_robot pumatune_control pumatune_sim pumatune_path)
  target_include_directories(${lib} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${lib} PUBLIC ${PUMATUNE_WORKER_DEPS})
endforeach()
target_link_libraries(pumatune_control PUBLIC pumatune_robot)
target_link_libraries(pumatune_sim PUBLIC pumatune_control pumatune_robot)
target_link_libraries(pumatune_path PUBLIC pumatune_sim)

# The problems: each built from its ProblemSpec and evaluated, with the proto-to-domain mappings
# (protobuf, no gRPC). The coordinator and the CLI use them as the worker does.
add_library(pumatune_problems
  problems/benchmark.cc
  problems/proto_mapping.cc
  problems/tuning_mapping.cc
  problems/tuning_from_proto.cc
  problems/validation_runs.cc
  problems/path_point_from_proto.cc
  problems/problem_registry.cc
  problems/spec_defaults.cc)
target_include_directories(pumatune_problems PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_problems PUBLIC pumatune_sim pumatune_path pumatune_proto absl::synchronization)

# Command lines on CLI11, header-only (no gRPC): a flag else its environment variable, named by
# its source in errors, and the exit codes; the worker's, the coordinator's and the benchmarks'.
add_library(pumatune_flags INTERFACE)
target_include_directories(pumatune_flags INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_flags INTERFACE CLI11::CLI11 absl::status absl::strings)

# What every pumatune server's main needs besides its flags: log lines and stop signals.
add_library(pumatune_process process/stop_signals.cc)
target_include_directories(pumatune_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_process PUBLIC absl::strings absl::synchronization Threads::Threads)

# Prometheus metrics (prometheus-cpp; no gRPC): the worker's, and the HTTP endpoint both the
# worker and the coordinator serve them on.
add_library(pumatune_metrics metrics/endpoint.cc metrics/worker_metrics.cc)
target_include_directories(pumatune_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_metrics PUBLIC prometheus-cpp::core prometheus-cpp::pull
                      absl::status absl::statusor absl::strings absl::time)

# The worker service: the gRPC client of the coordinator's WorkerPool.
add_library(pumatune_worker_service
  service/backoff.cc
  service/task_pool.cc
  service/worker_options.cc
  service/health_server.cc
  service/session.cc
  service/worker_client.cc
  service/run_worker.cc)
target_include_directories(pumatune_worker_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_worker_service PUBLIC pumatune_problems pumatune_flags
                      pumatune_process pumatune_metrics gRPC::grpc++ CLI11::CLI11)
target_compile_definitions(pumatune_worker_service PRIVATE PUMATUNE_VERSION="${PROJECT_VERSION}")
add_executable(pumatune-worker service/main.cc)
target_link_libraries(pumatune-worker PRIVATE pumatune_worker_service)
