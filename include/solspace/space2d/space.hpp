#pragma once
// A two-dimensional solution space: intervals for the ungrouped variables and,
// for each pair of variables that one component team owns together, a
// polygon (Erschen et al. 2018; Daub et al. 2020). The space is the product of
// the polygons and the intervals. docs/solution-spaces-2d.md explains it.
//
// Problem file:
//   [space]
//   max_vertices = 16            # per polygon
//   convex = true                # false: simple non-convex polygons
//   [[space.group]]
//   variables = ["x1", "x2"]
//
// Space file: a box file whose "variables" hold the intervals (for grouped
// variables the polygon's bounding range, so that box readers still read a
// box that contains the space), plus
//   "groups": [{"variables": ["x1", "x2"], "vertices": [[x1, x2], ...], "area": a}]
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solspace/core/box.hpp"
#include "solspace/core/json.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/sampling/sampling.hpp"
#include "solspace/space2d/polygon.hpp"

namespace solspace {

struct PolygonGroup {
  std::size_t x = 0;  // variable indices of the pair
  std::size_t y = 0;
  Polygon polygon;    // in the variables' units, counter-clockwise
};

struct ProductSpace {
  Box box;  // every variable's interval; a grouped variable's is its polygon's bounding range
  std::vector<PolygonGroup> groups;

  std::size_t dims() const { return box.dims(); }
  bool contains(std::span<const double> x) const;
  // The space's volume over the design space's, of the variables not fixed
  // (whose design-space range is wider than their interval's zero width).
  double volume_fraction(const Box& design_space) const;
  // n designs uniform in the space, one per row (points of `method` in the
  // unit cube, each pair's two coordinates mapped into its polygon).
  Matrix sample(SamplingMethod method, std::size_t n, std::uint64_t seed) const;
  // The bounding ranges of the polygons written into `box`.
  void update_bounds();
};

// A box as a product space with rectangles for the pairs.
ProductSpace space_from_box(const Box& box, const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

struct SpaceGroupSettings {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t max_vertices = 16;
  bool convex = true;  // false: the polygons may be simple non-convex ones
};

// The problem file's [space] section; empty pairs when it has none. Errors
// name the file, line and field: an unknown variable, a variable in two
// groups, a group of other than two variables, max_vertices below 3, a
// convex that is not true or false.
SpaceGroupSettings read_space_groups(const Problem& problem);

nlohmann::ordered_json groups_json(const Problem& problem, const ProductSpace& space);
// A box or space file; groups empty when it has none. Errors name the file and field.
ProductSpace read_space_file(const Problem& problem, const std::string& path);

// A space file's "groups", checked but not yet matched to a problem: two
// variable names and a convex polygon (counter-clockwise) with an area; a
// simple (non-self-intersecting) one when the file says "convex": false.
// InputError naming `path` and groups[k].variables / .vertices otherwise.
struct SpaceFileGroup {
  std::string x, y;
  Polygon polygon;
};
std::vector<SpaceFileGroup> read_space_file_groups(const Json& file, const std::string& path);

}  // namespace solspace
