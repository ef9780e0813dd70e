# gyro-tap: an observer of runs (reads status and records, writes nothing). Its logic
# without DDS is a library of its own, for tap_test.
add_library(gyrocosim_tap STATIC tap.cpp)
target_include_directories(gyrocosim_tap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gyrocosim_tap PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyrocosim_tap PUBLIC gyrocosim_dds gyrocosim::federation)

add_executable(gyro-tap main.cpp)
target_compile_options(gyro-tap PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-tap PRIVATE gyrocosim_tap)

include(GoogleTest)
add_executable(tap_test tap_test.cpp)
target_compile_options(tap_test PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(tap_test PRIVATE gyrocosim_tap GTest::gtest GTest::gtest_main)
set_target_properties(tap_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(tap_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
