# Sweeps: many training runs as processes, locally or through Slurm. POSIX processes,
# locks and signals, so native builds only (the browser build has the core without it).
file(GLOB ROTORLAB_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rotorlab_sweep STATIC ${ROTORLAB_SWEEP_SOURCES})
target_link_libraries(rotorlab_sweep PUBLIC rotorlab_run)
