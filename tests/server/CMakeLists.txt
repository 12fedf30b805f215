# The GA library's tests: one file per component, one binary.
pumatune_add_test(ga_test
  SOURCES
    ga/random_test.cc
    ga/problem_test.cc
    ga/options_test.cc
    ga/operators_test.cc
    ga/migration_test.cc
    ga/fitness_cache_test.cc
    ga/thread_pool_evaluator_test.cc
    ga/engine_test.cc
    ga/stopping_test.cc
    ga/archipelago_test.cc
    ga/dataflow_test.cc
    ga/hybrid_polish_test.cc
    ga/pattern_search_test.cc
    ga/nsga2_test.cc
    ga/nsga2_engine_test.cc
    ga/convergence_test.cc
    ga/cmaes_test.cc
    ga/verify_test.cc
  LIBS pumatune_ga GTest::gmock)

pumatune_add_test(store_test SOURCES store/store_test.cc LIBS pumatune_store pumatune_problems)
pumatune_add_test(store_fault_test SOURCES store/store_fault_test.cc LIBS pumatune_store)
pumatune_add_test(pool_test SOURCES pool/pool_test.cc LIBS pumatune_pool)
pumatune_add_test(point_planner_test SOURCES path/point_planner_test.cc
                  LIBS pumatune_path_planner pumatune_path)
pumatune_add_test(job_queries_test SOURCES jobs/job_queries_test.cc LIBS pumatune_jobs)
pumatune_add_test(island_search_test SOURCES jobs/island_search_test.cc LIBS pumatune_jobs)
pumatune_add_test(seed_from_test SOURCES jobs/seed_from_test.cc LIBS pumatune_jobs)
pumatune_add_test(job_spec_test SOURCES jobs/job_spec_test.cc LIBS pumatune_jobs)
pumatune_add_test(job_manager_test SOURCES jobs/job_manager_test.cc LIBS pumatune_jobs)
pumatune_add_test(verification_test SOURCES jobs/verification_test.cc LIBS pumatune_jobs)
pumatune_add_test(objectives_spec_test SOURCES jobs/objectives_spec_test.cc LIBS pumatune_jobs)
pumatune_add_test(printable_text_test SOURCES jobs/printable_text_test.cc LIBS pumatune_jobs)
pumatune_add_test(event_hub_test SOURCES jobs/event_hub_test.cc LIBS pumatune_jobs)
pumatune_add_test(call_limit_test SOURCES service/call_limit_test.cc LIBS Threads::Threads)
pumatune_add_test(bounded_executor_test SOURCES service/bounded_executor_test.cc
  LIBS pumatune_bounded_executor)
pumatune_add_test(worker_tokens_test SOURCES service/worker_tokens_test.cc
  LIBS pumatune_coordinator_service)
pumatune_add_test(coordinator_options_test SOURCES service/coordinator_options_test.cc
  LIBS pumatune_coordinator_service)
target_compile_definitions(coordinator_options_test PRIVATE PUMATUNE_VERSION="${PROJECT_VERSION}")
target_include_directories(call_limit_test PRIVATE ${PROJECT_SOURCE_DIR})
pumatune_add_test(coordinator_metrics_test SOURCES metrics/coordinator_metrics_test.cc
                  LIBS pumatune_coordinator_metrics)
pumatune_add_test(dashboard_routes_test SOURCES dashboard/routes_test.cc LIBS pumatune_dashboard)
