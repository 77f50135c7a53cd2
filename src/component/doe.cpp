#include "solspace/component/doe.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

namespace solspace::component {

bool DoeOptions::IsValid(std::string* why) const {
  if (samples == 0) {
    if (why) *why = "samples must be at least 1";
    return false;
  }
  return true;
}

DoeResult run_doe(const Problem& p, Evaluator& ev, const DoeOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("DoeOptions: " + why);
  DoeResult r;
  r.designs = sample_box(o.method, p.design_space(), o.samples, o.seed);
  r.results = ev.evaluate(r.designs);
  r.classes = classify(p, r.results);
  for (std::size_t i = 0; i < r.classes.size(); ++i)
    if (r.classes.good(i)) r.admissible.push_back(i);
  std::stable_sort(r.admissible.begin(), r.admissible.end(),
                   [&](std::size_t a, std::size_t b) { return r.classes.worst_margin[a] > r.classes.worst_margin[b]; });
  return r;
}

Json DoeResult::to_json(const Problem& p, const DoeOptions& o) const {
  Json j;
  j["problem"] = p.name;
  j["samples"] = o.samples;
  j["method"] = std::string(to_string(o.method));
  j["seed"] = o.seed;
  j["good"] = admissible.size();
  j["failed"] = classes.count(DesignClass::failed);
  j["admissible"] = Json::array();
  for (auto i : admissible) {
    Json d = {{"sample", i}};
    d.update(evaluated_design_json(p, row_span(designs, static_cast<Eigen::Index>(i)), results, classes, i));
    d["worst_margin"] = classes.worst_margin[i];
    j["admissible"].push_back(std::move(d));
  }
  return j;
}

std::string DoeResult::admissible_table(const Problem& p, std::size_t max_rows) const {
  std::string s = fmt::format("{} of {} sampled designs meet every requirement ({} failed)\n", admissible.size(),
                              classes.size(), classes.count(DesignClass::failed));
  if (admissible.empty()) return s;
  s += fmt::format("  {:>7}", "sample");
  for (const auto& v : p.variables) s += fmt::format(" {:>9}", v.name);
  for (const auto& q : p.qois) s += fmt::format(" {:>9}", q.name);
  s += fmt::format(" {:>9}\n", "margin");
  for (std::size_t k = 0; k < admissible.size() && k < max_rows; ++k) {
    const auto i = admissible[k];
    const auto row = static_cast<Eigen::Index>(i);
    s += fmt::format("  {:>7}", i);
    for (std::size_t v = 0; v < p.dims(); ++v) s += fmt::format(" {:>9.4g}", designs(row, static_cast<Eigen::Index>(v)));
    for (std::size_t q = 0; q < p.qois.size(); ++q) s += fmt::format(" {:>9.4g}", results.values(row, static_cast<Eigen::Index>(q)));
    s += fmt::format(" {:>9.3g}\n", classes.worst_margin[i]);
  }
  if (admissible.size() > max_rows) s += fmt::format("  ... and {} more\n", admissible.size() - max_rows);
  return s;
}

}  // namespace solspace::component
