#pragma once
// The parameters of the vibratory rammer model (Xu, Zhang, Zimmermann 2023,
// section 3): the design variables of Table 2, the bodies of Table 3, the
// force elements of Table 4, and the values the paper does not give (chosen
// and documented in examples/rammer/model.toml and docs/rammer-model.md).
//
// Frames. The rammer's local frame is fixed to the rammer body: z along the
// main axis (up), x perpendicular to it, towards the holding point; its origin
// O is on the main axis, origin_height above the sole. The global frame has X
// horizontal, pointing from the machine to the operator, and Z up; the machine
// travels in -X. In the unloaded (as-built) state the local frame is the
// global one turned by the tilt (12 degrees): the main axis leans forward.
#include <string>
#include <string_view>
#include <vector>

#include "solspace/mbs/geometry.hpp"

namespace solspace {
class TomlReader;
}

namespace solspace::rammer {

// The design variables of Table 2, per rubber mount, in the paper's units.
struct DesignValues {
  double c_x = 0.76;    // kN/mm
  double c_z = 1.10;    // kN/mm
  double c_ry = 5.12;   // N m/deg
  double x1 = 0.0;      // m, rubber mount
  double z1 = 0.25;
  double x2 = 0.231;    // m, top module centre of gravity
  double z2 = 0.2737;
  double x3 = 0.512;    // m, holding point
  double z3 = 0.308;
};

// c_x, c_z, c_ry, x1, z1, x2, z2, x3, z3, in the order of Table 2.
const std::vector<std::string>& design_variable_names();
// The value of a design variable by name; throws std::out_of_range for an unknown name.
double& design_value(DesignValues& d, std::string_view name);
double design_value(const DesignValues& d, std::string_view name);

struct RigidBodyData {
  double mass = 0.0;     // kg
  double inertia = 0.0;  // kg m^2 about the centre of gravity (ry)
};

// Which state the static displacements are measured from.
enum class StaticReference {
  unloaded,        // the unloaded as-built state (springs at their installed length), gravity and the 100 N acting
  gravity_loaded,  // the equilibrium under gravity alone: the response to the 100 N only
};
std::string to_string(StaticReference r);

// Numerical settings of the dynamic load case.
struct SimulationSettings {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;       // positions (m, rad) and the operator's states
  double rate_absolute_tolerance = 0.0;   // velocities (m/s, rad/s); 0: absolute_tolerance
  double max_step = 2e-3;         // s
  double contact_step = 2e-5;     // s
  int samples_per_cycle = 256;    // output sampling of the accelerations (f * 256 = 2957 Hz)
  int min_settle_cycles = 3;      // crank cycles always run before the periodicity test
  int max_settle_cycles = 80;     // no periodic state by then: a failed evaluation
  int window_cycles = 2;          // evaluation window (rounded up to whole periods)
  double periodicity_tolerance = 1e-3;  // Poincare-map change per period, relative to the orbit size
  double ahv_tolerance = 1e-3;          // relative change of the window's a_hv from one period to the next
  int max_period = 4;             // periods of 1..max_period crank cycles are recognised
  long max_steps = 500000;        // integrator steps over the whole run
  double max_jump_height = 0.5;   // m: higher means the machine flies off
  double max_pitch = 45.0;        // deg: more means it tips over

  bool IsValid(std::string* why = nullptr) const;
};

struct RammerParameters {
  DesignValues design;
  int mounts = 2;  // the model stiffness is mounts x the per-mount design value (Table 4)

  // Table 3
  RigidBodyData top_module{9.75, 0.5};
  RigidBodyData body{27.71, 0.294};
  RigidBodyData crank{1.84, 2.71e-3};
  RigidBodyData rod{0.67, 4.32e-4};      // connection rod I
  RigidBodyData piston{5.55, 6.65e-2};   // connection rod II
  RigidBodyData plate{22.09, 0.375};     // foot-plate

