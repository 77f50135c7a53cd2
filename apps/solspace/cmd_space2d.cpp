// solspace space2d PROBLEM.toml [--start-box BOX.json] [--mode certified|probabilistic] [--seed S]
//                  [--budget EVALS] [--max-vertices N] [--non-convex] -o SPACE.json
// Polygons for the problem's [[space.group]] pairs, intervals for the rest.
#include <cmath>

#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/compensation/compensation.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"
#include "solspace/frugal/frugal_box.hpp"
#include "solspace/space2d/cascade.hpp"
#include "solspace/space2d/optimizer.hpp"
#include "solspace/core/files.hpp"

namespace solspace::cli {
namespace {

struct Space2dCliOptions {
  std::string problem;
  std::string start_box;
  std::string mode = "certified";
  Space2dOptions space;
  std::size_t box_budget = 0;
  std::size_t max_vertices = 0;
  bool non_convex = false;
  unsigned threads = 0;
  std::string output;
};

int run_space2d(const Space2dCliOptions& o) {
  const LoadedProblem lp = load(o.problem);
  const Problem& p = lp.problem;
  SpaceGroupSettings groups = read_space_groups(p);
  if (groups.pairs.empty()) throw InputError(p.origin() + ": no [[space.group]]: list the pairs of variables that form polygons");
  if (o.max_vertices) groups.max_vertices = o.max_vertices;
  Space2dOptions so = o.space;
  so.max_vertices = groups.max_vertices;
  so.convex = groups.convex && !o.non_convex;
  if (auto e = parse_box_mode(o.mode, so.box.mode)) throw InputError("--mode: " + e->message);
  // Refused before any evaluation, not after the start box's.
  if (so.box.mode == BoxMode::frugal) throw InputError("--mode: 2-D solution spaces have no frugal mode; use certified or probabilistic");
  if (auto e = so.box.Validate(p)) throw InputError(flag_for_key(e->key, {}) + ": " + e->message);
  if (const auto late = late_variable(p))
    fmt::print(stderr, "note: {} is marked late; the 2-D space gives it an interval (`solspace box` computes its compensation space)\n",
               p.variables[*late].name);
  Evaluator ev(lp.model, command_evaluator_options(lp, o.threads, ""));
  Box start;
  if (!o.start_box.empty()) {
    start = read_space_file(p, o.start_box).box;
  } else {
    BoxOptions bo = so.box;
    bo.max_evaluations = o.box_budget;
    const BoxResult br = compute_box(p, ev, bo);
    fmt::print("start box: {}\n", br.BriefReport());
    if (!br.start.found)
      throw RuntimeError("no good start design: the 2-D space grows from a good box; give one with --start-box");
    start = br.box;
  }
  const Space2dResult r = optimize_space2d(p, ev, groups, so, start);
  write_json_file(o.output, space2d_json(p, r, so));
  fmt::print("2-D solution space: volume fraction {:.6g} (start box {:.6g}, ratio {:.4f}), {} evaluations, {:.3g} s\n",
             r.volume_fraction, r.start_volume_fraction, r.volume_fraction / r.start_volume_fraction, r.evaluations, r.seconds);
  for (const auto& g : r.space.groups)
    fmt::print("  polygon ({}, {}): {} vertices{}\n", p.variables[g.x].name, p.variables[g.y].name, g.polygon.size(),
               is_convex(g.polygon) ? "" : ", not convex");
  fmt::print("purity: {} good of {} fresh samples, P(a >= {:g}) = {:.4f}\n", r.purity.good, r.purity.samples, r.purity.target,
             r.purity.probability);
  if (r.worst_case.found())
    fmt::print("worst case: margin {:.4g}{}\n", r.worst_case.worst_margin, r.worst_case.searched ? " (search)" : "");
  if (!r.converged || (certifies(r.mode) && !r.certified)) fmt::print("WARNING: {}\n", r.message);
  fmt::print("wrote {}\n", o.output);
  return 0;
}

SOLSPACE_COMMAND({"space2d", "Compute a 2-D solution space: polygons for the [[space.group]] pairs, intervals for the rest", 45,
                  [](CLI::App& sub) {
  auto o = std::make_shared<Space2dCliOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML) with [[space.group]] pairs")->required();
  sub.add_option("--start-box", o->start_box, "start from this box (a box JSON file) instead of computing one");
  sub.add_option("--mode", o->mode, "certified (a worst-case search finds no bad design) or probabilistic")->default_str(o->mode);
  sub.add_option("--seed", o->space.box.seed, "random seed")->default_str("1");
  add_count_option(sub, "--budget", o->space.box.max_evaluations, "evaluations of the 2-D phase (default: 3000 + 1000 x variables)", 1);
  add_margin_reserve_option(sub, o->space.box.margin_reserve);
  add_max_corners_option(sub, o->space.box.worst_case.max_corners);
  add_count_option(sub, "--box-budget", o->box_budget, "evaluations of the start box (default: the box optimiser's)", 1);
  add_count_option(sub, "--samples-per-iteration", o->space.box.samples_per_iteration,
                   "designs sampled per iteration (default: max(100, 10 x variables))", 1);
  add_count_option(sub, "--max-vertices", o->max_vertices, "vertices per polygon (default: [space] max_vertices, 16)", 3);
  sub.add_flag("--non-convex", o->non_convex, "simple non-convex polygons (overrides [space] convex)");
  sub.add_flag("--refine-only", [o](std::int64_t) { o->space.explore = false; },
               "no exploration: certify the start box as a space and refine it (for expensive models)");
  add_threads_option(sub, o->threads);
  sub.add_option("-o,--output", o->output, "space JSON file to write")->required();
  sub.footer("Example: solspace space2d examples/ball-3d-disc/problem.toml -o out/ball-space.json\n"
             "`solspace verify PROBLEM --box SPACE.json` checks it. See docs/solution-spaces-2d.md.");
  return [o] { return run_space2d(*o); };
}});


struct Cascade2dCliOptions {
  std::string space;
  std::string component;
  std::size_t n = 4000;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  std::string output;
};

int run_cascade2d(const Cascade2dCliOptions& o) {
  const LoadedProblem lp = load(o.component);
  Evaluator ev(lp.model, command_evaluator_options(lp, o.threads, ""));
  const PolygonCascade c = cascade_polygon(read_json_file(o.space), o.space, lp, ev, o.n, SamplingMethod::sobol, o.seed);
  const Problem& p = lp.problem;
  fmt::print("polygon ({}, {}) of {} ({} vertices) through component '{}' ({} -> {}, {} -> {})\n", c.variables[0], c.variables[1],
             o.space, c.polygon.size(), p.name, c.qois[0], c.variables[0], c.qois[1], c.variables[1]);
  fmt::print("admissible: {} of {} component designs ({:.4g} % of its design space); failed evaluations: {}\n", c.admissible_count,
             c.designs.rows(), 100.0 * c.share(), c.failed);
  if (c.admissible_count) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t j = 0; j < p.dims(); ++j) {
      double lo = INFINITY, hi = -INFINITY;
      for (Eigen::Index i = 0; i < c.designs.rows(); ++i)
        if (c.admissible[static_cast<std::size_t>(i)]) lo = std::min(lo, c.designs(i, static_cast<Eigen::Index>(j))), hi = std::max(hi, c.designs(i, static_cast<Eigen::Index>(j)));
      rows.push_back({p.variables[j].name, p.variables[j].unit, fmt_num(lo, 5), fmt_num(hi, 5)});
    }
    fmt::print("range of the admissible designs (their region is not a box; see the CSV):\n{}",
               text_table({"variable", "unit", "lowest", "highest"}, rows));
  }
  if (!o.output.empty()) {
    write_file_atomically(o.output, polygon_cascade_csv(p, c));
    fmt::print("wrote {}\n", o.output);
  }
  return 0;
}

SOLSPACE_COMMAND({"cascade2d", "Map a 2-D space's polygon through a component model: which component designs land in it", 61,
                  [](CLI::App& sub) {
  auto o = std::make_shared<Cascade2dCliOptions>();
  sub.add_option("SPACE", o->space, "space file of the system (from solspace space2d)")->required();
  sub.add_option("COMPONENT", o->component, "component problem with a [cascade] mapping two QoIs to a polygon's pair")->required();
  add_count_option(sub, "-n", o->n, "component designs to sample (Sobol')", 1)->default_str("4000");
  sub.add_option("--seed", o->seed, "random seed")->default_str("1");
  add_threads_option(sub, o->threads);
  sub.add_option("-o,--output", o->output, "CSV of the sampled designs with an admissible column");
  sub.footer("Example: solspace cascade2d out/rammer-space.json examples/rammer/top-module.toml -o out/tank.csv");
  return [o] { return run_cascade2d(*o); };
}});

}  // namespace
}  // namespace solspace::cli
