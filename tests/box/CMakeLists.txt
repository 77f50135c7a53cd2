solspace_test(box_tests
  SOURCES purity_test.cpp growth_test.cpp trim_test.cpp worst_case_test.cpp rebalance_test.cpp optimizer_test.cpp
          verify_test.cpp box_cli_test.cpp margin_reserve_test.cpp
  DEPS solspace::box solspace::problem solspace_test_support nlohmann_json::nlohmann_json Boost::headers)
