# Jobs: spec validation, warm starts, the engine state as stored, running jobs on the worker pool.
add_library(pumatune_jobs job_spec.cc search_spec.cc path_spec.cc engine_state.cc event_hub.cc job_manager.cc
  path_job.cc tuning_run.cc run_context.cc verification.cc job_queries.cc seed_from.cc objectives_spec.cc
  pareto_query.cc attempt_records.cc printable_text.cc)
target_include_directories(pumatune_jobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_jobs PUBLIC pumatune_ga pumatune_pool pumatune_store
                      pumatune_problems pumatune_path pumatune_path_planner pumatune_proto)
target_link_libraries(pumatune_jobs PUBLIC pumatune_coordinator_metrics)
