cmake_minimum_required(VERSION 3.20)
project(rotorlab LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Native builds use this machine's vector units (AVX-512 here); turn off for binaries
# that must run on any x86-64.
option(ROTORLAB_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(ROTORLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROTORLAB_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
# The CI's second build (scripts/test.sh, build-asan): the unit tests under AddressSanitizer
# and UndefinedBehaviorSanitizer, and with clang a libFuzzer target per parser (tests/fuzz).
option(ROTORLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTORLAB_FUZZ "Build the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports its own AVX-512 intrinsics headers (`__Y = __Y`) as maybe-uninitialized
  # whenever Eigen inlines them (GCC bug 105593); the warning says nothing about our code.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(EMSCRIPTEN)
  add_compile_options(-msimd128)
elseif(ROTORLAB_NATIVE)
  add_compile_options(-march=native)
endif()
# The simulator is written so loops over environments vectorise; errno-free math lets
# sqrt and friends stay inside those loops. Full -ffast-math is avoided: NaN checks matter.
add_compile_options(-fno-math-errno -fopenmp-simd)
if(ROTORLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROTORLAB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer, in every library
endif()

if(EMSCRIPTEN)
  include(${CMAKE_SOURCE_DIR}/wasm/emscripten.cmake)  # host header-only packages, exceptions, threads option
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
if(NOT EMSCRIPTEN)
  find_package(CLI11 REQUIRED)
  add_subdirectory(core/run)
  add_subdirectory(core/sweep)
  add_subdirectory(core/cli)
  if(ROTORLAB_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
    if(ROTORLAB_FUZZ)
      add_subdirectory(tests/fuzz)
    endif()
  endif()
  add_subdirectory(firmware)
  add_subdirectory(wasm/native)
else()
  add_subdirectory(wasm)
endif()
