# The threads that run TraceGenome's simulations off the gRPC threads, a fixed number at once.
add_library(pumatune_bounded_executor bounded_executor.cc)
target_include_directories(pumatune_bounded_executor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_bounded_executor PUBLIC absl::any_invocable absl::synchronization
                      Threads::Threads)

# The coordinator's gRPC services: thin adapters over the job manager and the worker pool.
add_library(pumatune_coordinator_service
  auth.cc coordinator_service.cc backup_call.cc worker_pool_service.cc coordinator_options.cc
  coordinator.cc)
target_include_directories(pumatune_coordinator_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_coordinator_service PUBLIC pumatune_jobs pumatune_dashboard
  pumatune_bounded_executor
  pumatune_proto gRPC::grpc++ gRPC::grpc++_reflection absl::cleanup
  pumatune_process
  pumatune_flags)  # coordinator_options.cc: CLI11, as the worker (worker/flags/)
target_compile_definitions(pumatune_coordinator_service PRIVATE PUMATUNE_VERSION="${PROJECT_VERSION}")

add_executable(pumatune-coordinator main.cc)
target_link_libraries(pumatune-coordinator PRIVATE pumatune_coordinator_service)
