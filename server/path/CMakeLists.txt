# The per-point GA of path planning (SPEC 6) on the island GA; no gRPC, no SQLite.
add_library(pumatune_path_planner point_planner.cc)
target_include_directories(pumatune_path_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_path_planner
  PUBLIC pumatune_ga absl::status absl::statusor
  PRIVATE pumatune_problems absl::strings absl::str_format absl::time)
