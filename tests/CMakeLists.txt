include(GoogleTest)
add_subdirectory(plugins)

# Unit tests: tests/unit/<name>_test.cpp, one executable each, pure cores without DDS.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
foreach(src ${unit_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${GYROCOSIM_WARNINGS})
  target_link_libraries(${name} PRIVATE gyrocosim::model gyrocosim::config gyrocosim::laws
                        gyrocosim::trajectory gyrocosim::stability gyrocosim::output gyrocosim::sim gyrocosim::federation
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GYROCOSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             GYROCOSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(${name} gyrocosim_example_law ${GYROCOSIM_TEST_PLUGINS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
add_subdirectory(stability)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
add_subdirectory(contract)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/multihost/CMakeLists.txt)
  add_subdirectory(multihost)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/security/CMakeLists.txt)
  add_subdirectory(security)
endif()
