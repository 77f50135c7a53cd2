# tests/ mirrors src/: one folder per module, each with its own CMakeLists.txt.
file(GLOB solspace_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT solspace_test_dirs)
foreach(dir ${solspace_test_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
