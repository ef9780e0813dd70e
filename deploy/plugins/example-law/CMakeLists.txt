# The example correction-law plugin. Builds inside gyrocosim, or out of tree against the one
# header:  cmake -S deploy/plugins/example-law -B /tmp/law -DGYROCOSIM_INCLUDE_DIR=<dir holding gyrocosim/laws/plugin_abi.h>
cmake_minimum_required(VERSION 3.16)
project(gyrocosim_example_law LANGUAGES C)
if(NOT GYROCOSIM_INCLUDE_DIR)
  set(GYROCOSIM_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../../common/laws/include)
endif()
add_library(gyrocosim_example_law MODULE roitenberg_law.c)
target_include_directories(gyrocosim_example_law PRIVATE ${GYROCOSIM_INCLUDE_DIR})
target_compile_options(gyrocosim_example_law PRIVATE -Wall -Wextra -Werror)
target_link_libraries(gyrocosim_example_law PRIVATE m)
