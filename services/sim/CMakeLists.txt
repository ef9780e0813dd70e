add_executable(gyro-sim main.cpp)
target_compile_options(gyro-sim PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-sim PRIVATE gyrocosim::sim)
