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

# The products' 16-byte path, which the WebAssembly module trains with (its tiles, depth
# blocks, column panels and stationary groups), tested on an x86-64 host too: the gemm
# test again, built for baseline x86-64 (SSE2) whatever -march the build uses.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_executable(rotorlab_gemm_sse2_tests nn_gemm_test.cpp)
  target_compile_options(rotorlab_gemm_sse2_tests PRIVATE -march=x86-64 -mtune=generic)
  target_include_directories(rotorlab_gemm_sse2_tests PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(rotorlab_gemm_sse2_tests PRIVATE Eigen3::Eigen GTest::gtest GTest::gtest_main)
  gtest_discover_tests(rotorlab_gemm_sse2_tests TEST_PREFIX "sse2." DISCOVERY_TIMEOUT 60)
endif()

# The layers (README, "Architecture"): no include runs from a lower layer to a higher one.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME include_layers_catch_a_back_edge COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_layers.py --self-test)
# The README's architecture section names every file of core/.
add_test(NAME readme_lists_core COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_lists_core.py ${CMAKE_SOURCE_DIR})
# The manual's relative links (README.md, docs/*.md, firmware/README.md) lead to a file and section.
add_test(NAME docs_links COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links.py ${CMAKE_SOURCE_DIR})

if(ROTORLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB ROTORLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  if(ROTORLAB_BENCH_SOURCES)
    add_executable(rotorlab_microbench ${ROTORLAB_BENCH_SOURCES})
    target_link_libraries(rotorlab_microbench PRIVATE rotorlab_core benchmark::benchmark benchmark::benchmark_main)
  endif()
endif()

# The sweep tests: a binary of their own, so that each group is one ctest entry named
# sweep_* with its own fixtures: the local sweep's table (which the resume and Slurm
# tests must reproduce) and a real single-node Slurm cluster started on this machine.
# A GoogleTest binary of tests/DIR/*_test.cpp on the sweep library (and the core), and
# ctest entries that each run the test suites matching a filter.
function(rotorlab_test_binary target dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE rotorlab_sweep GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    ROTORLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ROTORLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
endfunction()
function(rotorlab_filtered_test binary name filter)
  add_test(NAME ${name} COMMAND ${binary} --gtest_filter=${filter})
endfunction()

rotorlab_test_binary(rotorlab_sweep_tests sweep)
function(rotorlab_sweep_test name filter)
  rotorlab_filtered_test(rotorlab_sweep_tests ${name} ${filter})
endfunction()
rotorlab_sweep_test(sweep_file "SweepFile.*")
rotorlab_sweep_test(sweep_report "SweepReport.*")
rotorlab_sweep_test(sweep_local "SweepLocal.*")
rotorlab_sweep_test(sweep_resume "SweepResume.*")
rotorlab_sweep_test(sweep_slurm "SweepSlurm.*")
set_tests_properties(sweep_local PROPERTIES FIXTURES_SETUP sweep_local_table)
set_tests_properties(sweep_resume PROPERTIES FIXTURES_REQUIRED sweep_local_table)

set(ROTORLAB_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm_cluster)
add_test(NAME sweep_slurm_start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/start.sh ${ROTORLAB_SLURM_DIR})
add_test(NAME sweep_slurm_stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/stop.sh ${ROTORLAB_SLURM_DIR})
set_tests_properties(sweep_slurm_start PROPERTIES FIXTURES_SETUP slurm TIMEOUT 120)
set_tests_properties(sweep_slurm_stop PROPERTIES FIXTURES_CLEANUP slurm)
set_tests_properties(sweep_slurm PROPERTIES
  FIXTURES_REQUIRED "slurm;sweep_local_table"
  ENVIRONMENT SLURM_CONF=${ROTORLAB_SLURM_DIR}/slurm.conf
  TIMEOUT 600)

# The reliability tests (issue 16): one ctest entry per class of defect, reliability_*.
rotorlab_test_binary(rotorlab_reliability_tests reliability)
rotorlab_filtered_test(rotorlab_reliability_tests reliability_run_folder "RunFolder.*:RunIdentity.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_complete_output "CompleteOutput.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_input_limits "InputLimits.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_divergence "Divergence.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_truthful_reports "TruthfulReports.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_hostile_input "HostileInput.*")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_user_files "UserFiles.*")
# The crash points: rotorlab killed before its k-th file change, for every k, by a
# preloaded library.
add_library(rotorlab_crash_at_write SHARED reliability/crash_at_write.c)
target_link_libraries(rotorlab_crash_at_write PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(rotorlab_reliability_tests rotorlab_crash_at_write)
target_compile_definitions(rotorlab_reliability_tests PRIVATE ROTORLAB_CRASH_AT_WRITE="$<TARGET_FILE:rotorlab_crash_at_write>")
rotorlab_filtered_test(rotorlab_reliability_tests reliability_crash_points "CrashPoints.*")
