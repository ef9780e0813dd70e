add_executable(gyro-correction main.cpp)
target_compile_options(gyro-correction PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-correction PRIVATE gyrocosim_dds gyrocosim::laws)
