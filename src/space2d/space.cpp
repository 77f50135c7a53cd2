#include "solspace/space2d/space.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/problem/load.hpp"

namespace solspace {

bool ProductSpace::contains(std::span<const double> x) const {
  if (!box.contains(x)) return false;
  for (const auto& g : groups)
    if (!polygon_contains(g.polygon, {x[g.x], x[g.y]})) return false;
  return true;
}

double ProductSpace::volume_fraction(const Box& design_space) const {
  std::vector<bool> grouped(dims(), false);
  double f = 1.0;
  for (const auto& g : groups) {
    grouped[g.x] = grouped[g.y] = true;
    f *= polygon_area(g.polygon) / (design_space.width(g.x) * design_space.width(g.y));
  }
  for (std::size_t i = 0; i < dims(); ++i)
    if (!grouped[i] && design_space.width(i) > 0 && box.width(i) > 0) f *= box.width(i) / design_space.width(i);
  return f;
}

Matrix ProductSpace::sample(SamplingMethod method, std::size_t n, std::uint64_t seed) const {
  Matrix x = sample_unit(method, dims(), n, seed);
  std::vector<bool> grouped(dims(), false);
  std::vector<PolygonSampler> samplers;
  for (const auto& g : groups) {
    grouped[g.x] = grouped[g.y] = true;
    samplers.emplace_back(g.polygon);
  }
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (std::size_t k = 0; k < groups.size(); ++k) {
      const Point2 p = samplers[k].map(x(r, static_cast<Eigen::Index>(groups[k].x)), x(r, static_cast<Eigen::Index>(groups[k].y)));
      x(r, static_cast<Eigen::Index>(groups[k].x)) = p.x;
      x(r, static_cast<Eigen::Index>(groups[k].y)) = p.y;
    }
    for (std::size_t i = 0; i < dims(); ++i)
      if (!grouped[i]) x(r, static_cast<Eigen::Index>(i)) = box.lower(i) + x(r, static_cast<Eigen::Index>(i)) * box.width(i);
  }
  return x;
}

void ProductSpace::update_bounds() {
  for (const auto& g : groups) {
    if (g.polygon.empty()) continue;
    double x0 = g.polygon[0].x, x1 = x0, y0 = g.polygon[0].y, y1 = y0;
    for (const Point2& v : g.polygon) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    box.set(g.x, x0, x1);
    box.set(g.y, y0, y1);
  }
}

ProductSpace space_from_box(const Box& box, const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  ProductSpace s{box, {}};
  for (const auto& [a, b] : pairs)
    s.groups.push_back({a, b, rectangle(box.lower(a), box.upper(a), box.lower(b), box.upper(b))});
  return s;
}

SpaceGroupSettings read_space_groups(const Problem& problem) {
  SpaceGroupSettings s;
  if (!problem.document) return s;
  const toml::node* n = problem.document->root.get("space");
  if (!n) return s;
  const std::string& file = problem.document->file;
  if (!n->is_table()) throw InputError(toml_where(file, *n) + ": `space` must be a table: write [space] and [[space.group]]");
  TomlReader r(*n->as_table(), file, "[space]");
  r.reject_unknown_keys({"max_vertices", "convex", "group"});
  s.max_vertices = r.count("max_vertices", s.max_vertices, 3, 1000);
  s.convex = r.boolean_or("convex", s.convex);
  const toml::array* groups = r.optional_array("group");
  if (!groups) r.fail("group", "expected [[space.group]] tables with variables = [\"x\", \"z\"]");
  std::vector<std::string> owner(problem.dims());
  for (std::size_t k = 0; k < groups->size(); ++k) {
    const toml::node& g = *groups->get(k);
    if (!g.is_table()) throw InputError(toml_where(file, g) + ": [[space.group]] must be a table");
    TomlReader gr(*g.as_table(), file, fmt::format("[[space.group]] {}", k + 1));
    gr.reject_unknown_keys({"variables"});
    const std::vector<std::string> names = gr.string_list("variables");
    if (names.size() != 2)
      gr.fail("variables", fmt::format("a group pairs exactly two variables, not {}", names.size()));
    std::size_t idx[2];
    for (int j = 0; j < 2; ++j) {
      const auto vi = problem.variable_index(names[static_cast<std::size_t>(j)]);
      if (!vi) gr.fail("variables", fmt::format("unknown variable '{}'", names[static_cast<std::size_t>(j)]));
      if (!owner[*vi].empty())
        gr.fail("variables", fmt::format("variable '{}' is already in group {}", names[static_cast<std::size_t>(j)], owner[*vi]));
      owner[*vi] = std::to_string(k + 1);
      idx[j] = *vi;
    }
    const Box space = problem.design_space();
    if (!(space.width(idx[0]) > 0) || !(space.width(idx[1]) > 0))
      gr.fail("variables", "both variables of a group need a design-space range of positive width");
    s.pairs.emplace_back(idx[0], idx[1]);
  }
  return s;
}

