# A second, independent correction computer: it uses only the generated IDL types, Fast DDS
# and yaml-cpp - none of gyrocosim's libraries - to prove that the replacement contract in
# the README is enough to replace a service.
add_executable(gyro-standalone-correction main.cpp)
target_compile_options(gyro-standalone-correction PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-standalone-correction PRIVATE gyrocosim_idl fastrtps yaml-cpp)
