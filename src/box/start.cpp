#include "solspace/box/start.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "local_search.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace {
namespace {

// The space-filling sample's seed stream of its first round; each doubling
// takes the next.
constexpr std::uint64_t kSampleStream = 1;

Matrix one_row(const std::vector<double>& x) {
  Matrix m(1, static_cast<Eigen::Index>(x.size()));
  std::copy(x.begin(), x.end(), m.data());
  return m;
}

}  // namespace

StartResult find_start_design(const Problem& problem, Evaluator& evaluator, const Box& space,
                              const std::vector<double>& reference, const StartOptions& options,
                              DesignArchive& archive, std::size_t budget) {
  StartResult r;
  const std::size_t d = space.dims();
  std::size_t used = 0;
  auto take = [&](std::size_t i, std::string method, std::string detail) {
    const auto x = archive.design(i);
    r.design.assign(x.begin(), x.end());
    r.found = true;
    r.worst_margin = archive.worst_margin(i);
    r.method = std::move(method);
    r.detail = std::move(detail);
    r.evaluations = used;
    return r;
  };

  // 1. The reference design (moved into the space where variables are fixed).
  std::vector<double> ref = reference;
  for (std::size_t i = 0; i < d; ++i) ref[i] = std::clamp(ref[i], space.lower(i), space.upper(i));
  if (budget == 0) return r;
  const EvaluationBatch ref_result = evaluator.evaluate(one_row(ref));
  const ClassifiedBatch ref_class = classify(problem, ref_result);
  const std::size_t ref_index = archive.add(one_row(ref), ref_result, ref_class);
  ++used;
  if (ref_class.good(0)) {
    r.reference_good = true;
    return take(ref_index, "reference", "the reference design is good");
  }
  r.reference_violations = ref_result.ok(0) ? ref_class.violated_names(problem, 0) : "evaluation failed: " + ref_result.errors[0];

  // 2. A space-filling sample: its best good design. Where good designs are
  // rare (a few per cent of the space, as in the rammer), the first sample
  // may hold none; it then doubles, up to half the start's budget (an eighth
  // of the box's: the optimiser gives the start a quarter), before the
  // local searches: a sampled good design with the largest margin is a better
  // start than a local search's design, which may end barely inside.
  const std::size_t n0 = std::min(options.samples ? options.samples : std::max<std::size_t>(32, 8 * (d + 1)), budget - used);
  const std::size_t sample_cap = std::max(n0, budget / 2);
  const std::size_t first = archive.size();
  std::size_t n = 0, best = ref_index;
  for (std::size_t round = 0, batch = n0; batch > 0; ++round) {
    const std::size_t from = evaluate_into(problem, evaluator, sample_box(SamplingMethod::sobol, space, batch, derive_seed(options.seed, kSampleStream + round)), archive);
    used += batch;
    n += batch;
    for (std::size_t i = from; i < archive.size(); ++i)
      if (archive.worst_margin(i) > archive.worst_margin(best)) best = i;
    if (archive.good(best)) break;
    batch = std::min({n, sample_cap > n ? sample_cap - n : 0, budget - used});
  }
  if (archive.good(best))
    return take(best, "space-filling sample", fmt::format("the best of {} Sobol designs in the design space", n));

  // 3. Local maximisations of the worst margin from the most promising designs.
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < d; ++i)
    if (space.width(i) > 0.0) free.push_back(i);
  std::vector<std::size_t> order{ref_index};
  for (std::size_t i = first; i < archive.size(); ++i) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return archive.worst_margin(a) > archive.worst_margin(b); });
  const std::size_t per_search = options.local_evaluations ? options.local_evaluations : 30 * (d + 1);
  std::size_t searches = 0;
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::size_t best_good = none;
  for (std::size_t k = 0; k < order.size() && searches < options.local_starts && used < budget && !free.empty(); ++k) {
    ++searches;
    const auto x0 = archive.design(order[k]);
    std::vector<double> z0(free.size());
    for (std::size_t j = 0; j < free.size(); ++j) z0[j] = (x0[free[j]] - space.lower(free[j])) / space.width(free[j]);
    detail::LocalProblem lp;
    lp.dims = free.size();
    lp.objective = [&](const std::vector<double>& z, bool& stop) {
      std::vector<double> x = space.lower();
      for (std::size_t j = 0; j < free.size(); ++j) x[free[j]] = space.lower(free[j]) + z[j] * space.width(free[j]);
      const std::size_t i = evaluate_into(problem, evaluator, one_row(x), archive);
      ++used;
      if (archive.good(i) && (best_good == none || archive.worst_margin(i) > archive.worst_margin(best_good))) best_good = i;
      if (used >= budget) stop = true;
      const double m = archive.worst_margin(i);
      return std::isfinite(m) ? -m : 1e6;  // a failed design: a large, finite penalty
    };
    detail::minimise_in_unit_cube(lp, z0, options.local_optimizer, std::min(per_search, budget - used), 1e-6, 0.05);
    if (best_good != none)
      return take(best_good, "local search",
                  fmt::format("local maximisation of the worst normalised margin ({}) from the {} best of {} designs",
                              to_string(options.local_optimizer), searches, n + 1));
  }
  r.evaluations = used;
  r.method = "none";
  r.detail = fmt::format("no good design among {} evaluations (reference, {} Sobol designs, {} local searches)", used, n, searches);
  const auto x = archive.design(best);
  r.design.assign(x.begin(), x.end());
  r.worst_margin = archive.worst_margin(best);
  return r;
}

}  // namespace solspace
