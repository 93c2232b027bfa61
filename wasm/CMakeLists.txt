# The browser trainer's WebAssembly module: the core and wasm/session.cpp behind the C
# interface of wasm/exports.cpp, as an ES module for a module Web Worker.
#   emcmake cmake -S . -B build-wasm -G Ninja && cmake --build build-wasm
# writes wasm/dist/rotorlab.mjs and rotorlab.wasm (npm start does this when they are
# missing). With -DROTORLAB_WASM_THREADS=ON: rotorlab-threads.* (pthreads); adding
# -DROTORLAB_WASM_RELAXED_SIMD=ON: rotorlab-threads-relaxed.* (fused multiply-adds).
set(ROTORLAB_WASM_OUTPUT_DIR ${CMAKE_SOURCE_DIR}/wasm/dist CACHE PATH "Where the .mjs and .wasm go")
set(name rotorlab)
if(ROTORLAB_WASM_THREADS)
  string(APPEND name -threads)
endif()
if(ROTORLAB_WASM_RELAXED_SIMD)
  string(APPEND name -relaxed)
endif()

add_executable(rotorlab_wasm session.cpp exports.cpp)
target_link_libraries(rotorlab_wasm PRIVATE rotorlab_core)
set_target_properties(rotorlab_wasm PROPERTIES
  OUTPUT_NAME ${name}
  SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY ${ROTORLAB_WASM_OUTPUT_DIR})
target_compile_options(rotorlab_wasm PRIVATE -O3)
target_link_options(rotorlab_wasm PRIVATE
  -O3 -msimd128
  "SHELL:-s MODULARIZE=1"
  "SHELL:-s EXPORT_ES6=1"
  "SHELL:-s EXPORT_NAME=createRotorlab"
  # Loaded in a module worker in the browser; in Node (tests) the caller passes the
  # .wasm bytes as wasmBinary, so nothing relies on Node's fetch.
  "SHELL:-s ENVIRONMENT=web,worker"
  "SHELL:-s ALLOW_MEMORY_GROWTH=1"
  "SHELL:-s INITIAL_MEMORY=33554432"
  "SHELL:-s MAXIMUM_MEMORY=1073741824"
  "SHELL:-s FILESYSTEM=0"
  "SHELL:-s EXPORTED_FUNCTIONS=_malloc,_free"
  "SHELL:-s EXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8")
if(ROTORLAB_WASM_THREADS)
  # One helper thread for the second critic, started with the module.
  target_link_options(rotorlab_wasm PRIVATE "SHELL:-s PTHREAD_POOL_SIZE=1")
endif()
if(ROTORLAB_WASM_RELAXED_SIMD)
  # LLVM 14 writes the multiply-add in the proposal's early encoding; browsers run the
  # standard one (wasm/relaxed_madd.mjs).
  find_program(ROTORLAB_NODE node REQUIRED)
  # A changed rewrite relinks the module, so that it runs again.
  set_property(TARGET rotorlab_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/relaxed_madd.mjs)
  add_custom_command(TARGET rotorlab_wasm POST_BUILD
    COMMAND ${ROTORLAB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/relaxed_madd.mjs ${ROTORLAB_WASM_OUTPUT_DIR}/${name}.wasm
    VERBATIM)
endif()
