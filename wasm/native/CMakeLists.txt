# The browser trainer's session code built natively (same sources as the WebAssembly
# module, native compiler and flags): the reference the WASM-vs-native test and the
# browser benchmark compare against.
add_executable(rotorlab_web_reference reference.cpp ../session.cpp)
target_link_libraries(rotorlab_web_reference PRIVATE rotorlab_core)
set_target_properties(rotorlab_web_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
