include(GoogleTest)

# Every test runs with the libm variants that every pumatune process uses (worker/sim/
# portable_libm.h), so that what a test computes in process equals what the services compute.
set(PUMATUNE_TEST_ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4")

# pumatune_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS l1 l2])
# One GoogleTest binary per component, registered with CTest test by test.
function(pumatune_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # A test's own code needs no speed, and -O1 compiles it faster than Release's -O3: what it
  # measures runs in the libraries, built as the product is.
  target_compile_options(${name} PRIVATE -O1)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}"
    ENVIRONMENT "${PUMATUNE_TEST_ENVIRONMENT}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(data)
add_subdirectory(http)
add_subdirectory(worker)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(bench)
add_subdirectory(integration)

# The house format on every tracked C++ file (the fast half of tests/lint.sh).
add_test(NAME clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/tests/lint.sh --format-only
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(clang_format PROPERTIES LABELS unit)
