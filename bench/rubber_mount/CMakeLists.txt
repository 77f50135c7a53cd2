solspace_bench(rubber_mount_bench
  SOURCES rubber_mount_bench.cpp
  DEPS solspace::rubber_mount solspace::problem solspace::models)

# Not a benchmark: the studies behind docs/rubber-mount.md (mesh convergence,
# sensitivities, calibration of the reference) and its drawings.
add_executable(rubber_mount_study rubber_mount_study.cpp)
set_target_properties(rubber_mount_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
target_link_libraries(rubber_mount_study PRIVATE solspace::rubber_mount solspace_flags fmt::fmt)