nlohmann::ordered_json groups_json(const Problem& problem, const ProductSpace& space) {
  Json groups = Json::array();
  for (const auto& g : space.groups) {
    Json vertices = Json::array();
    for (const Point2& v : g.polygon) vertices.push_back(Json::array({v.x, v.y}));
    groups.push_back(Json{{"variables", {problem.variables[g.x].name, problem.variables[g.y].name}},
                          {"vertices", vertices},
                          {"area", polygon_area(g.polygon)}});
  }
  return groups;
}

std::vector<SpaceFileGroup> read_space_file_groups(const Json& j, const std::string& path) {
  std::vector<SpaceFileGroup> out;
  if (!j.is_object() || !j.contains("groups")) return out;
  if (!j["groups"].is_array()) throw InputError(fmt::format("{}: groups: expected an array of {{\"variables\", \"vertices\"}}", path));
  if (j.contains("convex") && !j["convex"].is_boolean()) throw InputError(fmt::format("{}: convex: expected true or false", path));
  const bool convex = j.value("convex", true);
  for (std::size_t k = 0; k < j["groups"].size(); ++k) {
    const Json& g = j["groups"][k];
    const std::string where = fmt::format("{}: groups[{}]", path, k);
    if (!g.is_object() || !g.contains("variables") || !g["variables"].is_array() || g["variables"].size() != 2 ||
        !g["variables"][0].is_string() || !g["variables"][1].is_string())
      throw InputError(where + ".variables: expected two variable names");
    SpaceFileGroup sg{g["variables"][0].get<std::string>(), g["variables"][1].get<std::string>(), {}};
    if (!g.contains("vertices") || !g["vertices"].is_array() || g["vertices"].size() < 3)
      throw InputError(where + ".vertices: expected at least three [x, y] vertices");
    for (const Json& v : g["vertices"]) {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() || !std::isfinite(v[0].get<double>()) ||
          !std::isfinite(v[1].get<double>()))
        throw InputError(where + ".vertices: each vertex is [x, y], two finite numbers");
      sg.polygon.push_back({v[0].get<double>(), v[1].get<double>()});
    }
    if (signed_double_area(sg.polygon) < 0) std::reverse(sg.polygon.begin(), sg.polygon.end());
    if (!(polygon_area(sg.polygon) > 0)) throw InputError(where + ".vertices: the polygon has no area");
    // Sampling, the worst-case search and verification take a convex polygon,
    // or a simple one when the space was computed with "convex": false.
    if (convex && !is_convex(sg.polygon))
      throw InputError(where + ".vertices: the polygon is not convex (or its edges cross); 2-D spaces are convex polygons unless the file says \"convex\": false");
    if (!convex && !is_simple(sg.polygon))
      throw InputError(where + ".vertices: the polygon is not simple: its edges cross or touch");
    out.push_back(std::move(sg));
  }
  return out;
}

ProductSpace read_space_file(const Problem& problem, const std::string& path) {
  ProductSpace s{read_box_file(problem, path), {}};
  const Json j = read_json_file(path);
  std::vector<bool> used(problem.dims(), false);
  std::size_t k = 0;
  for (SpaceFileGroup& g : read_space_file_groups(j, path)) {
    const std::string where = fmt::format("{}: groups[{}]", path, k++);
    PolygonGroup pg;
    std::size_t* idx[2] = {&pg.x, &pg.y};
    const std::string* names[2] = {&g.x, &g.y};
    for (std::size_t a = 0; a < 2; ++a) {
      const auto vi = problem.variable_index(*names[a]);
      if (!vi) throw InputError(fmt::format("{}.variables: unknown variable '{}'", where, *names[a]));
      if (used[*vi]) throw InputError(fmt::format("{}.variables: variable '{}' is in two groups", where, *names[a]));
      used[*vi] = true;
      *idx[a] = *vi;
    }
    const Variable &vx = problem.variables[pg.x], &vy = problem.variables[pg.y];
    const double tx = 1e-9 * (vx.upper - vx.lower), ty = 1e-9 * (vy.upper - vy.lower);
    for (std::size_t i = 0; i < g.polygon.size(); ++i) {
      const Point2 v = g.polygon[i];
      if (v.x < vx.lower - tx || v.x > vx.upper + tx || v.y < vy.lower - ty || v.y > vy.upper + ty)
        throw InputError(fmt::format("{}.vertices: vertex ({}, {}) lies outside the design space ({} in [{}, {}], {} in [{}, {}])",
                                     where, v.x, v.y, vx.name, vx.lower, vx.upper, vy.name, vy.lower, vy.upper));
    }
    pg.polygon = std::move(g.polygon);
    s.groups.push_back(std::move(pg));
  }
  s.update_bounds();
  return s;
}

}  // namespace solspace
