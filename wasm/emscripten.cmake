# Settings for the WebAssembly build (emcmake cmake ...), included by the top-level
# CMakeLists.txt before it looks for packages.
#
# Eigen and nlohmann_json are header-only, so the WebAssembly build uses Debian's host
# copies. Emscripten's toolchain file confines package searches to its own sysroot, so
# they are pointed at explicitly. nlohmann_json's own package would put /usr/include on
# the include path, where glibc's headers would shadow Emscripten's libc: it gets a
# directory of its own that holds nothing but the nlohmann headers.

find_path(ROTORLAB_HOST_EIGEN_DIR Eigen3Config.cmake
  PATHS /usr/share/eigen3/cmake /usr/lib/cmake/eigen3 /usr/local/share/eigen3/cmake
  NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
if(ROTORLAB_HOST_EIGEN_DIR AND NOT Eigen3_DIR)
  set(Eigen3_DIR ${ROTORLAB_HOST_EIGEN_DIR} CACHE PATH "Eigen's CMake package (host copy, header-only)")
endif()

find_path(ROTORLAB_HOST_JSON_INCLUDE nlohmann/json.hpp
  PATHS /usr/include /usr/local/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
if(NOT ROTORLAB_HOST_JSON_INCLUDE)
  message(FATAL_ERROR "nlohmann/json.hpp not found on the host (apt-get install nlohmann-json3-dev)")
endif()
set(ROTORLAB_JSON_SHIM ${CMAKE_BINARY_DIR}/host-packages)
file(MAKE_DIRECTORY ${ROTORLAB_JSON_SHIM}/include ${ROTORLAB_JSON_SHIM}/nlohmann_json)
if(NOT EXISTS ${ROTORLAB_JSON_SHIM}/include/nlohmann)
  file(CREATE_LINK ${ROTORLAB_HOST_JSON_INCLUDE}/nlohmann ${ROTORLAB_JSON_SHIM}/include/nlohmann SYMBOLIC)
endif()
file(WRITE ${ROTORLAB_JSON_SHIM}/nlohmann_json/nlohmann_jsonConfig.cmake
"if(NOT TARGET nlohmann_json::nlohmann_json)
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
  set_target_properties(nlohmann_json::nlohmann_json PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES \"${ROTORLAB_JSON_SHIM}/include\")
endif()
")
file(WRITE ${ROTORLAB_JSON_SHIM}/nlohmann_json/nlohmann_jsonConfigVersion.cmake
"set(PACKAGE_VERSION 3)
set(PACKAGE_VERSION_COMPATIBLE TRUE)
")
set(nlohmann_json_DIR ${ROTORLAB_JSON_SHIM}/nlohmann_json CACHE PATH "nlohmann_json (host headers)" FORCE)

# Threads: OFF builds the single-threaded module (the critics update one after the other);
# ON builds with Emscripten's pthreads, which need SharedArrayBuffer, i.e. a page served
# with cross-origin isolation headers. Every object file must then be built with -pthread.
option(ROTORLAB_WASM_THREADS "Build the WebAssembly module with pthreads" OFF)
if(ROTORLAB_WASM_THREADS)
  add_compile_options(-pthread)
  add_link_options(-pthread)
endif()

# Relaxed SIMD: ON builds the matrix kernels' multiply-adds as one fused instruction
# (f32x4.relaxed_madd; nn/gemm.hpp), which plain SIMD128 lacks. Browsers without relaxed
# SIMD refuse such a module, so it is a third module beside the two others.
option(ROTORLAB_WASM_RELAXED_SIMD "Build the WebAssembly module with relaxed SIMD" OFF)
if(ROTORLAB_WASM_RELAXED_SIMD)
  add_compile_options(-mrelaxed-simd)
  add_link_options(-mrelaxed-simd)
endif()

# Exceptions: the core reports bad configurations and checkpoints by throwing, and the
# page shows the message (Emscripten's default aborts on any throw). Native WebAssembly
# exceptions cost nothing until something throws; but with -pthread, Emscripten 3.1.6's
# catch clauses no longer match by type (everything lands in catch (...), the message is
# lost), so the threaded build uses the JavaScript-based exceptions, which work.
if(ROTORLAB_WASM_THREADS)
  set(ROTORLAB_WASM_EXCEPTIONS -fexceptions)
else()
  set(ROTORLAB_WASM_EXCEPTIONS -fwasm-exceptions)
endif()
add_compile_options(${ROTORLAB_WASM_EXCEPTIONS})
add_link_options(${ROTORLAB_WASM_EXCEPTIONS})

# Post-MVP features every browser that runs the page has (and Node 20): memory.copy and
# memory.fill for memcpy/memset (the replay buffer's gathers are copies), and float to
# int conversions that saturate instead of trapping (no range checks around them).
add_compile_options(-mbulk-memory -mnontrapping-fptoint)
add_link_options(-mbulk-memory -mnontrapping-fptoint)
