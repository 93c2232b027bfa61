# One libFuzzer target per parser (issue 16). scripts/fuzz.sh runs each for a few seconds
# from its seed inputs; a crash, sanitizer report or failed check is a finding.
set(ROTORLAB_FUZZ_TARGETS training_config model_json gains_json sweep_file trajectory_file checkpoint simulate_input)
foreach(name ${ROTORLAB_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE rotorlab_sweep)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# simulate_command.cpp takes --model through model_command.cpp (model_option).
target_sources(fuzz_simulate_input PRIVATE ${CMAKE_SOURCE_DIR}/core/cli/simulate_command.cpp
  ${CMAKE_SOURCE_DIR}/core/cli/model_command.cpp)
target_link_libraries(fuzz_simulate_input PRIVATE CLI11::CLI11)
add_custom_target(rotorlab_fuzzers)
foreach(name ${ROTORLAB_FUZZ_TARGETS})
  add_dependencies(rotorlab_fuzzers fuzz_${name})
endforeach()
