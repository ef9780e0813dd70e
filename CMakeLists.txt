cmake_minimum_required(VERSION 3.20)
project(gyrocosim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(GYROCOSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(GYROCOSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings are errors for the project's own code; generated IDL code gets its own target without -Werror.
set(GYROCOSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

find_package(SUNDIALS 6 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

set(GYROCOSIM_VERSION ${PROJECT_VERSION})

enable_testing()
add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(tests)

# The example correction-law plugin (a user's law, built against plugin_abi.h alone).
add_subdirectory(deploy/plugins/example-law)

# The one header a plugin author needs.
install(FILES common/laws/include/gyrocosim/laws/plugin_abi.h DESTINATION include/gyrocosim/laws)
