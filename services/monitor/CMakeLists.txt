# gyro-monitor: a web page of runs (an observer, like gyro-tap, plus Debian's cpp-httplib).
# Its logic without DDS or HTTP is a library of its own, for monitor_test.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(gyrocosim_monitor STATIC monitor.cpp recorded.cpp)
target_include_directories(gyrocosim_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gyrocosim_monitor PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyrocosim_monitor PUBLIC gyrocosim_dds gyrocosim::federation gyrocosim::stability)

add_executable(gyro-monitor main.cpp http.cpp)
target_compile_options(gyro-monitor PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-monitor PRIVATE gyrocosim_monitor PkgConfig::HTTPLIB)

# The page, served from disk beside the program (share/gyrocosim/monitor next to bin/): its
# own files and the plotting library that deploy/setup.sh installed from the committed
# package-lock (npm ci). Copied at every build (copy_page.cmake copies what changed), so an
# edit of the page shows at once; without node_modules the build still succeeds and
# gyro-monitor refuses to start, naming the missing file and the fix.
add_custom_target(gyro-monitor-page
  COMMAND ${CMAKE_COMMAND} -DPAGE=${CMAKE_SOURCE_DIR}/deploy/monitor
          -DOUT=${CMAKE_BINARY_DIR}/share/gyrocosim/monitor -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_page.cmake
  VERBATIM)
add_dependencies(gyro-monitor gyro-monitor-page)

include(GoogleTest)
add_executable(monitor_test monitor_test.cpp)
target_compile_options(monitor_test PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(monitor_test PRIVATE gyrocosim_monitor GTest::gtest GTest::gtest_main)
set_target_properties(monitor_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(monitor_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
