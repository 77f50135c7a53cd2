// Reading the rammer's parameter file with TomlReader: every table rejects
// unknown keys and every error names the file, the line and the key.
#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/rammer/parameters.hpp"

namespace solspace::rammer {

namespace {

void read_body(const TomlReader& parent, std::string_view key, RigidBodyData& body) {
  const toml::table* t = parent.optional_table(key);
  if (!t) return;
  TomlReader r(*t, parent.file(), fmt::format("[bodies.{}]", key));
  r.reject_unknown_keys({"mass", "inertia"});
  body.mass = r.number_or("mass", body.mass);
  body.inertia = r.number_or("inertia", body.inertia);
}

template <typename F>
void with_table(const TomlReader& root, std::string_view key, F&& f) {
  if (const toml::table* t = root.optional_table(key)) f(TomlReader(*t, root.file(), fmt::format("[{}]", key)));
}

void read_simulation(const TomlReader& r, SimulationSettings& s) {
  s.relative_tolerance = r.number_or("relative_tolerance", s.relative_tolerance);
  s.absolute_tolerance = r.number_or("absolute_tolerance", s.absolute_tolerance);
  s.rate_absolute_tolerance = r.number_or("rate_absolute_tolerance", s.rate_absolute_tolerance);
  s.max_step = r.number_or("max_step", s.max_step);
  s.contact_step = r.number_or("contact_step", s.contact_step);
  s.samples_per_cycle = static_cast<int>(r.integer_or("samples_per_cycle", s.samples_per_cycle));
  s.min_settle_cycles = static_cast<int>(r.integer_or("min_settle_cycles", s.min_settle_cycles));
  s.max_settle_cycles = static_cast<int>(r.integer_or("max_settle_cycles", s.max_settle_cycles));
  s.window_cycles = static_cast<int>(r.integer_or("window_cycles", s.window_cycles));
  s.periodicity_tolerance = r.number_or("periodicity_tolerance", s.periodicity_tolerance);
  s.max_period = static_cast<int>(r.integer_or("max_period", s.max_period));
  s.ahv_tolerance = r.number_or("ahv_tolerance", s.ahv_tolerance);
  s.max_steps = static_cast<long>(r.integer_or("max_steps", s.max_steps));
  s.max_jump_height = r.number_or("max_jump_height", s.max_jump_height);
  s.max_pitch = r.number_or("max_pitch", s.max_pitch);
}

RammerParameters read(const toml::table& root_table, const std::string& file) {
  RammerParameters p;
  TomlReader root(root_table, file, "parameters");
  root.reject_unknown_keys({"model", "design", "bodies", "geometry", "drive", "mount", "main_spring", "soil",
                            "operator", "static_case", "simulation", "gravity"});
  p.gravity = root.number_or("gravity", p.gravity);
  with_table(root, "model", [&](const TomlReader& r) { r.reject_unknown_keys({"name", "description", "source"}); });
  with_table(root, "design", [&](const TomlReader& r) {
    std::vector<std::string> keys = design_variable_names();
    keys.push_back("mounts");
    r.reject_unknown_keys(keys);
    for (const auto& name : design_variable_names()) design_value(p.design, name) = r.number_or(name, design_value(p.design, name));
    p.mounts = static_cast<int>(r.integer_or("mounts", p.mounts));
  });
  with_table(root, "bodies", [&](const TomlReader& r) {
    r.reject_unknown_keys({"top_module", "body", "crank", "rod", "piston", "plate"});
    read_body(r, "top_module", p.top_module);
    read_body(r, "body", p.body);
    read_body(r, "crank", p.crank);
    read_body(r, "rod", p.rod);
    read_body(r, "piston", p.piston);
    read_body(r, "plate", p.plate);
  });
  with_table(root, "geometry", [&](const TomlReader& r) {
    r.reject_unknown_keys({"tilt", "origin_height", "body_cog_x", "body_cog_z", "crank_center_z", "rod_length",
                           "rod_cog_fraction", "piston_cog_below_pin", "plate_cog_height", "sole_front", "sole_rear"});
    p.tilt_deg = r.number_or("tilt", p.tilt_deg);
    p.origin_height = r.number_or("origin_height", p.origin_height);
    p.body_cog.x() = r.number_or("body_cog_x", p.body_cog.x());
    p.body_cog.y() = r.number_or("body_cog_z", p.body_cog.y());
    p.crank_center_z = r.number_or("crank_center_z", p.crank_center_z);
    p.rod_length = r.number_or("rod_length", p.rod_length);
    p.rod_cog_fraction = r.number_or("rod_cog_fraction", p.rod_cog_fraction);
    p.piston_cog_below_pin = r.number_or("piston_cog_below_pin", p.piston_cog_below_pin);
    p.plate_cog_height = r.number_or("plate_cog_height", p.plate_cog_height);
    p.sole_front = r.number_or("sole_front", p.sole_front);
    p.sole_rear = r.number_or("sole_rear", p.sole_rear);
  });
  with_table(root, "drive", [&](const TomlReader& r) {
    r.reject_unknown_keys({"frequency", "crank_radius", "phase"});
    p.frequency = r.number_or("frequency", p.frequency);
    p.crank_radius = r.number_or("crank_radius", p.crank_radius);
    p.crank_phase_deg = r.number_or("phase", p.crank_phase_deg);
  });
  with_table(root, "mount", [&](const TomlReader& r) {
    r.reject_unknown_keys({"damping_x", "damping_z", "damping_ry", "pretwist"});
    p.mount_damping_x = r.number_or("damping_x", p.mount_damping_x);
    p.mount_damping_z = r.number_or("damping_z", p.mount_damping_z);
    p.mount_damping_ry = r.number_or("damping_ry", p.mount_damping_ry);
    p.mount_pretwist_deg = r.number_or("pretwist", p.mount_pretwist_deg);
  });
  with_table(root, "main_spring", [&](const TomlReader& r) {
    r.reject_unknown_keys({"stiffness", "damping", "preload"});
    p.spring_stiffness = r.number_or("stiffness", p.spring_stiffness);
    p.spring_damping = r.number_or("damping", p.spring_damping);
    p.spring_preload = r.number_or("preload", p.spring_preload);
  });
  with_table(root, "soil", [&](const TomlReader& r) {
    r.reject_unknown_keys({"stiffness", "exponent", "damping", "penetration", "friction", "friction_velocity"});
    p.soil_stiffness = r.number_or("stiffness", p.soil_stiffness);
    p.soil_exponent = r.number_or("exponent", p.soil_exponent);
    p.soil_damping = r.number_or("damping", p.soil_damping);
    p.soil_penetration = r.number_or("penetration", p.soil_penetration);
    p.soil_friction = r.number_or("friction", p.soil_friction);
    p.soil_friction_velocity = r.number_or("friction_velocity", p.soil_friction_velocity);
  });
  with_table(root, "operator", [&](const TomlReader& r) {
    r.reject_unknown_keys({"stiffness_x", "damping_x", "stiffness_z", "damping_z", "follow_gain"});
    p.hand_stiffness_x = r.number_or("stiffness_x", p.hand_stiffness_x);
    p.hand_damping_x = r.number_or("damping_x", p.hand_damping_x);
    p.hand_stiffness_z = r.number_or("stiffness_z", p.hand_stiffness_z);
    p.hand_damping_z = r.number_or("damping_z", p.hand_damping_z);
    p.hand_follow_gain = r.number_or("follow_gain", p.hand_follow_gain);
  });
  with_table(root, "static_case", [&](const TomlReader& r) {
    r.reject_unknown_keys({"force", "reference", "crank_phase"});
    p.static_force = r.number_or("force", p.static_force);
    p.static_crank_phase_deg = r.number_or("crank_phase", p.static_crank_phase_deg);
    if (auto ref = r.optional_string("reference")) {
      if (*ref == "unloaded") p.static_reference = StaticReference::unloaded;
      else if (*ref == "gravity_loaded") p.static_reference = StaticReference::gravity_loaded;
      else r.fail("reference", fmt::format("expected \"unloaded\" or \"gravity_loaded\", found \"{}\"", *ref));
    }
  });
  with_table(root, "simulation", [&](const TomlReader& r) {
    r.reject_unknown_keys(simulation_setting_keys());
    read_simulation(r, p.simulation);
  });
  std::string why;
  if (!p.IsValid(&why)) throw InputError(fmt::format("{}: invalid rammer parameters: {}", file, why));
  return p;
}

}  // namespace

const std::vector<std::string>& simulation_setting_keys() {
  static const std::vector<std::string> keys = {
      "relative_tolerance", "absolute_tolerance", "rate_absolute_tolerance", "max_step", "contact_step", "samples_per_cycle",
      "min_settle_cycles", "max_settle_cycles", "window_cycles", "periodicity_tolerance", "ahv_tolerance", "max_period",
      "max_steps", "max_jump_height", "max_pitch"};
  return keys;
}

void apply_simulation_overrides(const TomlReader& r, SimulationSettings& s) { read_simulation(r, s); }

RammerParameters read_rammer_parameters(const std::string& path) { return read(parse_toml_file(path), path); }

RammerParameters read_rammer_parameters_from_string(std::string_view toml, const std::string& name) {
  return read(parse_toml_string(toml, name), name);
}

}  // namespace solspace::rammer
