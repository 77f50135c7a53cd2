solspace_test(rubber_mount_tests
  SOURCES geometry_test.cpp stiffness_test.cpp model_test.cpp
  DEPS solspace::rubber_mount solspace::problem solspace::models solspace_test_support)
