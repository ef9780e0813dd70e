# DDS Security tests (issue 7): real co-simulations under the secure profile, and a real
# intruder process (gyro-intruder) that tries to inject torques without a valid
# certificate, with a forged one, and with a valid one that lacks the permission.
add_executable(gyro-intruder intruder.cpp)
target_compile_options(gyro-intruder PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(gyro-intruder PRIVATE gyrocosim_idl fastrtps fastcdr)
set_target_properties(gyro-intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Each test: its own DDS domain, its own work directory; all on one host (loopback and shared
# memory). Domains in use: 110-113 and 120-139 integration (soak 137-138), 140-141 bench.sh,
# 150 bench.quick, 154-160 multihost, security (these four: 154, 157-159) and contract,
# 170-179 gyro-tap, 180-189 the federation's integration tests.
function(gyrocosim_security_test name domain)
  add_test(NAME security.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(security.${name} PROPERTIES LABELS security TIMEOUT 300)
endfunction()
gyrocosim_security_test(equivalence 154)
gyrocosim_security_test(no_certificate 157)
gyrocosim_security_test(forged_certificate 158)
gyrocosim_security_test(not_permitted 159)
# Fast DDS's session keys as every gyrocosim_dds program derives them (no DDS traffic).
add_executable(fastdds_session_key_test session_key_test.cpp)
target_compile_options(fastdds_session_key_test PRIVATE ${GYROCOSIM_WARNINGS})
target_link_libraries(fastdds_session_key_test PRIVATE gyrocosim_dds GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
set_target_properties(fastdds_session_key_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(fastdds_session_key_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Issue 19 (domains 191-199): a valid identity speaking for another role.
gyrocosim_security_test(impersonation 191)
gyrocosim_security_test(startup_retry 192)
# Text from the wire, escaped in every log (no security: label integration, ASan too).
add_test(NAME integration.hostile_strings
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/integration/hostile_strings.sh ${CMAKE_BINARY_DIR}/bin 195
                 ${CMAKE_BINARY_DIR}/tests/integration/hostile_strings)
set_tests_properties(integration.hostile_strings PROPERTIES LABELS "integration;security" TIMEOUT 240)
# A short loop of secure start-ups (2; STARTUPS=50 on demand: README "Security").
gyrocosim_security_test(startup_loop 193)
