#include "late.hpp"

#include <fmt/format.h>

#include "common.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"

namespace solspace::cli {

void add_late_options(CLI::App& sub, LateCliOptions& o) {
  sub.add_option("--late", o.late, "decide this variable late: each early design needs some good value of it (compensation space)");
  sub.add_flag("--plain", o.plain, "ignore the problem file's late variable: every variable gets an interval");
  sub.add_option("--late-grid", o.search.grid, "late search: values evaluated evenly over the late range")
      ->default_str(fmt::format("{}", o.search.grid))
      ->each([&o](const std::string&) { o.grid_given = true; });
  sub.add_option("--late-stop", o.stop_name,
                 "late search: first-good (stop the grid at the first good value) or best (the whole grid, its best value)")
      ->default_str(std::string(to_string(o.search.stop)))
      ->each([&o](const std::string&) { o.stop_given = true; });
  sub.add_option("--late-tolerance", o.search.tolerance,
                 "late search: refinement around the best grid value, as a share of the late range")
      ->default_str(fmt::format("{}", o.search.tolerance))
      ->each([&o](const std::string&) { o.tolerance_given = true; });
}

void late_from_box_file(const std::string& path, const Problem& problem, LateCliOptions& o) {
  const Json j = read_json_file(path);
  if (!j.is_object() || !j.contains("late")) {
    // No compensation record: the box is an early box when it leaves the
    // late variable out, and a plain box when it gives it an interval.
    const auto has = [&](const std::string& name) {
      return j.is_object() && j.contains("variables") && j["variables"].is_object() && j["variables"].contains(name);
    };
    const std::optional<std::size_t> file_late = late_variable(problem);
    const std::string name = !o.late.empty() ? o.late : file_late && !o.plain ? problem.variables[*file_late].name : "";
    if (!name.empty() && has(name)) {
      if (!o.late.empty())
        throw InputError(fmt::format("{}: variables.{}: the box gives the late variable an interval: it is a plain box; "
                                     "drop --late", path, name));
      o.plain = true;
    }
    return;
  }
  const Json& late = j["late"];
  if (!late.is_object() || !late.contains("variable") || !late["variable"].is_string())
    throw InputError(fmt::format("{}: late.variable: expected the late variable's name", path));
  const std::string name = late["variable"].get<std::string>();
  if (o.plain)
    throw InputError(fmt::format("{}: late.variable: the box is a compensation box for '{}' (its late values are a rule, "
                                 "not an interval); --plain cannot verify it", path, name));
  if (!o.late.empty() && o.late != name)
    throw InputError(fmt::format("{}: late.variable: the box was computed with '{}' late, not '{}'", path, name, o.late));
  o.late = name;
  if (!o.grid_given && late.contains("grid")) {
    if (!late["grid"].is_number_unsigned()) throw InputError(fmt::format("{}: late.grid: expected a count", path));
    o.search.grid = late["grid"].get<std::size_t>();
  }
  if (!o.stop_given && late.contains("stop")) {
    if (!late["stop"].is_string()) throw InputError(fmt::format("{}: late.stop: expected \"first-good\" or \"best\"", path));
    if (const auto e = parse_late_stop(late["stop"].get<std::string>(), o.search.stop))
      throw InputError(fmt::format("{}: late.stop: {}", path, e->message));
  }
  if (!o.tolerance_given && late.contains("tolerance")) {
    if (!late["tolerance"].is_number()) throw InputError(fmt::format("{}: late.tolerance: expected a number", path));
    o.search.tolerance = late["tolerance"].get<double>();
  }
}

std::optional<std::size_t> resolve_late(Problem& problem, LateCliOptions& o) {
  if (o.plain && !o.late.empty()) throw InputError("--plain and --late exclude each other");
  if (o.stop_given)
    if (const auto e = parse_late_stop(o.stop_name, o.search.stop)) throw InputError("--late-stop: " + e->message);
  if (const auto e = o.search.Validate()) throw InputError(flag_for_key(e->key, {}) + ": " + e->message);
  if (o.plain) {
    for (auto& v : problem.variables) v.late = false;
    return std::nullopt;
  }
  if (!o.late.empty()) problem = with_late_variable(problem, o.late, "--late");
  return late_variable(problem);
}

std::string intervals_text(const std::vector<Interval>& intervals, const std::string& unit) {
  if (intervals.empty()) return "none found";
  std::string s;
  for (const auto& i : intervals) s += fmt::format("{}[{}, {}]", s.empty() ? "" : " and ", fmt_num(i.lower, 6), fmt_num(i.upper, 6));
  return unit.empty() ? s : s + " " + unit;
}

}  // namespace solspace::cli
