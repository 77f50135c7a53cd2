# bench/: one folder per benchmarked module, each with its own CMakeLists.txt.
file(GLOB solspace_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT solspace_bench_dirs)
foreach(dir ${solspace_bench_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
