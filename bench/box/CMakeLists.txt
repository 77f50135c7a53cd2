# The optimiser's own cost per iteration (no model), and the quality of the
# boxes on the analytic benchmarks (edge ratio, verified purity, evaluations).
solspace_bench(box_overhead_bench SOURCES overhead_bench.cpp DEPS solspace::box solspace::sampling)
solspace_bench(box_quality_bench SOURCES quality_bench.cpp DEPS solspace::box solspace::frugal solspace::problem)
target_include_directories(box_quality_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/box)
