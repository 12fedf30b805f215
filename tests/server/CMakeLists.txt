# The GA library's tests: one file per component, one binary.
pumatune_add_test(ga_test
  SOURCES
    ga_random_test.cc
    ga_problem_test.cc
    ga_options_test.cc
    ga_operators_test.cc
    ga_migration_test.cc
    ga_fitness_cache_test.cc
    ga_thread_pool_evaluator_test.cc
    ga_engine_test.cc
    ga_convergence_test.cc
  LIBS pumatune_ga GTest::gmock)

pumatune_add_test(store_test SOURCES store_test.cc LIBS pumatune_store)
pumatune_add_test(pool_test SOURCES pool_test.cc LIBS pumatune_pool)
pumatune_add_test(point_planner_test SOURCES point_planner_test.cc
                  LIBS pumatune_path_planner pumatune_path)
