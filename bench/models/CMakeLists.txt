solspace_bench(models_bench
  SOURCES expression_bench.cpp
  DEPS solspace::models solspace::problem solspace::sampling)
