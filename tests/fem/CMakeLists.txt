solspace_test(fem_tests
  SOURCES element_test.cpp static_problem_test.cpp closed_form_test.cpp gmsh_session_test.cpp
  DEPS solspace::fem solspace_gmsh)
