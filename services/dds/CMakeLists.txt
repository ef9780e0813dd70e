# gyrocosim_dds: what the four services share (RAII owners of the DDS entities, checked
# return codes, the start-up / lockstep / end-of-run protocol, the command line).
# Other services link the target by name; CMake resolves names at generate time, so the
# order in which services/ adds its directories does not matter.
file(GLOB dds_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gyrocosim_dds STATIC ${dds_sources})
target_include_directories(gyrocosim_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(gyrocosim_dds PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyrocosim_dds PUBLIC gyrocosim_idl gyrocosim::config gyrocosim::model gyrocosim::federation
                      fastrtps fastcdr Threads::Threads)
# Compiled into each program that links gyrocosim_dds, not into the archive (nothing
# references it, so the linker would leave it out): see the file.
target_sources(gyrocosim_dds INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/link/fastdds_thread_id.cpp
                                        ${CMAKE_CURRENT_SOURCE_DIR}/link/fastdds_session_key.cpp)
target_link_libraries(gyrocosim_dds INTERFACE ${CMAKE_DL_LIBS})
