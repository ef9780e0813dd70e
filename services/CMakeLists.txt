# Every services/<name>/ with a CMakeLists.txt is one program in build/bin/.
file(GLOB service_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT service_dirs)
foreach(dir ${service_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
