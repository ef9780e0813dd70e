# DDS Security tests (issue 7): real co-simulations under the secure profile, and a real
# intruder process (gyro-intruder) that tries to inject torques without a valid
# certificate, with a forged one, and with a valid one that lacks the permission.
add_executable(gyro-intruder intruder.cpp)
target_compile_options(gyro-intruder PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-intruder PRIVATE gyrocosim_idl fastrtps fastcdr)
set_target_properties(gyro-intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
