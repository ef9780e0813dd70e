# The topic types, generated at build time by fastddsgen (never edited by hand) into one
# library. Generated code is not ours: it is compiled without -Werror, and its headers are
# SYSTEM includes so that their warnings do not fail the services built with -Werror.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/gyrocosim_topics.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
get_filename_component(idl_base ${idl_file} NAME_WE)
set(gen_files ${gen_dir}/${idl_base}.h ${gen_dir}/${idl_base}.cxx
              ${gen_dir}/${idl_base}PubSubTypes.h ${gen_dir}/${idl_base}PubSubTypes.cxx)

add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${idl_file}
  DEPENDS ${idl_file}
  COMMENT "fastddsgen: generating the topic types from ${idl_base}.idl"
  VERBATIM)

add_library(gyrocosim_idl STATIC ${gen_files})
add_library(gyrocosim::idl ALIAS gyrocosim_idl)
target_include_directories(gyrocosim_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(gyrocosim_idl PUBLIC fastrtps fastcdr)
