# Programs that use solspace as a library, one folder each, in the manner of
# deal.II's tutorial steps. Each is run by ctest (tests/examples).
add_executable(step-1 step-1/step-1.cpp)
target_link_libraries(step-1 PRIVATE solspace::box solspace::sampling solspace_flags)
set_target_properties(step-1 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/examples)
