# The performance benchmark (issue 6): programs that deploy/bench.sh runs, and one ctest
# test (label "bench") that runs it in --quick mode and checks that bench.json is complete.
# Times are not judged: the benchmark is not a test.

# The transport's own limit: a Fast DDS ping-pong with the services' profiles and types.
add_executable(gyro-bench-pingpong pingpong.cpp)
target_compile_options(gyro-bench-pingpong PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-bench-pingpong PRIVATE gyrocosim_dds)

# CPU time and peak RSS of one process (GNU time is not part of a fresh Debian).
add_executable(gyro-bench-rusage rusage.cpp)
target_compile_options(gyro-bench-rusage PRIVATE ${GYROCOSIM_WARNINGS})

# The in-process kernels (Google Benchmark, Debian's libbenchmark-dev).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(gyro-bench-kernels kernels.cpp)
  target_compile_options(gyro-bench-kernels PRIVATE ${GYROCOSIM_WARNINGS})
  target_compile_definitions(gyro-bench-kernels PRIVATE GYROCOSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(gyro-bench-kernels PRIVATE gyrocosim::model gyrocosim::config gyrocosim::laws
                        gyrocosim::trajectory gyrocosim::output benchmark::benchmark)
else()
  message(WARNING "Google Benchmark not found (Debian: libbenchmark-dev): gyro-bench-kernels is not built")
endif()

# deploy/bench.sh --quick on the programs of this build, on its own DDS domains (the
# integration tests use 110-113, bench.sh by default 140-141), then the check of bench.json.
add_test(NAME bench.quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/quick_test.sh ${CMAKE_BINARY_DIR}/bin 150
                 ${CMAKE_CURRENT_BINARY_DIR}/quick)
set_tests_properties(bench.quick PROPERTIES LABELS bench TIMEOUT 240)

# deploy/bench/monitor.sh's figures from its windows, on made-up step times (no DDS, no browser).
add_test(NAME bench.window_steps COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/window_steps_test.py)
set_tests_properties(bench.window_steps PROPERTIES LABELS bench TIMEOUT 60)
