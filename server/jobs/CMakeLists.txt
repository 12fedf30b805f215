# Jobs, in three rooms: spec/ compiles and checks a submitted spec (and a warm start's rows),
# run/ runs a compiled job on the worker pool (the tuning and path runners, resume from the stored
# engine state, verification of the best), queries/ answers the read RPCs from the store. The
# JobManager (queue, runners, cancel) and the EventHub (events to watchers) stand at the door.
add_library(pumatune_jobs
  job_manager.cc event_hub.cc
  spec/job_spec.cc spec/search_spec.cc spec/path_spec.cc spec/objectives_spec.cc
  spec/printable_text.cc spec/seed_from.cc spec/compiled_jobs.cc
  run/tuning_run.cc run/path_job.cc run/run_context.cc run/engine_state.cc run/attempt_records.cc
  run/verification.cc
  queries/job_queries.cc queries/pareto_query.cc queries/island_search.cc)
target_include_directories(pumatune_jobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_jobs PUBLIC pumatune_ga pumatune_pool pumatune_store
                      pumatune_problems pumatune_path pumatune_path_planner pumatune_proto)
target_link_libraries(pumatune_jobs PUBLIC pumatune_coordinator_metrics)
