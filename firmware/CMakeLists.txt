# firmware/: the Crazyflie out-of-tree controller. The firmware itself is built by the
# crazyflie-firmware tree (Makefile, Kbuild, app-config here; see README.md). This file builds
# what can be checked without it:
#   rotorlab_firmware_portable     the portable controller (C99), linked into rotorlab_tests
#   rotorlab_firmware_test_policy  + the policy binding over a generated test header
#   rotorlab_firmware_glue_check   the firmware glue against declarations of the firmware API
#   the Cortex-M4F cross-compile and the QEMU run (tests firmware_qemu_matches_host,
#   firmware_arm_size), when arm-none-eabi-gcc and qemu-system-arm are installed
#   (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm).

set(ROTORLAB_FIRMWARE_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(ROTORLAB_FIRMWARE_PORTABLE_SOURCES
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_airframe.c
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_controller.c
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_figure_eight.c
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_history.c
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_motor_map.c
  ${ROTORLAB_FIRMWARE_SRC}/rotorlab_observation.c)
file(GLOB ROTORLAB_FIRMWARE_HEADERS CONFIGURE_DEPENDS ${ROTORLAB_FIRMWARE_SRC}/*.h)
# The firmware builds with -Wdouble-promotion; the rest keeps the code clean for stricter users.
set(ROTORLAB_FIRMWARE_C_WARNINGS -Wall -Wextra -Werror -Wdouble-promotion -Wshadow -pedantic)

add_library(rotorlab_firmware_portable STATIC ${ROTORLAB_FIRMWARE_PORTABLE_SOURCES})
set_target_properties(rotorlab_firmware_portable PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(rotorlab_firmware_portable PUBLIC ${ROTORLAB_FIRMWARE_SRC})
target_compile_options(rotorlab_firmware_portable PRIVATE ${ROTORLAB_FIRMWARE_C_WARNINGS})
target_link_libraries(rotorlab_firmware_portable PUBLIC m)

# --- test policy and recorded data --------------------------------------------------------
# The header writer (and the atomic file it writes through) is compiled in directly rather
# than through rotorlab_core, so the firmware checks build even while the rest of the core
# is being worked on.
set(ROTORLAB_FIRMWARE_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(rotorlab_firmware_make_test_data tools/make_test_data.cpp ${ROTORLAB_FIRMWARE_REPO_ROOT}/core/nn/policy_header.cpp
  ${ROTORLAB_FIRMWARE_REPO_ROOT}/core/util/atomic_file.cpp)
target_include_directories(rotorlab_firmware_make_test_data PRIVATE ${ROTORLAB_FIRMWARE_REPO_ROOT})
target_link_libraries(rotorlab_firmware_make_test_data PRIVATE rotorlab_firmware_portable)

set(ROTORLAB_FIRMWARE_TEST_POLICY "" CACHE FILEPATH
  "Policy header (e.g. DIR/policy.h from rotorlab train) for the firmware cross-check; empty: a random network")
set(ROTORLAB_FIRMWARE_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_policy)
set(ROTORLAB_FIRMWARE_TEST_HEADER ${ROTORLAB_FIRMWARE_TEST_DIR}/rotorlab_policy.h)
set(ROTORLAB_FIRMWARE_TEST_DATA ${ROTORLAB_FIRMWARE_TEST_DIR}/rotorlab_test_data.h)
set(rotorlab_policy_arguments)
if(ROTORLAB_FIRMWARE_TEST_POLICY)
  set(rotorlab_policy_arguments --policy ${ROTORLAB_FIRMWARE_TEST_POLICY})
endif()

# Writes dir/rotorlab_policy.h and dir/rotorlab_test_data.h for a cross-check program:
# make_test_data with ARGN (a random header for an airframe, or --policy FILE, which it then
# depends on).
function(rotorlab_firmware_test_data dir comment)
  set(depends rotorlab_firmware_make_test_data)
  list(FIND ARGN --policy policy_index)
  if(policy_index GREATER -1)
    math(EXPR policy_index "${policy_index} + 1")
    list(GET ARGN ${policy_index} policy)
    list(APPEND depends ${policy})
  endif()
  add_custom_command(
    OUTPUT ${dir}/rotorlab_policy.h ${dir}/rotorlab_test_data.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND rotorlab_firmware_make_test_data ${ARGN} --header ${dir}/rotorlab_policy.h --data ${dir}/rotorlab_test_data.h
    DEPENDS ${depends}
    COMMENT "Writing the ${comment} firmware test policy header and recorded data"
    VERBATIM)
endfunction()

rotorlab_firmware_test_data(${ROTORLAB_FIRMWARE_TEST_DIR} Crazyflie ${rotorlab_policy_arguments})

# The same for the Crazyflie 2.1 Brushless: a random header trained "for" it and its recording,
# for the Brushless build's cross-check (firmware_qemu_matches_host_brushless).
set(ROTORLAB_FIRMWARE_BRUSHLESS_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_policy_brushless)
rotorlab_firmware_test_data(${ROTORLAB_FIRMWARE_BRUSHLESS_DIR} Brushless --airframe crazyflie_brushless)

add_library(rotorlab_firmware_test_policy STATIC ${ROTORLAB_FIRMWARE_SRC}/rotorlab_policy_binding.c
  ${ROTORLAB_FIRMWARE_TEST_HEADER})
set_target_properties(rotorlab_firmware_test_policy PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(rotorlab_firmware_test_policy PUBLIC ${ROTORLAB_FIRMWARE_TEST_DIR})
target_compile_options(rotorlab_firmware_test_policy PRIVATE ${ROTORLAB_FIRMWARE_C_WARNINGS})
target_link_libraries(rotorlab_firmware_test_policy PUBLIC rotorlab_firmware_portable)

# The host tests (tests/firmware_*_test.cpp) run the portable code and the compiled policy.
if(TARGET rotorlab_tests)
  target_link_libraries(rotorlab_tests PRIVATE rotorlab_firmware_test_policy)
endif()

# --- the firmware glue, compiled against declarations of the firmware API it uses ----------
# Not the firmware's headers (there is no checkout here) but a statement of the API facts the
# glue relies on; param.h/log.h there check each variable's exact type against its declared
# PARAM_/LOG_ type, the mistake the real macros cannot catch at compile time.
add_library(rotorlab_firmware_glue_check OBJECT ${ROTORLAB_FIRMWARE_SRC}/controller_rotorlab.c
  ${ROTORLAB_FIRMWARE_TEST_HEADER})
set_target_properties(rotorlab_firmware_glue_check PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS ON)
target_include_directories(rotorlab_firmware_glue_check PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/test/firmware_api ${ROTORLAB_FIRMWARE_SRC} ${ROTORLAB_FIRMWARE_TEST_DIR})
target_compile_options(rotorlab_firmware_glue_check PRIVATE -Wall -Wextra -Werror -Wdouble-promotion -Wshadow)

# --- host build of the cross-check program -------------------------------------------------
add_executable(rotorlab_firmware_scenario_host qemu/scenario.c qemu/platform_host.c ${ROTORLAB_FIRMWARE_TEST_DATA})
set_target_properties(rotorlab_firmware_scenario_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(rotorlab_firmware_scenario_host PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/qemu)
target_compile_options(rotorlab_firmware_scenario_host PRIVATE ${ROTORLAB_FIRMWARE_C_WARNINGS})
target_link_libraries(rotorlab_firmware_scenario_host PRIVATE rotorlab_firmware_test_policy)

# The cross-check program built for the host over the header and data in test_dir, the
# portable code compiled again with ARGN's definitions (an airframe's).
function(rotorlab_firmware_scenario_host target test_dir)
  add_executable(${target} qemu/scenario.c qemu/platform_host.c ${ROTORLAB_FIRMWARE_PORTABLE_SOURCES}
    ${ROTORLAB_FIRMWARE_SRC}/rotorlab_policy_binding.c ${test_dir}/rotorlab_policy.h ${test_dir}/rotorlab_test_data.h)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/qemu ${ROTORLAB_FIRMWARE_SRC} ${test_dir})
  target_compile_definitions(${target} PRIVATE ${ARGN})
  target_compile_options(${target} PRIVATE ${ROTORLAB_FIRMWARE_C_WARNINGS})
  target_link_libraries(${target} PRIVATE m)
endfunction()
# The Brushless build of it.
rotorlab_firmware_scenario_host(rotorlab_firmware_scenario_host_brushless ${ROTORLAB_FIRMWARE_BRUSHLESS_DIR}
  ROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS)

add_executable(rotorlab_firmware_compare tools/compare_outputs.cpp)

# --- Cortex-M4F cross-compile and QEMU ----------------------------------------------------
find_program(ROTORLAB_ARM_GCC arm-none-eabi-gcc)
find_program(ROTORLAB_ARM_SIZE arm-none-eabi-size)
find_program(ROTORLAB_QEMU_ARM qemu-system-arm)

set(ROTORLAB_ARM_DIR ${CMAKE_CURRENT_BINARY_DIR}/arm)
set(ROTORLAB_ARM_CPU -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
set(ROTORLAB_ARM_COMMON_FLAGS ${ROTORLAB_ARM_CPU} ${ROTORLAB_FIRMWARE_C_WARNINGS}
  -ffunction-sections -fdata-sections -fno-math-errno -fstack-usage)
set(ROTORLAB_ARM_CONTROLLER_SOURCES ${ROTORLAB_FIRMWARE_PORTABLE_SOURCES} ${ROTORLAB_FIRMWARE_SRC}/rotorlab_policy_binding.c)
set(ROTORLAB_ARM_PROGRAM_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/qemu/scenario.c
  ${CMAKE_CURRENT_SOURCE_DIR}/qemu/platform_qemu.c
  ${CMAKE_CURRENT_SOURCE_DIR}/qemu/semihosting.c
  ${CMAKE_CURRENT_SOURCE_DIR}/qemu/startup_stm32f405.c)
file(GLOB ROTORLAB_QEMU_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qemu/*.h)

# One cross-compiled cross-check program per flag set: compiles every source with
# arm-none-eabi-gcc against the test header and data in `test_dir`, links
# rotorlab_scenario_<variant>.elf (target rotorlab_firmware_arm_<variant>), and sets
# rotorlab_arm_<variant>_elf and rotorlab_arm_<variant>_controller_objects (controller + policy
# only, for the size report).
function(rotorlab_arm_program variant test_dir)
  set(directory ${ROTORLAB_ARM_DIR}/${variant})
  set(includes -I${ROTORLAB_FIRMWARE_SRC} -I${test_dir} -I${CMAKE_CURRENT_SOURCE_DIR}/qemu)
  set(controller_objects)
  set(program_objects)
  foreach(source IN LISTS ROTORLAB_ARM_CONTROLLER_SOURCES ROTORLAB_ARM_PROGRAM_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    set(object ${directory}/${name}.o)
    add_custom_command(
      OUTPUT ${object}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${directory}
      COMMAND ${ROTORLAB_ARM_GCC} ${ARGN} ${ROTORLAB_ARM_COMMON_FLAGS} ${includes} -c ${source} -o ${object}
      DEPENDS ${source} ${ROTORLAB_FIRMWARE_HEADERS} ${ROTORLAB_QEMU_HEADERS}
              ${test_dir}/rotorlab_policy.h ${test_dir}/rotorlab_test_data.h
      COMMENT "arm-none-eabi-gcc ${name}.c (Cortex-M4F, ${variant})"
      VERBATIM)
    if(source IN_LIST ROTORLAB_ARM_CONTROLLER_SOURCES)
      list(APPEND controller_objects ${object})
    else()
      list(APPEND program_objects ${object})
    endif()
  endforeach()
  set(elf ${ROTORLAB_ARM_DIR}/rotorlab_scenario_${variant}.elf)
  add_custom_command(
    OUTPUT ${elf}
    COMMAND ${ROTORLAB_ARM_GCC} ${ROTORLAB_ARM_CPU} -nostartfiles --specs=nosys.specs
            -T ${CMAKE_CURRENT_SOURCE_DIR}/qemu/stm32f405.ld -Wl,--gc-sections
            -Wl,-Map=${directory}/rotorlab_scenario.map
            ${program_objects} ${controller_objects} -lm -o ${elf}
    DEPENDS ${program_objects} ${controller_objects} ${CMAKE_CURRENT_SOURCE_DIR}/qemu/stm32f405.ld
    COMMENT "Linking the Cortex-M4F cross-check program (${variant})"
    VERBATIM)
  add_custom_target(rotorlab_firmware_arm_${variant} DEPENDS ${elf})
  set(rotorlab_arm_${variant}_elf ${elf} PARENT_SCOPE)
  set(rotorlab_arm_${variant}_controller_objects ${controller_objects} PARENT_SCOPE)
endfunction()

if(ROTORLAB_ARM_GCC AND ROTORLAB_ARM_SIZE)
  # The flags the cross-check is specified with ...
  rotorlab_arm_program(o2 ${ROTORLAB_FIRMWARE_TEST_DIR} -std=c99 -O2)
  # ... and with the code generation flags the Crazyflie firmware's build uses (GNU C lets GCC
  # fuse multiply-adds), the policy's buffers in .bss as the Makefile asks.
  set(ROTORLAB_ARM_FIRMWARE_FLAGS -std=gnu11 -Os -fno-strict-aliasing -fno-strict-overflow -fconserve-stack
      -Wmissing-braces -DROTORLAB_POLICY_BUFFER_STORAGE=static)
  rotorlab_arm_program(firmware ${ROTORLAB_FIRMWARE_TEST_DIR} ${ROTORLAB_ARM_FIRMWARE_FLAGS})
  set(ROTORLAB_ARM_ELFS ${rotorlab_arm_o2_elf} ${rotorlab_arm_firmware_elf})
  # The Brushless build (make AIRFRAME=crazyflie_brushless) with the firmware's flags.
  rotorlab_arm_program(brushless ${ROTORLAB_FIRMWARE_BRUSHLESS_DIR} ${ROTORLAB_ARM_FIRMWARE_FLAGS}
                       -DROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS)
  add_custom_target(rotorlab_firmware_arm_programs ALL)
  add_dependencies(rotorlab_firmware_arm_programs rotorlab_firmware_arm_o2 rotorlab_firmware_arm_firmware
                   rotorlab_firmware_arm_brushless)
endif()

# Test firmware_qemu_matches_<name>: the host program `host_target` against the Cortex-M4F
# programs `elfs` (a list) under QEMU, outputs in out_dir.
function(rotorlab_qemu_test name host_target elfs out_dir)
  # '|' instead of ';' so the list survives as one command-line argument.
  string(REPLACE ";" "|" elf_argument "${elfs}")
  file(MAKE_DIRECTORY ${out_dir})
  add_test(NAME firmware_qemu_matches_${name}
    COMMAND ${CMAKE_COMMAND}
            -DHOST=$<TARGET_FILE:${host_target}>
            -DCOMPARE=$<TARGET_FILE:rotorlab_firmware_compare>
            -DQEMU=${ROTORLAB_QEMU_ARM} -DELF=${elf_argument} -DOUT=${out_dir}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/run_qemu_test.cmake)
  set_tests_properties(firmware_qemu_matches_${name} PROPERTIES TIMEOUT 300)
endfunction()

if(ROTORLAB_BUILD_TESTS)
  # '|' instead of ';' so the lists survive as one command-line argument each.
  string(REPLACE ";" "|" rotorlab_elfs_argument "${ROTORLAB_ARM_ELFS}")
  if(ROTORLAB_ARM_GCC AND ROTORLAB_ARM_SIZE AND ROTORLAB_QEMU_ARM)
    rotorlab_qemu_test(host rotorlab_firmware_scenario_host "${ROTORLAB_ARM_ELFS}" ${ROTORLAB_ARM_DIR})
    rotorlab_qemu_test(host_brushless rotorlab_firmware_scenario_host_brushless ${rotorlab_arm_brushless_elf}
                       ${ROTORLAB_ARM_DIR}/brushless_check)
  else()
    add_test(NAME firmware_qemu_matches_host
      COMMAND sh -c "echo 'SKIPPED: firmware_qemu_matches_host needs arm-none-eabi-gcc, arm-none-eabi-size and qemu-system-arm (Debian: apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm), then re-run cmake'; exit 77")
    set_tests_properties(firmware_qemu_matches_host PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  if(ROTORLAB_ARM_GCC AND ROTORLAB_ARM_SIZE)
    string(REPLACE ";" "|" rotorlab_o2_objects "${rotorlab_arm_o2_controller_objects}")
    string(REPLACE ";" "|" rotorlab_firmware_objects "${rotorlab_arm_firmware_controller_objects}")
    add_test(NAME firmware_arm_size
      COMMAND ${CMAKE_COMMAND} -DSIZE=${ROTORLAB_ARM_SIZE} -DDIR=${ROTORLAB_ARM_DIR}
              -DO2_OBJECTS=${rotorlab_o2_objects} -DFIRMWARE_OBJECTS=${rotorlab_firmware_objects}
              -DELF=${rotorlab_elfs_argument}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/report_arm_size.cmake)
  else()
    add_test(NAME firmware_arm_size
      COMMAND sh -c "echo 'SKIPPED: firmware_arm_size needs arm-none-eabi-gcc and arm-none-eabi-size (Debian: gcc-arm-none-eabi)'; exit 77")
    set_tests_properties(firmware_arm_size PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()

# --- software in the loop: the controller flies a freshly trained policy -------------------
# tests firmware_sil_*: test/sil/firmware_sil_test.cpp drives the portable controller with
# the core simulator (hover, figure eight, and observation equality with the Environment).
# The policy comes from `rotorlab train --seed 1 --steps 300000` into build/firmware/sil/run;
# that run and the test program are built by the fixture test firmware_sil_build, not by the
# default build target, so editing the core does not retrain on every build, only on the
# next ctest (the run is redone whenever the rotorlab binary changed). tests
# firmware_sil_sac_*: the same with SAC's policy (configs/sac.json, trained until it flies),
# which the firmware flies through the same header contract.
set(ROTORLAB_FIRMWARE_SIL_RUN "" CACHE PATH
  "Run directory of rotorlab train (policy.h, config.json) for the software-in-the-loop tests; empty: train one (seed 1, 300k steps)")

# One suite: the run in `run_dir` (trained there by `rotorlab train ARGN` when ARGN is
# given), its header compiled into the test program, tests firmware_<name>_*.
function(rotorlab_sil_suite name run_dir)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  if(ARGN)
    # rotorlab train refuses a directory that already holds a run: start afresh each time.
    add_custom_command(
      OUTPUT ${run_dir}/policy.h
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${run_dir}
      COMMAND rotorlab train ${ARGN} --out ${run_dir}
      DEPENDS rotorlab
      COMMENT "Training the ${name} policy (rotorlab train ${ARGN})"
      VERBATIM)
  endif()
  set(header ${dir}/include/rotorlab_policy.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E copy ${run_dir}/policy.h ${header}
    DEPENDS ${run_dir}/policy.h
    COMMENT "Taking the trained policy header for the ${name} tests"
    VERBATIM)

  add_library(rotorlab_firmware_${name}_policy STATIC EXCLUDE_FROM_ALL
    ${ROTORLAB_FIRMWARE_SRC}/rotorlab_policy_binding.c ${header})
  set_target_properties(rotorlab_firmware_${name}_policy PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(rotorlab_firmware_${name}_policy PUBLIC ${dir}/include)
  target_compile_options(rotorlab_firmware_${name}_policy PRIVATE ${ROTORLAB_FIRMWARE_C_WARNINGS})
  target_link_libraries(rotorlab_firmware_${name}_policy PUBLIC rotorlab_firmware_portable)

  add_executable(rotorlab_firmware_${name} EXCLUDE_FROM_ALL test/sil/firmware_sil_test.cpp)
  target_link_libraries(rotorlab_firmware_${name} PRIVATE rotorlab_firmware_${name}_policy rotorlab_core
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(rotorlab_firmware_${name} PRIVATE ROTORLAB_SIL_RUN_DIR="${run_dir}")

  add_test(NAME firmware_${name}_build
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target rotorlab_firmware_${name} --config $<CONFIG> --parallel 2)
  # PROCESSORS: training updates the twin critics on two threads; ctest -j counts them.
  # RESOURCE_LOCK: two builds of one tree at once would share ninja's log.
  set_tests_properties(firmware_${name}_build PROPERTIES FIXTURES_SETUP firmware_${name} TIMEOUT 1200 PROCESSORS 2
                       RESOURCE_LOCK rotorlab_build_tree)
  # Started through `cmake -E env` because the program only exists once the build test ran
  # (ctest would otherwise warn, when listing, that it cannot find it).
  foreach(rotorlab_sil_case policy_header_self_test matches_environment hover hover_one_step_late figure_eight)
    add_test(NAME firmware_${name}_${rotorlab_sil_case}
      COMMAND ${CMAKE_COMMAND} -E env $<TARGET_FILE:rotorlab_firmware_${name}> --gtest_filter=firmware_sil.${rotorlab_sil_case})
    set_tests_properties(firmware_${name}_${rotorlab_sil_case} PROPERTIES FIXTURES_REQUIRED firmware_${name} TIMEOUT 120)
  endforeach()
endfunction()

if(ROTORLAB_BUILD_TESTS AND TARGET rotorlab AND TARGET rotorlab_core)
  find_package(GTest REQUIRED)
  if(ROTORLAB_FIRMWARE_SIL_RUN)
    rotorlab_sil_suite(sil ${ROTORLAB_FIRMWARE_SIL_RUN})
  else()
    rotorlab_sil_suite(sil ${CMAKE_CURRENT_BINARY_DIR}/sil/run --seed 1 --steps 300000 --eval-interval 100000 --eval-episodes 64)
  endif()
  rotorlab_sil_suite(sil_sac ${CMAKE_CURRENT_BINARY_DIR}/sil_sac/run --seed 1 --config ${ROTORLAB_FIRMWARE_REPO_ROOT}/configs/sac.json)
endif()

# --- the page's own file on the firmware: tests firmware_page_sac_* ------------------------
# firmware_page_sac_download trains SAC in the browser page as a user does (headless Chromium,
# tests/web/train_in_page.mjs: the default run, trained until the page says it flies) and saves
# the header its Download button gives; rotorlab eval, the software-in-the-loop suite
# (firmware_sil_page_sac_*) and the QEMU cross-check (firmware_qemu_matches_page_sac) then fly
# that file. The programs are built only by firmware_sil_page_sac_build, once the file exists.
find_program(ROTORLAB_NODE node)
find_program(ROTORLAB_CHROMIUM chromium)
if(ROTORLAB_BUILD_TESTS AND TARGET rotorlab AND TARGET rotorlab_core AND ROTORLAB_NODE AND ROTORLAB_CHROMIUM)
  set(page_dir ${CMAKE_CURRENT_BINARY_DIR}/page_sac)
  set(page_header ${page_dir}/run/policy.h)
  add_test(NAME firmware_page_sac_download
    COMMAND ${ROTORLAB_NODE} ${ROTORLAB_FIRMWARE_REPO_ROOT}/tests/web/train_in_page.mjs --algorithm sac --seed 1 --out ${page_header})
  # PROCESSORS: the page's trainer runs on two threads (and the first call builds the module).
  set_tests_properties(firmware_page_sac_download PROPERTIES FIXTURES_SETUP firmware_page_sac_header TIMEOUT 1200 PROCESSORS 2)
  add_test(NAME firmware_page_sac_flies_in_eval
    COMMAND ${CMAKE_COMMAND} -DROTORLAB=$<TARGET_FILE:rotorlab> -DHEADER=${page_header}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect_header_flies.cmake)
  set_tests_properties(firmware_page_sac_flies_in_eval PROPERTIES FIXTURES_REQUIRED firmware_page_sac_header)

  rotorlab_sil_suite(sil_page_sac ${page_dir}/run)
  set_tests_properties(firmware_sil_page_sac_build PROPERTIES FIXTURES_REQUIRED firmware_page_sac_header)
  if(ROTORLAB_ARM_GCC AND ROTORLAB_QEMU_ARM)
    rotorlab_firmware_test_data(${page_dir}/qemu "page's SAC" --policy ${page_header})
    rotorlab_firmware_scenario_host(rotorlab_firmware_scenario_host_page_sac ${page_dir}/qemu)
    set_target_properties(rotorlab_firmware_scenario_host_page_sac PROPERTIES EXCLUDE_FROM_ALL ON)
    rotorlab_arm_program(page_sac ${page_dir}/qemu ${ROTORLAB_ARM_FIRMWARE_FLAGS})
    add_dependencies(rotorlab_firmware_sil_page_sac rotorlab_firmware_scenario_host_page_sac rotorlab_firmware_arm_page_sac)
    rotorlab_qemu_test(page_sac rotorlab_firmware_scenario_host_page_sac ${rotorlab_arm_page_sac_elf} ${page_dir}/qemu_check)
    set_tests_properties(firmware_qemu_matches_page_sac PROPERTIES FIXTURES_REQUIRED firmware_sil_page_sac)
  endif()
endif()
