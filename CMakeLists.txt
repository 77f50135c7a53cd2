cmake_minimum_required(VERSION 3.25)
project(solspace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOLSPACE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SOLSPACE_BUILD_TESTS "Build the test suite" ON)
option(SOLSPACE_BUILD_BENCH "Build the benchmarks" ON)

# ccache (Debian's) when present: a rebuild of an unchanged file is a cache
# hit, in any build folder and any clone. Its cache lives in the user's home.
option(SOLSPACE_CCACHE "Compile through ccache when it is installed" ON)
find_program(SOLSPACE_CCACHE_PROGRAM ccache)
if(SOLSPACE_CCACHE AND SOLSPACE_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SOLSPACE_CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/Dependencies.cmake)
include(cmake/Solspace.cmake)

# Every module under src/ is one static library, solspace::<module>.
file(GLOB solspace_module_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/src/*)
list(SORT solspace_module_dirs)
foreach(dir ${solspace_module_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(apps)
add_subdirectory(examples/cpp)

if(SOLSPACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOLSPACE_BUILD_BENCH AND NOT SOLSPACE_SANITIZE)
  add_subdirectory(bench)
endif()
