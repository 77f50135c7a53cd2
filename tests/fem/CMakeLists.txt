solspace_test(test_fem
  SOURCES test_element.cpp test_static_problem.cpp test_closed_form.cpp test_gmsh_session.cpp
  DEPS solspace::fem solspace_gmsh)
