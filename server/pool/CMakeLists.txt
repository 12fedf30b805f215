# Dispatch of candidates to connected workers, and the GA's evaluator over them (with the
# verification of results by replication): proto messages, no gRPC types.
add_library(pumatune_pool attempt.cc worker_pool.cc remote_evaluator.cc)
target_include_directories(pumatune_pool PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_pool PUBLIC pumatune_proto pumatune_ga pumatune_problems
                      absl::synchronization absl::time absl::status absl::strings absl::span)
