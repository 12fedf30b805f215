# Test data: tuned gains for the solver's tests and benchmarks.
add_library(pumatune_test_data STATIC tuned_gains.cc)
target_include_directories(pumatune_test_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_test_data PUBLIC pumatune_control nlohmann_json::nlohmann_json)
target_compile_definitions(pumatune_test_data PRIVATE
  PUMATUNE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
