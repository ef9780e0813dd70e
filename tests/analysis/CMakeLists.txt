# deploy/analysis (gyro_results.py, compare_runs.py) on real gyro-sim runs. Debian's interpreter:
# setup.sh installs python3-numpy, -h5py and -matplotlib for it, not for another python3 on PATH.
find_program(GYROCOSIM_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(case load_run_csv load_run_hdf5 compare_runs bad_input bad_hdf5 load_campaign)
  add_test(NAME analysis.${case}
           COMMAND ${GYROCOSIM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/analysis_test.py ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/${case} ${case})
  set_tests_properties(analysis.${case} PROPERTIES LABELS analysis TIMEOUT 60)
endforeach()
