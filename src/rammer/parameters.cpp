#include "solspace/rammer/parameters.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace solspace::rammer {

const std::vector<std::string>& design_variable_names() {
  static const std::vector<std::string> names = {"c_x", "c_z", "c_ry", "x1", "z1", "x2", "z2", "x3", "z3"};
  return names;
}

double& design_value(DesignValues& d, std::string_view name) {
  if (name == "c_x") return d.c_x;
  if (name == "c_z") return d.c_z;
  if (name == "c_ry") return d.c_ry;
  if (name == "x1") return d.x1;
  if (name == "z1") return d.z1;
  if (name == "x2") return d.x2;
  if (name == "z2") return d.z2;
  if (name == "x3") return d.x3;
  if (name == "z3") return d.z3;
  throw std::out_of_range(fmt::format("'{}' is not a rammer design variable", name));
}

double design_value(const DesignValues& d, std::string_view name) {
  return design_value(const_cast<DesignValues&>(d), name);
}

std::string to_string(StaticReference r) {
  return r == StaticReference::unloaded ? "unloaded" : "gravity_loaded";
}

namespace {
bool fail(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return false;
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

bool SimulationSettings::IsValid(std::string* why) const {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 0.1)) return fail(why, "relative_tolerance must be in (0, 0.1)");
  if (!positive(absolute_tolerance)) return fail(why, "absolute_tolerance must be > 0");
  if (!nonnegative(rate_absolute_tolerance)) return fail(why, "rate_absolute_tolerance must be >= 0");
  if (!positive(max_step)) return fail(why, "max_step must be > 0");
  if (!(positive(contact_step) && contact_step <= max_step)) return fail(why, "contact_step must be in (0, max_step]");
  if (samples_per_cycle < 32) return fail(why, "samples_per_cycle must be at least 32");
  if (min_settle_cycles < 1) return fail(why, "min_settle_cycles must be at least 1");
  if (max_settle_cycles < min_settle_cycles) return fail(why, "max_settle_cycles must be >= min_settle_cycles");
  if (window_cycles < 1) return fail(why, "window_cycles must be at least 1");
  if (!(periodicity_tolerance > 0.0 && periodicity_tolerance < 1.0))
    return fail(why, "periodicity_tolerance must be in (0, 1)");
  if (max_period < 1 || max_period > 16) return fail(why, "max_period must be in 1..16");
  if (!(ahv_tolerance > 0.0 && ahv_tolerance < 0.1)) return fail(why, "ahv_tolerance must be in (0, 0.1)");
  if (max_steps < 1000) return fail(why, "max_steps must be at least 1000");
  if (!positive(max_jump_height)) return fail(why, "max_jump_height must be > 0");
  if (!(max_pitch > 0.0 && max_pitch < 90.0)) return fail(why, "max_pitch must be in (0, 90) degrees");
  return true;
}

double RammerParameters::soil_stiffness_si() const {
  // Adams: F[N] = k[N/mm^e] * delta[mm]^e, so k_SI = k * 1000^e.
  return soil_stiffness * std::pow(1000.0, soil_exponent);
}

bool RammerParameters::IsValid(std::string* why) const {
  for (const auto& name : design_variable_names())
    if (!std::isfinite(design_value(design, name))) return fail(why, fmt::format("design variable {} is not finite", name));
  if (!(design.c_x > 0 && design.c_z > 0 && design.c_ry > 0))
    return fail(why, "the mount stiffnesses c_x, c_z, c_ry must be > 0");
  if (mounts < 1) return fail(why, "mounts must be at least 1");
  const std::pair<const char*, const RigidBodyData*> bodies[] = {{"top_module", &top_module}, {"body", &body},
                                                                 {"crank", &crank},           {"rod", &rod},
                                                                 {"piston", &piston},         {"plate", &plate}};
  for (const auto& [name, b] : bodies)
    if (!positive(b->mass) || !positive(b->inertia))
      return fail(why, fmt::format("{}: mass and inertia must be > 0", name));
  if (!(tilt_deg > -45.0 && tilt_deg < 45.0)) return fail(why, "tilt must be in (-45, 45) degrees");
  if (!positive(origin_height)) return fail(why, "origin_height must be > 0");
  if (!body_cog.allFinite() || !std::isfinite(crank_center_z)) return fail(why, "geometry must be finite");
  if (!nonnegative(crank_radius)) return fail(why, "crank_radius must be >= 0");
  if (!(rod_length > crank_radius)) return fail(why, "rod_length must exceed crank_radius");
  if (!(rod_cog_fraction >= 0.0 && rod_cog_fraction <= 1.0)) return fail(why, "rod_cog_fraction must be in [0, 1]");
  if (!nonnegative(piston_cog_below_pin)) return fail(why, "piston_cog_below_pin must be >= 0");
  if (!positive(plate_cog_height) || plate_cog_height >= origin_height)
    return fail(why, "plate_cog_height must be in (0, origin_height)");
  if (!positive(sole_front) || !positive(sole_rear)) return fail(why, "sole_front and sole_rear must be > 0");
  if (!positive(frequency)) return fail(why, "frequency must be > 0");
  if (!std::isfinite(crank_phase_deg) || !std::isfinite(static_crank_phase_deg)) return fail(why, "crank phases must be finite");
  if (!nonnegative(mount_damping_x) || !nonnegative(mount_damping_z) || !nonnegative(mount_damping_ry))
    return fail(why, "mount damping must be >= 0");
  if (!(std::abs(mount_pretwist_deg) < 30.0)) return fail(why, "mount pretwist must be within +-30 degrees");
  if (!positive(spring_stiffness) || !nonnegative(spring_damping) || !std::isfinite(spring_preload))
    return fail(why, "main spring: stiffness > 0, damping >= 0, finite preload");
  if (!nonnegative(soil_stiffness) || !(soil_exponent >= 1.0 && soil_exponent <= 5.0))
    return fail(why, "soil: stiffness >= 0, exponent in [1, 5]");
  if (!nonnegative(soil_damping) || !positive(soil_penetration)) return fail(why, "soil: damping >= 0, penetration > 0");
  if (!nonnegative(soil_friction) || !positive(soil_friction_velocity))
    return fail(why, "soil: friction >= 0, friction velocity > 0");
  if (!nonnegative(hand_stiffness_x) || !nonnegative(hand_damping_x) || !nonnegative(hand_stiffness_z) ||
      !nonnegative(hand_damping_z))
    return fail(why, "operator springs and dampers must be >= 0");
  if (!(hand_follow_gain >= 0.0 && hand_follow_gain <= 1.0)) return fail(why, "hand_follow_gain must be in [0, 1]");
  if (!std::isfinite(static_force)) return fail(why, "static_force must be finite");
  if (!nonnegative(gravity)) return fail(why, "gravity must be >= 0");
  std::string sim_why;
  if (!simulation.IsValid(&sim_why)) return fail(why, "simulation: " + sim_why);
  return true;
}

}  // namespace solspace::rammer
