# Island-model genetic algorithm with MATLAB ga semantics (SPEC 5): plain C++ and Abseil.
add_library(pumatune_ga
  problem.cc
  options.cc
  random.cc
  operators/counts.cc
  operators/ranking.cc
  operators/scaling.cc
  operators/selection.cc
  operators/crossover.cc
  operators/mutation.cc
  operators/creation.cc
  migration.cc
  fitness_cache.cc
  thread_pool_evaluator.cc
  events.cc
  stopping.cc
  engine.cc)
target_include_directories(pumatune_ga PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(pumatune_ga
  PUBLIC absl::status absl::statusor absl::strings absl::str_format absl::time absl::span
         absl::flat_hash_map absl::flat_hash_set
  PRIVATE absl::synchronization Threads::Threads)
