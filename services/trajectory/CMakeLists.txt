add_executable(gyro-trajectory main.cpp)
target_compile_options(gyro-trajectory PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-trajectory PRIVATE gyrocosim_dds gyrocosim::trajectory)
