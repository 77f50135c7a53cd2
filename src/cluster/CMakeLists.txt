# Evaluation across MPI ranks (docs/cluster.md): built only when CMake finds
# MPI; nothing below this module knows MPI.
if(NOT SOLSPACE_WITH_MPI OR NOT MPI_CXX_FOUND)
  return()
endif()
solspace_module(cluster
  SOURCES mpi.cpp
  DEPS solspace::core solspace::models solspace::problem
  PRIVATE_DEPS MPI::MPI_CXX)
