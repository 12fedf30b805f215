# Benchmarks: executables that print their figures; not tests.
add_executable(bench_sim bench_sim.cc)
target_link_libraries(bench_sim PRIVATE pumatune_sim)
add_executable(bench_tune bench_tune.cc)
target_link_libraries(bench_tune PRIVATE pumatune_sim pumatune_ga nlohmann_json::nlohmann_json)

add_executable(bench_store bench_store.cc)
target_link_libraries(bench_store PRIVATE pumatune_store)
