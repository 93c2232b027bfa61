# The core: simulator, MDP, networks and TD3. One library shared by the command line,
# the tests, the benchmarks and the WebAssembly build.
file(GLOB ROTORLAB_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nn/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mdp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rl/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp)
# The airframe presets (models/*.json) compiled in as text: core/sim/model_presets.hpp.
file(GLOB ROTORLAB_MODEL_PRESET_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*.json)
list(SORT ROTORLAB_MODEL_PRESET_FILES)
string(REPLACE ";" "|" rotorlab_preset_argument "${ROTORLAB_MODEL_PRESET_FILES}")
set(ROTORLAB_MODEL_PRESET_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/model_preset_files.cpp)
add_custom_command(
  OUTPUT ${ROTORLAB_MODEL_PRESET_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ROTORLAB_MODEL_PRESET_SOURCE} -DFILES=${rotorlab_preset_argument}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_model_presets.cmake
  DEPENDS ${ROTORLAB_MODEL_PRESET_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_model_presets.cmake
  COMMENT "Embedding the airframe presets (models/*.json)"
  VERBATIM)
# A data file the project ships compiled in as the text of `extern const char SYMBOL[]`
# (cmake/embed_text.cmake), so every build reads the very file; the source goes to OUT_VAR.
function(rotorlab_embed_text OUT_VAR FILE SYMBOL)
  get_filename_component(name ${FILE} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}_text.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DFILE=${FILE} -DSYMBOL=${SYMBOL} -P ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${FILE} ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${FILE}"
    VERBATIM)
  set(${OUT_VAR} ${out} PARENT_SCOPE)
endfunction()
# The flight readiness suite (core/rl/readiness.hpp) and the tracking recipe
# (training_config.hpp's tracking_training_config).
rotorlab_embed_text(ROTORLAB_READINESS_SOURCE ${CMAKE_SOURCE_DIR}/configs/readiness.json kReadinessSuiteText)
rotorlab_embed_text(ROTORLAB_TRACKING_SOURCE ${CMAKE_SOURCE_DIR}/configs/tracking.json kTrackingConfigText)
add_library(rotorlab_core STATIC ${ROTORLAB_CORE_SOURCES} ${ROTORLAB_MODEL_PRESET_SOURCE} ${ROTORLAB_READINESS_SOURCE}
            ${ROTORLAB_TRACKING_SOURCE})
target_include_directories(rotorlab_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rotorlab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

# The single environment's RK4 (sim/quadrotor_dynamics.cpp, where its float instance lives)
# works on 17-value arrays: GCC's auto-vectoriser turns the whole-state loops into vector
# stores that the scalar derivative code then reads back element by element, stalling
# store forwarding (measured: 2x slower steps). The batch does not need the
# auto-vectoriser (it uses explicit packs), the single step is better without it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sim/quadrotor_dynamics.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mdp/environment.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
endif()
