#pragma once
// Private: the reader of mbs model files, split over reader_*.cpp by section.
#include <string>
#include <string_view>
#include <vector>

#include "solspace/core/toml_reader.hpp"
#include "solspace/mbs_model/machine.hpp"

namespace solspace::mbs_model {

class MachineReader {
 public:
  MachineReader(const toml::table& root, std::string file, const std::vector<ExtraInput>& extra_inputs,
                const std::vector<std::string>& ignored_keys);
  Machine read();

 private:
  // Numbers: a TOML number or a string with an expression.
  Location location(const toml::node& node, const std::string& key) const;
  Number number_at(const toml::node& node, const std::string& key, bool allow_time);
  Number number(const TomlReader& r, std::string_view key, bool allow_time = false);
  Number number_or(const TomlReader& r, std::string_view key, double fallback, bool allow_time = false);
  std::optional<Number> optional_number(const TomlReader& r, std::string_view key, bool allow_time = false);
  Vector2 vector2(const TomlReader& r, std::string_view key, bool allow_time = false);
  Vector2 vector2_or(const TomlReader& r, std::string_view key, double x, double z, bool allow_time = false);
  std::vector<Number> numbers(const TomlReader& r, std::string_view key, std::size_t count, bool allow_time = false);
  // A number the numerics need as a plain value: no dependence on the design.
  double setting(const TomlReader& r, std::string_view key, double fallback);
  long integer_setting(const TomlReader& r, std::string_view key, long fallback, long min, long max);

  // Names.
  PointRef point(const TomlReader& r, std::string_view key);
  PointRef point_at(const toml::node& node, const std::string& key);
  int body_named(const TomlReader& r, std::string_view key, const std::string& name, bool ground_allowed) const;
  int force_named(const TomlReader& r, std::string_view key, const std::string& name) const;
  CoordinateRef coordinate(const TomlReader& r, std::string_view key, const toml::node& node);
  std::vector<CoordinateRef> coordinates(const TomlReader& r, std::string_view key);
  std::vector<int> bodies_list(const TomlReader& r, std::string_view key);
  std::vector<int> forces_list(const TomlReader& r, std::string_view key);
  void claim(std::vector<std::string>& taken, const std::string& name, const TomlReader& r, std::string_view key,
             const std::string& kind) const;
  std::vector<const toml::table*> table_array(std::string_view key) const;
  // The tables of an array of named tables ([[force]], [[load_case]],
  // [[output]]), each with a reader that names it by its `name`, checked to
  // be non-empty and unique among the `kind`.
  struct NamedTable {
    const toml::table& table;
    TomlReader reader;
    std::string name;
  };
  std::vector<NamedTable> named_tables(std::string_view key, const std::string& kind) const;

  // Sections, in the order they are read.
  void read_header();
  void read_inputs();
  void read_named_numbers(const char* section, void (ExpressionSet::*define)(const std::string&, const Number&));
  void read_ground();
  void read_bodies();
  void read_joints();
  void read_joint_drive(const TomlReader& r, JointSpec& j);
  void read_slider_crank(const TomlReader& r, JointSpec& j);
  void read_forces();
  void read_force_detail(const TomlReader& r, ForceSpec& f);
  void two_points(const TomlReader& r, PointRef& a, PointRef& b);
  SpringDamperSpec read_spring_damper(const TomlReader& r);
  BushingSpec read_bushing(const TomlReader& r);
  ImpactSpec read_impact(const TomlReader& r);
  PointForceSpec read_point_force(const TomlReader& r);
  OperatorSpec read_operator(const TomlReader& r, const ForceSpec& f);
  void read_cases();
  void read_dynamic_settings(const TomlReader& r, CaseSpec& c);
  void read_limits(const TomlReader& r, CaseSpec& c);
  void read_start(const TomlReader& r, CaseSpec& c);
  void read_outputs();
  void read_output_target(const TomlReader& r, OutputSpec& o);
  void resolve_force_cases();

  const toml::table& root_;
  std::string file_;
  std::vector<ExtraInput> extra_inputs_;
  std::vector<std::string> ignored_keys_;
  Machine m_;
  std::vector<std::pair<int, const toml::node*>> force_case_names_;  // resolved once the cases are read
};


}  // namespace solspace::mbs_model
