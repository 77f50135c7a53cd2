# Solution boxes: the optimiser (start, explore, consolidate, certify, refine),
# the worst-case search, verification, and the box file.
solspace_module(box
  SOURCES options.cpp purity.cpp growth.cpp trim.cpp archive.cpp local_search.cpp worst_case.cpp start.cpp
          optimizer.cpp run_base.cpp rebalance.cpp summary.cpp retained.cpp verify.cpp outputs.cpp options_file.cpp
  DEPS solspace::core solspace::models solspace::sampling nlohmann_json::nlohmann_json
  PRIVATE_DEPS NLopt::nlopt Boost::headers)
