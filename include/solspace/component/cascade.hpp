#pragma once
// Cascading: the system's solution box becomes a component's requirements.
// A component problem is an ordinary problem whose variables are design
// details and whose QoIs are component properties; its [cascade] section maps
// each property to a variable of the system box:
//
//   [cascade]
//   box = "../../out/rammer/03-box/box.json"   # optional default system box
//   [[cascade.map]]
//   qoi = "c_ry"          # the component's QoI
//   variable = "c_ry"     # the system box's variable
//   factor = 1.0          # component value = factor x system value (unit conversion)
//
// Each mapped QoI must then lie in its variable's range of the box.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "solspace/core/json.hpp"
#include "solspace/core/problem.hpp"

namespace solspace::component {

struct CascadeMapping {
  std::string qoi;
  std::string variable;
  double factor = 1.0;
};

struct CascadeSpec {
  std::vector<CascadeMapping> mappings;
  std::filesystem::path default_box;  // empty when not given; relative to the problem file
};

// Reads [cascade] from a loaded component problem; InputError (file, line,
// field) for a QoI the component's model lacks. Empty spec when absent.
CascadeSpec read_cascade_spec(const Problem& component);

// A system box as read from a box file: every variable's range and unit.
struct SystemBox {
  std::string file;
  std::string problem;  // the system problem's name, when the file says it
  struct Range {
    std::string variable;
    double lower = 0.0;
    double upper = 0.0;
    std::string unit;
  };
  std::vector<Range> ranges;
  const Range* find(const std::string& variable) const;
};
SystemBox read_system_box(const std::string& path);

// A requirement on a component's QoI, cascaded from the range of the system
// variable it is mapped to (the system's row is ComponentRequirementRow,
// box/outputs.hpp).
struct CascadedRequirement {
  std::string qoi;
  std::string unit;       // the component QoI's unit
  std::string variable;   // the system variable it comes from
  double factor = 1.0;
  double lower = 0.0;     // in the component QoI's unit
  double upper = 0.0;
};

struct CascadeResult {
  std::string component;   // the component problem's name
  std::string system_box;  // the box file
  std::vector<CascadedRequirement> requirements;
  Json to_json() const;
  std::string to_csv() const;
  std::string table() const;  // plain text, for the terminal
};

// Derives the component requirements. InputError for a mapping that names a
// variable the box lacks, or a range that is empty (lower >= upper).
CascadeResult cascade(const SystemBox& box, const Problem& component, const CascadeSpec& spec);

// The component problem with the cascaded requirements: each replaces any
// requirement of the file on the same QoI; the others stay.
Problem with_requirements(const Problem& component, const CascadeResult& result);

// For a component problem: the box named on the command line, else [cascade] box;
// nullopt when neither is given.
std::optional<std::string> resolve_box_path(const Problem& component, const CascadeSpec& spec,
                                            const std::string& command_line_box);

}  // namespace solspace::component
