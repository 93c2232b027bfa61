# The core: simulator, MDP, networks and TD3. One library shared by the command line,
# the tests, the benchmarks and the WebAssembly build.
file(GLOB ROTORLAB_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nn/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rl/*.cpp)
add_library(rotorlab_core STATIC ${ROTORLAB_CORE_SOURCES})
target_include_directories(rotorlab_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rotorlab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
