#pragma once
// Builds the rammer's multibody systems from its parameters. The rammer is
// one model on the general mbs layer; this is the only place that knows its
// bodies, joints and force elements.
//
// Dynamic tree (7 coordinates):
//   rammer body   free joint to the ground (x, z, pitch: 3)
//   crank gear    driven rotation about the crank shaft on the body
//   rod I         driven by the slider-crank
//   rod II        (the piston) driven along the main axis
//   foot-plate    prismatic joint along the main axis of the body (1)
//   top module    free joint on the body at the rubber mount (3): its
//                 coordinates are the mount's deflection in the body frame
// Force elements: rubber mount (bushing), main spring (piston to plate),
// soil contact at the front and rear edge of the sole (IMPACT with friction),
// the operator at the holding point, gravity.
//
// Static tree (Figure 4; 4 coordinates): foot-plate welded to the ground,
// rammer body sliding on it along the main axis (1), crank locked, top module
// on its mount (3); a vertical load at the holding point.
#include <memory>

#include "solspace/mbs/system.hpp"
#include "solspace/rammer/mechanism.hpp"
#include "solspace/rammer/parameters.hpp"

namespace solspace::rammer {

enum class AssemblyKind {
  dynamic,   // the dynamic load case
  standing,  // the same tree without the operator: the machine standing on the soil before he takes hold
  static_case,
};

struct RammerAssembly {
  mbs::System system;
  AssemblyKind kind = AssemblyKind::dynamic;
  int body = -1, crank = -1, rod = -1, piston = -1, plate = -1, top = -1;  // body indices
  int mount = -1, spring = -1, front = -1, rear = -1, hand = -1, load = -1;  // force element indices
  // Coordinates (dynamic tree): body 0..2, plate slide 3, top module 4..6. Static tree: body slide 0, top 1..3.
  int top_coordinates = -1;
  mbs::Vec2 handle_point;       // holding point in the top module's frame
  mbs::Vec2 sole_center;        // where the main axis meets the sole, in the plate's frame
  mbs::Vec2 handle_unloaded;    // global position of the holding point in the unloaded state
  double installed_spring_length = 0.0;
  std::shared_ptr<const SliderCrankLaw> piston_law;
};

// Throws std::invalid_argument for parameters that fail IsValid() or give an
// impossible geometry (the piston below the foot-plate).
RammerAssembly assemble_rammer(const RammerParameters& p, AssemblyKind kind);

// Global position of a point given in the rammer's local frame, in the unloaded state.
mbs::Vec2 unloaded_global(const RammerParameters& p, const mbs::Vec2& local);

}  // namespace solspace::rammer
