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
  cmaes/cmaes.cc
  cmaes/state_codec.cc
  migration.cc
  fitness_cache.cc
  thread_pool_evaluator.cc
  events.cc
  stopping.cc
  nsga2/sorting.cc
  nsga2/variation.cc
  nsga2/nsga2.cc
  nsga2/front.cc
  polish/pattern_search.cc
  unit_box.cc
  scoring.cc
  thread_unit_executor.cc
  ga_island.cc
  cmaes/cmaes_island.cc
  nsga2/nsga2_island.cc
  island_algorithms.cc
  trusted_slots.cc
  stop_reason.cc
  hybrid_polish.cc
  engine.cc)
target_include_directories(pumatune_ga PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(pumatune_ga
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format absl::time
         absl::span absl::flat_hash_map absl::flat_hash_set
  PRIVATE absl::synchronization Threads::Threads)
