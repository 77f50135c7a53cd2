// Time per evaluation of the finite-element rubber mount: meshing (gmsh),
// solving (assembly, factorisation, three load cases), and both; and the
// throughput of the model through the Evaluator on 1 and 2 threads.
//   build/bench/rubber_mount_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/rubber_mount/stiffness.hpp"

using namespace solspace;
using namespace solspace::rubber_mount;

namespace {

MountMeshOptions mesh_options(const benchmark::State& state) {
  MountMeshOptions o;
  o.size = static_cast<double>(state.range(0)) / 10.0;  // argument in 0.1 mm
  return o;
}

void BM_Mesh(benchmark::State& state) {
  const auto o = mesh_options(state);
  std::size_t nodes = 0;
  for (auto _ : state) nodes = build_mount_mesh(MountGeometry::reference(), o).mesh.node_count();
  state.counters["nodes"] = static_cast<double>(nodes);
}

void BM_Solve(benchmark::State& state) {
  const auto mesh = build_mount_mesh(MountGeometry::reference(), mesh_options(state));
  MountStiffness s;
  for (auto _ : state) s = compute_stiffness(mesh, paper_rubber());
  state.counters["unknowns"] = static_cast<double>(s.solve.unknowns);
  state.counters["c_ry"] = s.c_ry;
}

void BM_Evaluation(benchmark::State& state) {
  const auto o = mesh_options(state);
  MountStiffness s;
  for (auto _ : state) s = compute_stiffness(MountGeometry::reference(), paper_rubber(), o);
  state.counters["unknowns"] = static_cast<double>(s.solve.unknowns);
}

// Eight designs of the example problem through the Evaluator: designs per
// second on 1 and 2 threads (meshing is serialised, solving runs in parallel).
void BM_EvaluatorThroughput(benchmark::State& state) {
  const auto lp = load_problem(std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/rubber-mount.toml");
  const auto ref = lp.problem.reference();
  Matrix x(8, static_cast<Eigen::Index>(ref.size()));
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      x(i, j) = ref[static_cast<std::size_t>(j)] * (1.0 + 0.002 * static_cast<double>(i));
  EvaluatorOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  Evaluator ev(lp.model, options);
  for (auto _ : state) benchmark::DoNotOptimize(ev.evaluate(x));
  state.counters["designs/s"] = benchmark::Counter(static_cast<double>(x.rows()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_Mesh)->Arg(30)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->Arg(30)->Arg(20)->Arg(15)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Evaluation)->Arg(30)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluatorThroughput)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
