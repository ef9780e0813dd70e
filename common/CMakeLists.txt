# One library per area. Each area keeps its public headers under
# common/<area>/include/gyrocosim/<area>/ and its sources under common/<area>/src/.
function(gyrocosim_library area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/src/*.cpp)
  add_library(gyrocosim_${area} STATIC ${sources})
  add_library(gyrocosim::${area} ALIAS gyrocosim_${area})
  target_include_directories(gyrocosim_${area} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${area}/include)
  target_compile_options(gyrocosim_${area} PRIVATE ${GYROCOSIM_WARNINGS})
  target_link_libraries(gyrocosim_${area} PUBLIC ${ARGN})
endfunction()

gyrocosim_library(model Eigen3::Eigen SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
# tracks: the vehicle's kinematics below the scenario file (manoeuvring legs, NMEA and GPX
# tracks), so that the scenario's checks and the trajectory use one copy of them.
find_package(tinyxml2 REQUIRED)  # GPX
gyrocosim_library(tracks gyrocosim::model tinyxml2::tinyxml2)
gyrocosim_library(config gyrocosim::model gyrocosim::tracks yaml-cpp)
gyrocosim_library(laws gyrocosim::model gyrocosim::config ${CMAKE_DL_LIBS})
gyrocosim_library(trajectory gyrocosim::model gyrocosim::config)
gyrocosim_library(stability gyrocosim::model gyrocosim::config Eigen3::Eigen)
find_package(HDF5 REQUIRED COMPONENTS C)  # run.h5
# stability: summary.json carries the run's stability certificate (section 2 at every step).
gyrocosim_library(output gyrocosim::model gyrocosim::config gyrocosim::stability HDF5::HDF5)
target_compile_definitions(gyrocosim_output PRIVATE GYROCOSIM_VERSION="${GYROCOSIM_VERSION}")
# The lockstep protocol's rules (no middleware: services/dds adapts them to Fast DDS).
gyrocosim_library(federation)
gyrocosim_library(sim gyrocosim::model gyrocosim::config gyrocosim::laws gyrocosim::trajectory gyrocosim::output)
