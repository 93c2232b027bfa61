file(GLOB ROTORLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rotorlab ${ROTORLAB_CLI_SOURCES})
target_link_libraries(rotorlab PRIVATE rotorlab_core rotorlab_sweep CLI11::CLI11)
set_target_properties(rotorlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
