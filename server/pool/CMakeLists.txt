#Dispatch of candidates to connected workers : sees proto messages, no grpc::types.
add_library(pumatune_pool attempt.cc worker_pool.cc)
    target_include_directories(pumatune_pool PUBLIC ${PROJECT_SOURCE_DIR})
        target_link_libraries(pumatune_pool PUBLIC pumatune_proto pumatune_ga absl::synchronization
                                  absl::time absl::status absl::strings absl::span)
