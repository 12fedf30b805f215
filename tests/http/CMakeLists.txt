# An HTTP client for the tests of the metrics and dashboard endpoints.
add_library(pumatune_test_http STATIC http_client.cc)
target_include_directories(pumatune_test_http PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_test_http PUBLIC absl::status absl::statusor absl::strings
                      absl::time)
