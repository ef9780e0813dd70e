# Integration tests: bash scripts that run the services as real processes over real
# Fast DDS (the loopback profile). Each test gets its own DDS domain id and work
# directory, so ctest -j can run them side by side; each checks that it leaves no
# process and no Fast DDS shared-memory file behind.
function(gyrocosim_integration_test name domain timeout)
  add_test(NAME integration.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

# The same with a script that takes arguments: gyrocosim_integration_case(NAME SCRIPT DOMAIN TIMEOUT ARGS...).
function(gyrocosim_integration_case name script domain timeout)
  add_test(NAME integration.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

gyrocosim_integration_test(local_equivalence 110 180)
gyrocosim_integration_test(order_and_repeat 111 300)
gyrocosim_integration_test(missing_service 112 180)
gyrocosim_integration_test(run_script 113 300)

# Reliability (domains 120-139): faults, crash safety, loss, intruders, bad input.
set(domain 120)
foreach(signal KILL STOP)
  foreach(service trajectory plant correction logger)
    string(TOLOWER ${signal} sig)
    gyrocosim_integration_case(fault_${sig}_${service} faults ${domain} 120 ${service} ${signal})
    math(EXPR domain "${domain} + 1")
  endforeach()
endforeach()
# A fault's crash report (not under AddressSanitizer, which reports faults itself).
if(NOT GYROCOSIM_SANITIZE)
  gyrocosim_integration_case(fault_segv_plant faults 114 120 plant SEGV)
endif()
gyrocosim_integration_test(logger_flush 128 120)
gyrocosim_integration_test(interrupt 129 180)
gyrocosim_integration_case(packet_loss_10 packet_loss 130 240 10)
gyrocosim_integration_case(packet_loss_30 packet_loss 131 300 30)
gyrocosim_integration_test(intruder 132 120)
gyrocosim_integration_test(bad_scenarios 134 300)
gyrocosim_integration_test(bad_samples 135 300)
gyrocosim_integration_test(singular 136 120)
gyrocosim_integration_test(exit_watchdog 139 120)
# Runs sharing a domain, each in its run's partition; malformed Status (domains 180-189).
gyrocosim_integration_test(multi_run 180 240)
gyrocosim_integration_test(other_run 181 120)
gyrocosim_integration_test(malformed_status 182 240)
# Observers (domains 170-179): gyro-tap before, during, re-attached, killed, three at once.
set(domain 170)
foreach(mode before midrun reattach kill three malformed)
  gyrocosim_integration_case(tap_${mode} tap_run ${domain} 120 ${mode})
  math(EXPR domain "${domain} + 1")
endforeach()
# run.h5 (domains 210-214): its contents, a SIGKILLed logger's file, the logger's failure path.
set(domain 210)
foreach(mode contents kill_logger failed)
  gyrocosim_integration_case(h5_${mode} h5_run ${domain} 120 ${mode})
  math(EXPR domain "${domain} + 1")
endforeach()
# The stability certificate, logger against gyro-sim (domains 215-219).
gyrocosim_integration_test(certificate_distributed 215 120)
# Every program's usage error exits with the one code of exit_codes.hpp (no DDS).
add_test(NAME integration.usage_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/usage_errors.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/usage_errors)
set_tests_properties(integration.usage_errors PROPERTIES LABELS integration TIMEOUT 60)
# The table checker of the tests above, on damaged tables (no DDS).
add_test(NAME integration.verify_tables_checker
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verify_tables_test.sh ${CMAKE_CURRENT_BINARY_DIR}/verify_tables_checker)
set_tests_properties(integration.verify_tables_checker PROPERTIES LABELS unit TIMEOUT 60)

# Fast DDS's WriterProxy::get_thread_id() as every gyrocosim_dds program answers it.
add_executable(fastdds_thread_id_test fastdds_thread_id_test.cpp)
target_compile_options(fastdds_thread_id_test PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(fastdds_thread_id_test PRIVATE gyrocosim_dds GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
set_target_properties(fastdds_thread_id_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(fastdds_thread_id_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The soak tests live beside (tests/soak/), registered from here.
add_subdirectory(${CMAKE_SOURCE_DIR}/tests/soak ${CMAKE_BINARY_DIR}/tests/soak)

# The sanitizer stage of deploy/test.sh runs the unit and integration tests again, except
# these: each repeats, with another service or another rate, a path that a test run there
# already covers (fault_stop_plant/logger, fault_kill_plant, packet_loss_30, the other tap
# modes; malformed Status samples: tap_malformed and hostile_strings; the start-up orders,
# another run, a missing member and the way out: the protocol's unit tests and multi_run),
# and CI's time is bounded.
set(release_only integration.fault_stop_trajectory integration.fault_stop_correction
    integration.fault_kill_trajectory integration.fault_kill_correction integration.fault_kill_logger
    integration.packet_loss_10 integration.tap_before integration.tap_reattach integration.order_and_repeat
    integration.malformed_status integration.other_run integration.missing_service integration.exit_watchdog)
set_property(TEST ${release_only} APPEND PROPERTY LABELS release-only)
