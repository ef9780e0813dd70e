add_executable(gyro-plant main.cpp)
target_compile_options(gyro-plant PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-plant PRIVATE gyrocosim_dds gyrocosim::model)
