add_executable(gyro-logger main.cpp)
target_compile_options(gyro-logger PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-logger PRIVATE gyrocosim_dds gyrocosim::output)
