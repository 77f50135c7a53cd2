solspace_bench(bench_vibration
  SOURCES bench_wh.cpp
  DEPS solspace::vibration)
