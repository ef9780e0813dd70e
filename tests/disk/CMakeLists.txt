# A full disk (issue 19): each test mounts a small tmpfs (root; exit 77 where it cannot).
# Domains 183-190. The logger's case starts services, so it runs under ASan too.
set(domain 183)
foreach(mode sim logger)
  add_test(NAME disk.full_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full.sh ${CMAKE_BINARY_DIR}/bin ${domain}
                   ${CMAKE_CURRENT_BINARY_DIR}/full_${mode} ${mode})
  math(EXPR domain "${domain} + 1")
endforeach()
set_tests_properties(disk.full_sim PROPERTIES LABELS disk TIMEOUT 120 SKIP_RETURN_CODE 77)
set_tests_properties(disk.full_logger PROPERTIES LABELS "disk;integration" TIMEOUT 180 SKIP_RETURN_CODE 77)
# A file system gone read-only under gyro-sim (an ext4 image on a loop device, made to fail).
add_test(NAME disk.readonly_sim
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readonly.sh ${CMAKE_BINARY_DIR}/bin 185 ${CMAKE_CURRENT_BINARY_DIR}/readonly_sim)
set_tests_properties(disk.readonly_sim PROPERTIES LABELS disk TIMEOUT 60 SKIP_RETURN_CODE 77)
