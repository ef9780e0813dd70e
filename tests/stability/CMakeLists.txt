# gyro-stability end to end: bad input must fail with a clear message, good input must print
# the section-4 analysis. The scripts write their scenarios to a temp dir.
set(bad_cases missing_key missing_section nonpositive_K nonpositive_B s_outside_26 kappa_outside_27
    other_law missing_file not_yaml no_args unknown_option phi_out_of_range vn_not_a_number ve_negative
    missing_value two_scenarios point_phi_90 point_missing_value point_not_a_number point_with_box)
foreach(c ${bad_cases})
  add_test(NAME stability_cli_bad_${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:gyro-stability> ${c})
  set_tests_properties(stability_cli_bad_${c} PROPERTIES LABELS "stability;cli" TIMEOUT 60)
endforeach()

set(good_cases table json override_fails single_rotor png no_png_unless_asked deterministic point)
foreach(c ${good_cases})
  add_test(NAME stability_cli_${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output.sh $<TARGET_FILE:gyro-stability> ${c})
  set_tests_properties(stability_cli_${c} PROPERTIES LABELS "stability;cli" TIMEOUT 60)
endforeach()

# Every run's stability certificate against gyro-stability (gyro-sim, no DDS; the
# distributed logger's is integration.certificate_distributed).
foreach(c inside polar fast_east other_law)
  add_test(NAME stability_certificate_${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/certificate.sh $<TARGET_FILE_DIR:gyro-stability>
                   ${CMAKE_CURRENT_BINARY_DIR}/certificate_${c} ${c})
  set_tests_properties(stability_certificate_${c} PROPERTIES LABELS "stability;certificate" TIMEOUT 60)
endforeach()
