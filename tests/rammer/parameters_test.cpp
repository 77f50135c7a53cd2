// The rammer's parameter file: reading, validation and units.
#include <cmath>

#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/rammer/parameters.hpp"

namespace solspace::rammer {
namespace {

const std::string kModelFile = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/model.toml";

TEST(RammerParameters, ExampleFileReadsTheTablesOfThePaper) {
  const RammerParameters p = read_rammer_parameters(kModelFile);
  // Table 3
  EXPECT_DOUBLE_EQ(p.top_module.mass, 9.75);
  EXPECT_DOUBLE_EQ(p.plate.inertia, 0.375);
  EXPECT_DOUBLE_EQ(p.piston.mass, 5.55);
  // Table 4: model stiffness = 2 x the per-mount design value
  EXPECT_NEAR(p.mount_stiffness_x(), 1.52e6, 1.0);
  EXPECT_NEAR(p.mount_stiffness_z(), 2.2e6, 1.0);
  EXPECT_NEAR(p.mount_stiffness_ry() * (mbs::kPi / 180.0), 10.24, 1e-9);
  EXPECT_NEAR(p.mount_damping_ry_si() * (mbs::kPi / 180.0), 0.096, 1e-12);
  EXPECT_DOUBLE_EQ(p.spring_stiffness, 65252.0);
  EXPECT_DOUBLE_EQ(p.soil_damping, 1e4);
  EXPECT_DOUBLE_EQ(p.soil_penetration, 1e-4);
  EXPECT_DOUBLE_EQ(p.hand_stiffness_x, 1e4);
  EXPECT_DOUBLE_EQ(p.hand_stiffness_z, 100.0);
  EXPECT_DOUBLE_EQ(p.frequency, 11.55);
  EXPECT_DOUBLE_EQ(p.tilt_deg, 12.0);
  // Table 2
  EXPECT_DOUBLE_EQ(p.design.x3, 0.512);
  EXPECT_DOUBLE_EQ(p.design.z2, 0.2737);
  // a plausible machine: 60 to 80 kg
  EXPECT_GT(p.total_mass(), 60.0);
  EXPECT_LT(p.total_mass(), 80.0);
}

TEST(RammerParameters, AdamsStiffnessUnitsConvertToSi) {
  RammerParameters p;
  p.soil_stiffness = 1e5;  // N/mm^2.2: at 1 mm penetration the force is 1e5 N
  p.soil_exponent = 2.2;
  EXPECT_NEAR(p.soil_stiffness_si() * std::pow(1e-3, 2.2), 1e5, 1e-6);
  EXPECT_NEAR(p.soil_stiffness_si(), 1e5 * std::pow(1000.0, 2.2), 1.0);
}

TEST(RammerParameters, DesignVariablesByName) {
  DesignValues d;
  design_value(d, "c_ry") = 6.0;
  EXPECT_DOUBLE_EQ(d.c_ry, 6.0);
  EXPECT_EQ(design_variable_names().size(), 9U);
  EXPECT_THROW(design_value(d, "c_y"), std::out_of_range);
}

TEST(RammerParameters, UnknownKeysAndBadValuesAreInputErrors) {
  try {
    read_rammer_parameters_from_string("[soil]\nstifness = 3.0\n", "m.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("m.toml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("stifness"), std::string::npos) << m;
    EXPECT_NE(m.find("stiffness"), std::string::npos) << m;  // the suggestion
  }
  EXPECT_THROW(read_rammer_parameters_from_string("[drive]\nfrequency = \"fast\"\n", "m.toml"), InputError);
  EXPECT_THROW(read_rammer_parameters_from_string("[bodies]\nplate = { mass = -1.0 }\n", "m.toml"), InputError);
  EXPECT_THROW(read_rammer_parameters_from_string("[static_case]\nreference = \"sideways\"\n", "m.toml"), InputError);
  EXPECT_THROW(read_rammer_parameters_from_string("[geometry]\nrod_length = 0.01\n", "m.toml"), InputError);
  EXPECT_THROW(read_rammer_parameters("no/such/file.toml"), InputError);
}

TEST(RammerParameters, SimulationSettingsValidate) {
  SimulationSettings s;
  EXPECT_TRUE(s.IsValid());
  s.window_cycles = 0;
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("window_cycles"), std::string::npos);
}

}  // namespace
}  // namespace solspace::rammer
