# The run folder: what `rotorlab train` writes, in which order, and the checks that keep it
# one run's. POSIX locks and fsync, so native builds only.
file(GLOB ROTORLAB_RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rotorlab_run STATIC ${ROTORLAB_RUN_SOURCES})
target_link_libraries(rotorlab_run PUBLIC rotorlab_core)
