solspace_bench(surrogate_bench SOURCES surrogate_bench.cpp DEPS solspace::surrogate)
