# The coordinator's Prometheus metrics (prometheus-cpp core): counters and histograms the worker
# pool and the jobs update, gauges read at each scrape. No gRPC.
add_library(pumatune_coordinator_metrics coordinator_metrics.cc)
target_include_directories(pumatune_coordinator_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_coordinator_metrics PUBLIC pumatune_pool pumatune_proto
                      pumatune_metrics prometheus-cpp::core absl::time absl::strings)
