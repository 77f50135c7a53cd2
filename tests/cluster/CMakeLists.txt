# The CLI under mpirun (docs/cluster.md): only in a build with MPI.
if(NOT TARGET solspace::cluster)
  return()
endif()
# OpenMPI's own allocations look like leaks to LeakSanitizer: not checked
# in these tests (the other sanitizer checks stay on).
solspace_test(cluster_cli_tests
  SOURCES cluster_cli_test.cpp
  DEPS solspace::core solspace_test_support fmt::fmt nlohmann_json::nlohmann_json
  LABELS mpi
  TIMEOUT 300
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
target_compile_definitions(cluster_cli_tests PRIVATE SOLSPACE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
