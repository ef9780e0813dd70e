# Soak tests (label soak; not part of the sanitizer stage): a 1-simulated-hour run of the
# four services, twice, and a churn of 6 short runs through deploy/run.sh. The 24 h soak
# and the 50-run churn run on demand (tests/soak/soak.sh --sim-hours 24 --once, churn.sh).
add_test(NAME soak.one_hour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh --sim-hours 1 --domain 137 --bin ${CMAKE_BINARY_DIR}/bin
                 --work ${CMAKE_CURRENT_BINARY_DIR}/one_hour --rss-growth-mb 2)
add_test(NAME soak.churn
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/churn.sh --runs 6 --domain 138 --bin ${CMAKE_BINARY_DIR}/bin
                 --work ${CMAKE_CURRENT_BINARY_DIR}/churn)
set_tests_properties(soak.one_hour soak.churn PROPERTIES LABELS soak TIMEOUT 900)
