add_executable(gyro-stability main.cpp)
target_compile_options(gyro-stability PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-stability PRIVATE gyrocosim::stability gyrocosim::config)
