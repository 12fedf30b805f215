# The coordinator's SQLite history (SPEC 7 Storage): RAII wrappers over the SQLite C API in
# sqlite/, and the JobStore that owns the schema (SCHEMA.md), with a sub-store per group of tables
# on its connection: GenerationStore, ResultStore, WorkerStore, and PathStore for path jobs.
add_library(pumatune_store
  sqlite/status.cc
  sqlite/database.cc
  sqlite/statement.cc
  sqlite/transaction.cc
  backup.cc
  db_lock.cc
  doubles_blob.cc
  schema.cc
  job_store.cc
  write_faults.cc
  generation_store.cc
  result_store.cc
  worker_store.cc
  path_store.cc)
target_include_directories(pumatune_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_store
  PUBLIC pumatune_proto absl::status absl::statusor absl::strings absl::span
         absl::synchronization
  PRIVATE SQLite::SQLite3 absl::time absl::cord
          pumatune_problems  # migration 9 fills stored specs (problems::FillDefaults)
          pumatune_process)  # its storage faults are logged
