find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/*_test.cpp joins one GoogleTest binary; ctest lists each test case.
file(GLOB ROTORLAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rotorlab_tests ${ROTORLAB_TEST_SOURCES})
target_link_libraries(rotorlab_tests PRIVATE rotorlab_core GTest::gtest GTest::gtest_main)
target_compile_definitions(rotorlab_tests PRIVATE
  ROTORLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ROTORLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(rotorlab_tests DISCOVERY_TIMEOUT 60)

if(ROTORLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB ROTORLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  if(ROTORLAB_BENCH_SOURCES)
    add_executable(rotorlab_microbench ${ROTORLAB_BENCH_SOURCES})
    target_link_libraries(rotorlab_microbench PRIVATE rotorlab_core benchmark::benchmark benchmark::benchmark_main)
  endif()
endif()
