# Multi-host deployment (issue 7): the profiles agree on the endpoint QoS, and the four
# services plus a discovery server, each in its own network namespace, run the
# discovery-server profile (UDP unicast only) and write gyro-sim's files bit for bit.
# namespaces.sh needs root (ip netns); it skips (exit 77) only where namespaces cannot be made.
add_test(NAME multihost.profiles_consistent COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/profiles_consistent.sh)
set_tests_properties(multihost.profiles_consistent PROPERTIES LABELS multihost TIMEOUT 60)

add_test(NAME multihost.namespaces
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/namespaces.sh ${CMAKE_BINARY_DIR}/bin 155
                 ${CMAKE_CURRENT_BINARY_DIR}/namespaces)
set_tests_properties(multihost.namespaces PROPERTIES LABELS multihost TIMEOUT 300 SKIP_RETURN_CODE 77)