  // Geometry (own choices, local frame unless said otherwise)
  double tilt_deg = 12.0;               // main axis from the vertical, leaning forward (paper 3.1)
  double origin_height = 0.55;          // m, O above the sole along the main axis
  mbs::Vec2 body_cog{0.0, 0.0};         // m, rammer body centre of gravity
  double crank_center_z = 0.05;         // m, crank shaft on the main axis
  double crank_radius = 0.02528;        // m, = A of eq. (1), calibrated (examples/rammer/model.toml)
  double rod_length = 0.10;             // m, connection rod I, pin to pin
  double rod_cog_fraction = 0.5;        // rod I centre of gravity, from the piston pin towards the crank pin
  double piston_cog_below_pin = 0.19;   // m, connection rod II centre of gravity below its pin
  double plate_cog_height = 0.10;       // m, foot-plate centre of gravity above the sole, on the axis
  double sole_front = 0.165;            // m, sole length ahead of the main axis (global horizontal)
  double sole_rear = 0.165;             // m, behind it

  // Drive (paper 3.1, eq. 1)
  double frequency = 11.55;             // Hz
  double crank_phase_deg = 0.0;         // crank angle at t = 0 (0: mid-stroke, piston rising)

  // Rubber mount damping, model values (Table 4)
  double mount_damping_x = 400.0;       // N s/m
  double mount_damping_z = 400.0;       // N s/m
  double mount_damping_ry = 0.096;      // N m s/deg
  double mount_pretwist_deg = 0.491;    // deg: the mounts' unstressed shape turns the holding point up (calibrated)

  // Main spring (Table 4)
  double spring_stiffness = 65252.0;    // N/m
  double spring_damping = 190.0;        // N s/m
  double spring_preload = 0.0;          // N, compression at the installed (unloaded) length

  // Soil (Table 4 and Adams' IMPACT defaults)
  double soil_stiffness = 30.0;         // N/mm^e (Adams units)
  double soil_exponent = 2.2;
  double soil_damping = 1e4;            // N s/m, c_max
  double soil_penetration = 1e-4;       // m, d
  double soil_friction = 0.6;           // Coulomb coefficient
  double soil_friction_velocity = 0.02; // m/s, regularisation

  // Dummy human at the holding point (Table 4)
  double hand_stiffness_x = 1e4;        // N/m
  double hand_damping_x = 350.0;        // N s/m
  double hand_stiffness_z = 100.0;      // N/m
  double hand_damping_z = 350.0;        // N s/m
  double hand_follow_gain = 0.5;        // share of the mean hand offset the operator corrects per crank cycle

  // Static load case (Figure 4)
  double static_force = 100.0;          // N, global vertical, downward
  StaticReference static_reference = StaticReference::unloaded;
  double static_crank_phase_deg = 0.0;  // where the locked crank stands

  double gravity = 9.81;                // m/s^2
  SimulationSettings simulation;

  bool IsValid(std::string* why = nullptr) const;

  // Derived values in SI units.
  double tilt() const { return mbs::deg_to_rad(tilt_deg); }
  double omega() const { return 2.0 * mbs::kPi * frequency; }
  double mount_stiffness_x() const { return mounts * design.c_x * 1e6; }            // N/m
  double mount_stiffness_z() const { return mounts * design.c_z * 1e6; }            // N/m
  double mount_stiffness_ry() const { return mounts * design.c_ry * 180.0 / mbs::kPi; }  // N m/rad
  double mount_damping_ry_si() const { return mount_damping_ry * 180.0 / mbs::kPi; }     // N m s/rad
  double soil_stiffness_si() const;  // N/m^e
  double mount_pretwist() const { return mbs::deg_to_rad(mount_pretwist_deg); }
  double total_mass() const {
    return top_module.mass + body.mass + crank.mass + rod.mass + piston.mass + plate.mass;
  }
};

// Reads a parameter file (examples/rammer/model.toml documents every key).
// Keys left out keep the defaults above; unknown keys and wrong types are
// InputErrors that name the file, the line and the key.
RammerParameters read_rammer_parameters(const std::string& path);
RammerParameters read_rammer_parameters_from_string(std::string_view toml, const std::string& name);

// The simulation keys, also accepted as overrides in a problem's [model] table.
const std::vector<std::string>& simulation_setting_keys();
// Reads those keys from a table (others are the caller's business).
void apply_simulation_overrides(const TomlReader& table, SimulationSettings& settings);
}  // namespace solspace::rammer
