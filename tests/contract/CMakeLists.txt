# The replacement contract: an independent correction computer, a plugin law and a replayed
# trajectory in real distributed runs (real processes, real Fast DDS on loopback).
add_test(NAME contract.replace_correction
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replace_correction.sh ${CMAKE_BINARY_DIR}/bin 160
                 ${CMAKE_CURRENT_BINARY_DIR}/replace_correction)
set_tests_properties(contract.replace_correction PROPERTIES LABELS integration TIMEOUT 300)
