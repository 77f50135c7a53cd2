#pragma once
// The design problem: variables, quantities of interest, requirements, named
// designs and boxes. A Problem is plain data, validated once when it is loaded
// (see solspace/problem/load.hpp); every algorithm takes it by const reference.
#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solspace/core/box.hpp"

namespace solspace {

struct Variable {
  std::string name;
  std::string unit;
  std::string description;
  double lower = 0.0;
  double upper = 0.0;
  double reference = 0.0;
  // Decided late (tuned on the prototype): a box then holds the early
  // variables only, each early design needing some good late value
  // (compensation/compensation.hpp). At most one variable per problem.
  bool late = false;
};

struct Qoi {
  std::string name;
  std::string unit;
  std::string description;
};

// One requirement on one QoI: min <= value <= max, either side optional.
// The normalised margin is positive when the requirement holds, zero on the
// limit, and measured in units of `scale`, so that requirements on different
// quantities can be compared (the worst margin drives start and worst-case
// searches).
struct Requirement {
  std::string id;        // label shown in reports, e.g. "R1"; defaults to the QoI name
  std::string qoi;       // QoI name
  std::size_t qoi_index = 0;
  std::optional<double> min;
  std::optional<double> max;
  double scale = 1.0;    // > 0, in the QoI's unit
  std::string group;     // requirement group for reports (e.g. "dynamic"); defaults to id

  // NaN values (failed evaluations) give -infinity: never fulfilled.
  double margin(double value) const;
  bool holds(double value) const { return margin(value) >= 0.0; }
  // "a_hv <= 8", "0.2 <= x <= 0.3"
  std::string describe() const;
};

struct NamedDesign {
  std::string name;
  std::vector<double> values;  // in variable order
};

struct NamedBox {
  std::string name;
  std::string description;
  Box box;
};

// Opaque handle to the parsed TOML document, so that modules that read their
// own sections (models, workflow) keep the file's line numbers for messages.
struct ProblemDocument;

struct Problem {
  std::string name;
  std::string description;
  std::filesystem::path source;  // the file it was read from ("" when built in code)
  std::vector<std::pair<std::string, double>> constants;
  std::vector<Variable> variables;
  std::vector<Qoi> qois;
  std::vector<Requirement> requirements;
  std::vector<NamedDesign> designs;
  std::vector<NamedBox> boxes;
  std::shared_ptr<const ProblemDocument> document;

  std::size_t dims() const { return variables.size(); }
  Box design_space() const;
  std::vector<double> reference() const;

  // Index lookups; std::nullopt when absent.
  std::optional<std::size_t> variable_index(const std::string& name) const;
  std::optional<std::size_t> qoi_index(const std::string& name) const;
  const NamedDesign* find_design(const std::string& name) const;
  const NamedBox* find_box(const std::string& name) const;
  // The file name for messages ("problem" when built in code).
  std::string origin() const;
  // The folder that file names in the problem are relative to ("." when built in code).
  std::filesystem::path folder() const;
};

// The problem with every requirement tightened by `reserve` normalised margin
// units (a limit moved inward by reserve x scale): an optimiser that certifies
// against it leaves that much margin on the problem's own requirements, room
// for a model whose QoIs are reproducible only to that level. InputError when
// a two-sided requirement has no room left.
Problem with_margin_reserve(const Problem& problem, double reserve);

}  // namespace solspace
