#include "solspace/rammer/assembly.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "solspace/mbs/elements.hpp"

namespace solspace::rammer {

using mbs::Joint;
using mbs::JointType;
using mbs::Vec2;

Vec2 unloaded_global(const RammerParameters& p, const Vec2& local) {
  return mbs::Rotation(p.tilt()) * (local + Vec2(0.0, p.origin_height));
}

RammerAssembly assemble_rammer(const RammerParameters& p, AssemblyKind kind) {
  std::string why;
  if (!p.IsValid(&why)) throw std::invalid_argument("rammer parameters: " + why);
  RammerAssembly a;
  a.kind = kind;
  mbs::System& sys = a.system;
  sys.set_gravity(Vec2(0.0, -p.gravity));
  const double alpha = p.tilt();
  const auto& d = p.design;

  // Key points in the local frame.
  const Vec2 cog_body = p.body_cog;
  const Vec2 crank_center(0.0, p.crank_center_z);
  const Vec2 cog_plate(0.0, -p.origin_height + p.plate_cog_height);
  const Vec2 mount(d.x1, d.z1);
  const Vec2 cog_top(d.x2, d.z2);
  const Vec2 handle(d.x3, d.z3);
  const Vec2 sole(0.0, -p.origin_height);
  const Vec2 along_ground(std::cos(alpha), -std::sin(alpha));  // global +X in the local frame (unloaded)

  auto g = std::make_shared<SliderCrankLaw::Geometry>();
  g->radius = p.crank_radius;
  g->rod_length = p.rod_length;
  g->rod_cog_fraction = p.rod_cog_fraction;
  g->piston_cog_below_pin = p.piston_cog_below_pin;
  g->omega = p.omega();
  g->phase = mbs::deg_to_rad(kind == AssemblyKind::static_case ? p.static_crank_phase_deg : p.crank_phase_deg);
  auto crank_law = std::make_shared<SliderCrankLaw>(SliderCrankLaw::Part::crank, g);
  auto rod_law = std::make_shared<SliderCrankLaw>(SliderCrankLaw::Part::rod, g);
  auto piston_law = std::make_shared<SliderCrankLaw>(SliderCrankLaw::Part::piston, g);
  a.piston_law = piston_law;

  // The installed length of the main spring: piston to plate centres of gravity at crank angle 0.
  const double piston_z0 = p.crank_center_z - std::sqrt(p.rod_length * p.rod_length - p.crank_radius * p.crank_radius) -
                           p.piston_cog_below_pin;
  a.installed_spring_length = piston_z0 - cog_plate.y();
  if (a.installed_spring_length < 0.05)
    throw std::invalid_argument(fmt::format(
        "rammer geometry: the piston ends {:.3f} m above the foot-plate's centre of gravity; it needs at least 0.05 m",
        a.installed_spring_length));

  const bool is_static = kind == AssemblyKind::static_case;
  if (!is_static) {
    Joint root;
    root.type = JointType::free;
    root.parent_point = unloaded_global(p, cog_body);
    root.child_angle = -alpha;
    a.body = sys.add_body({"body", p.body.mass, p.body.inertia}, root);
  } else {
    Joint weld;
    weld.type = JointType::weld;
    weld.parent_point = unloaded_global(p, cog_plate);
    weld.parent_angle = alpha;
    a.plate = sys.add_body({"plate", p.plate.mass, p.plate.inertia}, weld);
    Joint slide;
    slide.type = JointType::prismatic;
    slide.parent = a.plate;
    slide.parent_point = cog_body - cog_plate;
    slide.parent_angle = mbs::kPi / 2;
    slide.child_angle = mbs::kPi / 2;
    a.body = sys.add_body({"body", p.body.mass, p.body.inertia}, slide);
  }
  auto driven = [&](const char* name, const RigidBodyData& b, std::shared_ptr<const mbs::MotionLaw> law) {
    Joint j;
    j.type = JointType::prescribed;
    j.parent = a.body;
    j.parent_point = crank_center - cog_body;
    j.motion = std::move(law);
    j.motion_cache = 0;  // the crank, rod I and rod II share the crank's state
    return sys.add_body({name, b.mass, b.inertia}, j);
  };
  a.crank = driven("crank", p.crank, crank_law);
  a.rod = driven("rod I", p.rod, rod_law);
  a.piston = driven("rod II", p.piston, piston_law);
  if (!is_static) {
    Joint slide;
    slide.type = JointType::prismatic;
    slide.parent = a.body;
    slide.parent_point = cog_plate - cog_body;
    slide.parent_angle = mbs::kPi / 2;
    slide.child_angle = mbs::kPi / 2;
    a.plate = sys.add_body({"plate", p.plate.mass, p.plate.inertia}, slide);
  }
  Joint top;
  top.type = JointType::free;
  top.parent = a.body;
  top.parent_point = mount - cog_body;
  top.child_point = mount - cog_top;
  a.top = sys.add_body({"top module", p.top_module.mass, p.top_module.inertia}, top);
  a.top_coordinates = sys.coordinate_offset(a.top);

  a.handle_point = handle - cog_top;
  a.sole_center = sole - cog_plate;
  a.handle_unloaded = unloaded_global(p, handle);

  mbs::BushingProperties bp;
  bp.stiffness_x = p.mount_stiffness_x();
  bp.stiffness_z = p.mount_stiffness_z();
  bp.stiffness_rotation = p.mount_stiffness_ry();
  bp.damping_x = p.mount_damping_x;
  bp.damping_z = p.mount_damping_z;
  bp.damping_rotation = p.mount_damping_ry_si();
  bp.reference_angle = p.mount_pretwist();
  a.mount = sys.add_force(std::make_shared<mbs::Bushing>("rubber mount", a.body, mount - cog_body, a.top,
                                                         mount - cog_top, bp));
  mbs::SpringDamperProperties sp;
  sp.stiffness = p.spring_stiffness;
  sp.damping = p.spring_damping;
  sp.free_length = a.installed_spring_length + p.spring_preload / p.spring_stiffness;
  a.spring = sys.add_force(
      std::make_shared<mbs::SpringDamper>("main spring", a.piston, Vec2::Zero(), a.plate, Vec2::Zero(), sp));

  if (!is_static) {
    mbs::ImpactProperties ip;
    ip.stiffness = p.soil_stiffness_si();
    ip.exponent = p.soil_exponent;
    ip.max_damping = p.soil_damping;
    ip.penetration_depth = p.soil_penetration;
    ip.friction_coefficient = p.soil_friction;
    ip.friction_velocity = p.soil_friction_velocity;
    const Vec2 front = sole - p.sole_front * along_ground - cog_plate;
    const Vec2 rear = sole + p.sole_rear * along_ground - cog_plate;
    a.front = sys.add_force(std::make_shared<mbs::ImpactContact>("soil, front edge", a.plate, front, ip));
    a.rear = sys.add_force(std::make_shared<mbs::ImpactContact>("soil, rear edge", a.plate, rear, ip));
  }
  if (kind == AssemblyKind::dynamic) {
    OperatorHand::Properties hp{p.hand_stiffness_x, p.hand_damping_x, p.hand_stiffness_z, p.hand_damping_z};
    a.hand = sys.add_force(
        std::make_shared<OperatorHand>("operator", a.top, a.handle_point, a.plate, a.sole_center, hp));
  }
  if (is_static)
    a.load = sys.add_force(
        std::make_shared<mbs::PointLoad>("hand force", a.top, a.handle_point, Vec2(0.0, -p.static_force)));
  return a;
}

}  // namespace solspace::rammer
