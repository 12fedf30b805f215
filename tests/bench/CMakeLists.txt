# Benchmarks: executables that print their figures; not tests.
add_executable(bench_sim bench_sim.cc)
target_link_libraries(bench_sim PRIVATE pumatune_sim)
