solspace_test(fem_tests
  SOURCES element_test.cpp static_problem_test.cpp closed_form_test.cpp gmsh_session_test.cpp
  DEPS solspace::fem solspace_gmsh_mesher)
# element_test checks the element matrices, a private part of fem (src/fem/element.hpp).
target_include_directories(fem_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/fem)
