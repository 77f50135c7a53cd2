#include <cmath>

#include <fmt/format.h>

#include "solspace/box/optimizer.hpp"

namespace solspace {
namespace {

std::string purity_text(const PurityStatement& p) {
  if (p.samples == 0) return "no purity sample";
  std::string s = fmt::format("{} of {} fresh samples good; P(a >= {:g}) = {:.4f}; a >= {:.4f} at {:g} % confidence", p.good,
                              p.samples, p.target, p.probability, p.lower_bound, 100.0 * p.confidence);
  if (p.boxes_tested > 0)
    s += fmt::format(" (box {} tested in turn: P >= {:.5f} required)", p.boxes_tested, p.required);
  return s;
}

std::string worst_text(const BoxResult& s) {
  const WorstCaseResult& w = s.worst_case;
  if (!w.found()) return "none examined";
  std::string req = w.requirement < s.requirement_ids.size() ? s.requirement_ids[w.requirement] : std::string();
  std::string head;
  if (w.failed) head = "an evaluation FAILED: " + w.error;
  else head = fmt::format("worst margin {:+.4g}{}", w.worst_margin, req.empty() ? "" : " (" + req + ")");
  if (!w.searched) return head + (w.violates ? ", a bad design in the purity sample" : ", from the purity sample (no search)");
  return fmt::format("{}; {} by the worst-case search ({} evaluations, {} seeds, {} corners{}, {} local searches)", head,
                     w.violates ? "VIOLATION found" : "no violation found", w.evaluations, w.seeds, w.corners,
                     w.all_corners ? " (all)" : "", w.local_searches);
}

}  // namespace

std::string BoxResult::BriefReport() const {
  std::string status;
  if (certifies(mode)) status = certified ? "certified" : "NOT certified";
  else status = converged ? "purity statement holds" : "purity statement NOT met";
  return fmt::format("solspace box ({}): {}; volume fraction {:.4g}; {} evaluations in {:.3g} s; {}", to_string(mode),
                     status, volume_fraction, evaluations, seconds, purity_text(purity));
}

std::string BoxResult::FullReport() const {
  std::string out = fmt::format("Solution box: {}\n", problem);
  out += fmt::format("  mode                   {}\n", to_string(mode));
  out += fmt::format("  start                  {} ({})\n", start.method, start.detail);
  out += fmt::format("  {:<12} {:>10} {:>12} {:>10}\n", "phase", "iterations", frugal ? "true evals" : "evaluations", "seconds");
  auto row = [&](const char* name, const Phase& p) {
    if (p.iterations == 0 && p.evaluations == 0) return;
    out += fmt::format("  {:<12} {:>10} {:>12} {:>10.3f}\n", name, p.iterations, p.evaluations, p.seconds);
  };
  row("start", phases.start);
  row("explore", phases.explore);
  row("consolidate", phases.consolidate);
  row("certify", phases.certify);
  row("refine", phases.refine);
  row("statement", phases.statement);
  out += fmt::format("  {:<12} {:>10} {:>12} {:>10.3f}   (budget {}, {} samples per iteration)\n", "total", "", evaluations,
                     seconds, budget, samples_per_iteration);
  out += fmt::format("  trims                  {} against bad samples, {} against violations; {} worst-case searches; "
                     "{} overshoots undone\n",
                     sample_trims, violation_trims, searches, rollbacks);
  double log_edge = 0.0;
  std::size_t free = 0;
  for (std::size_t i = 0; i < box.dims(); ++i)
    if (box.width(i) > 0.0 && design_space.width(i) > 0.0) {
      log_edge += std::log(box.width(i) / design_space.width(i));
      ++free;
    }
  out += fmt::format("  volume fraction        {:.6g} (geometric-mean edge {:.4g} of the design space)\n", volume_fraction,
                     free ? std::exp(log_edge / static_cast<double>(free)) : 0.0);
  out += fmt::format("  purity                 {}\n", purity_text(purity));
  out += fmt::format("  worst case             {}\n", worst_text(*this));
  if (frugal)
    out += fmt::format("  frugal                 {} rounds; true evaluations: {} first sample, {} chosen by the GPs; "
                       "{} GP predictions ({} training points) in {:.3g} s; the rounds ended at {}\n",
                       frugal->rounds, frugal->initial, frugal->acquisitions, frugal->surrogate_evaluations, frugal->gp_points,
                       frugal->surrogate_seconds, frugal->stopped);
  if (certifies(mode))
    out += fmt::format("  status                 {}\n", certified ? (converged ? "certified, converged" : "certified; " + message)
                                                                  : "NOT certified: " + message);
  else
    out += fmt::format("  status                 {}\n", converged ? "converged" : "NOT converged: " + message);
  return out;
}

}  // namespace solspace
