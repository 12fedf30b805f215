# The coordinator's gRPC services: thin adapters over the job manager and the worker pool.
add_library(pumatune_coordinator_service
  auth.cc coordinator_service.cc backup_call.cc worker_pool_service.cc coordinator_options.cc
  coordinator_server.cc)
target_include_directories(pumatune_coordinator_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_coordinator_service PUBLIC pumatune_jobs pumatune_proto
  gRPC::grpc++ gRPC::grpc++_reflection absl::cleanup absl::flags absl::flags_parse
  absl::flags_usage)

add_executable(pumatune-coordinator main.cc)
target_link_libraries(pumatune-coordinator PRIVATE pumatune_coordinator_service)
