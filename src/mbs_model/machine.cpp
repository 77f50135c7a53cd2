#include "solspace/mbs_model/machine.hpp"

#include <cmath>

#include <fmt/format.h>

#include "reader.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace::mbs_model {

namespace {
constexpr EnumName<JointKind> kJointKinds[] = {
    {JointKind::free, "free"},           {JointKind::translational, "translational"}, {JointKind::revolute, "revolute"},
    {JointKind::prismatic, "prismatic"}, {JointKind::fixed, "fixed"},                 {JointKind::slider_crank, "slider_crank"}};
constexpr EnumName<ForceKind> kForceKinds[] = {{ForceKind::spring_damper, "spring_damper"},
                                               {ForceKind::bushing, "bushing"},
                                               {ForceKind::impact, "impact"},
                                               {ForceKind::point_force, "point_force"},
                                               {ForceKind::operator_hand, "operator"}};
constexpr EnumName<CaseKind> kCaseKinds[] = {
    {CaseKind::static_equilibrium, "static"}, {CaseKind::periodic, "periodic"}, {CaseKind::transient, "transient"}};
constexpr EnumName<Quantity> kQuantities[] = {
    {Quantity::a_hv, "a_hv"},
    {Quantity::a_hw, "a_hw"},
    {Quantity::a_rms, "a_rms"},
    {Quantity::a_peak, "a_peak"},
    {Quantity::position_max, "position_max"},
    {Quantity::position_min, "position_min"},
    {Quantity::mean_velocity, "mean_velocity"},
    {Quantity::peak_force, "peak_force"},
    {Quantity::settle_periods, "settle_periods"},
    {Quantity::displacement, "displacement"},
    {Quantity::rotation, "rotation"}};
}  // namespace

std::string to_string(JointKind k) { return std::string(name_of(kJointKinds, k)); }
std::optional<JointKind> joint_kind_from_string(std::string_view name) { return value_of(kJointKinds, name); }
std::string joint_kind_choices() { return enum_choices(kJointKinds); }
std::string to_string(ForceKind k) { return std::string(name_of(kForceKinds, k)); }
std::optional<ForceKind> force_kind_from_string(std::string_view name) { return value_of(kForceKinds, name); }
std::string force_kind_choices() { return enum_choices(kForceKinds); }
std::string to_string(CaseKind k) { return std::string(name_of(kCaseKinds, k)); }
std::optional<CaseKind> case_kind_from_string(std::string_view name) { return value_of(kCaseKinds, name); }
std::string case_kind_choices() { return enum_choices(kCaseKinds); }
std::string to_string(Quantity q) { return std::string(name_of(kQuantities, q)); }
std::optional<Quantity> quantity_from_string(std::string_view name) { return value_of(kQuantities, name); }
std::vector<std::string> quantity_names() { return enum_names(kQuantities); }

std::vector<std::string> coordinate_names(JointKind k) {
  switch (k) {
    case JointKind::free: return {"x", "z", "angle"};
    case JointKind::translational: return {"x", "z"};
    case JointKind::revolute: return {"angle"};
    case JointKind::prismatic: return {"offset"};
    case JointKind::fixed:
    case JointKind::slider_crank: return {};
  }
  return {};
}

int coordinate_count(JointKind k) { return static_cast<int>(coordinate_names(k).size()); }

namespace {
// The index of the item called `name`, or -1.
template <typename T>
int index_of(const std::vector<T>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int BodySpec::find_marker(const std::string& marker) const { return index_of(markers, marker); }

int Machine::find_body(const std::string& body) const {
  const int i = index_of(bodies, body);
  return i >= 0 ? i : kGroundBody - 1;
}

int Machine::find_force(const std::string& force) const { return index_of(forces, force); }
int Machine::find_case(const std::string& c) const { return index_of(cases, c); }

std::vector<std::string> Machine::output_names() const {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  return names;
}

Machine read_machine(const toml::table& table, const std::string& file, const std::vector<ExtraInput>& extra_inputs,
                     const std::vector<std::string>& ignored_keys) {
  return MachineReader(table, file, extra_inputs, ignored_keys).read();
}

void override_constants(toml::table& model_file, const std::string& file, const std::vector<ConstantOverride>& values,
                        const std::string& where) {
  toml::table* constants = model_file["constants"].as_table();
  for (const auto& [name, value] : values) {
    if (!constants || !constants->contains(name)) {
      std::vector<std::string> names;
      if (constants)
        for (const auto& [k, v] : *constants) names.emplace_back(k.str());
      const std::string hint = did_you_mean(name, names);
      throw InputError(fmt::format("{}: '{}' is not a constant of {}{}", where, name, file,
                                   hint));
    }
    if (!std::isfinite(value)) throw InputError(fmt::format("{}: the value of '{}' must be finite", where, name));
    constants->insert_or_assign(name, value);
  }
}

Machine read_machine_file(const std::string& path, const std::vector<ExtraInput>& extra_inputs) {
  const toml::table t = parse_toml_file(path);
  return read_machine(t, path, extra_inputs);
}

}  // namespace solspace::mbs_model
