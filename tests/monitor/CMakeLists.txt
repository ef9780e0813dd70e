# gyro-monitor (domains 224-231): a real run, the monitor, and Debian's chromium driven
# headless by puppeteer-core (deploy/monitor/node_modules, from the committed package-lock).
# safety and kill start services and must also pass under ASan: label integration too.
function(gyrocosim_monitor_test name domain timeout labels)
  add_test(NAME monitor.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_run.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/${name} ${name})
  set_tests_properties(monitor.${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()

gyrocosim_monitor_test(browser_live 224 120 monitor)
gyrocosim_monitor_test(browser_recorded 225 60 monitor)
gyrocosim_monitor_test(safety 226 120 "monitor;integration")
gyrocosim_monitor_test(kill 227 120 "monitor;integration")
