// The mbs model file reader: joints and drives.
#include <cmath>

#include <fmt/format.h>

#include "reader.hpp"
#include "solspace/core/error.hpp"

namespace solspace::mbs_model {

void MachineReader::read_joints() {
  std::vector<std::string> taken;
  std::size_t index = 0;
  for (const toml::table* t : table_array("joint")) {
    ++index;
    TomlReader first(*t, file_, fmt::format("[[joint]] #{}", index));
    const std::string type = first.string("type");
    const auto kind = joint_kind_from_string(type);
    if (!kind)
      first.fail("type", fmt::format("unknown joint type '{}'; choose {}", type, joint_kind_choices()));
    JointSpec j;
    j.kind = *kind;
    if (j.kind == JointKind::slider_crank) {
      j.name = first.string_or("name", first.has("crank") ? first.string("crank") : "slider_crank");
    } else {
      const std::string child = first.string("child");
      j.name = first.string_or("name", child.substr(0, child.find('.')));
    }
    TomlReader r(*t, file_, fmt::format("[[joint]] '{}'", j.name));
    claim(taken, j.name, r, r.has("name") ? "name" : "type", "joint");
    j.where = location(*t, r.context());
    if (j.kind == JointKind::slider_crank) {
      read_slider_crank(r, j);
      m_.joints.push_back(std::move(j));
      continue;
    }
    r.reject_unknown_keys({"name", "type", "parent", "child", "axis", "drive", "velocity"});
    j.parent = point(r, "parent");
    j.child = point(r, "child");
    j.parent_has_marker = j.parent.marker >= 0;
    j.child_has_marker = j.child.marker >= 0;
    if (j.child.body == kGroundBody) r.fail("child", "the ground cannot be a joint's child; swap parent and child");
    if (j.child.body == j.parent.body) r.fail("child", "a joint connects two different bodies");
    if (j.kind == JointKind::prismatic) j.axis = number_or(r, "axis", 0.0);
    else if (r.has("axis")) r.fail("axis", "only a prismatic joint has an axis");
    if (r.has("drive")) read_joint_drive(r, j);
    if (r.has("velocity")) {
      const int n = j.coordinates();
      if (n == 0) r.fail("velocity", fmt::format("a {} joint has no free coordinate to start moving",
                                                 j.driven() ? "driven" : to_string(j.kind)));
      if (n == 1 && !r.node("velocity")->is_array()) j.velocity = {number(r, "velocity")};
      else j.velocity = numbers(r, "velocity", static_cast<std::size_t>(n));
    }
    m_.joints.push_back(std::move(j));
  }
}

void MachineReader::read_joint_drive(const TomlReader& r, JointSpec& j) {
  const toml::table* d = r.optional_table("drive");
  if (!d) r.fail("drive", "must be a table: { speed = ... } or { angle = \"f(t)\" } or { offset = \"f(t)\" }");
  if (j.kind != JointKind::revolute && j.kind != JointKind::prismatic)
    r.fail("drive", fmt::format("only a revolute or a prismatic joint can be driven, not a {} joint", to_string(j.kind)));
  TomlReader dr(*d, file_, r.context() + ".drive");
  const bool rotation = j.kind == JointKind::revolute;
  const char* function_key = rotation ? "angle" : "offset";
  dr.reject_unknown_keys({"speed", function_key});
  const bool has_speed = dr.has("speed"), has_function = dr.has(function_key);
  if (has_speed == has_function)
    dr.fail(has_speed ? "speed" : function_key,
            fmt::format("a driven joint needs exactly one of `speed` ({}) and `{}` (a function of t, {})",
                        rotation ? "deg/s" : "m/s", function_key, rotation ? "deg" : "m"));
  if (has_speed) {
    j.drive.kind = DriveSpec::Kind::speed;
    j.drive.speed = number(dr, "speed");
  } else {
    j.drive.kind = DriveSpec::Kind::function;
    j.drive.function = number(dr, function_key, true);
  }
}

void MachineReader::read_slider_crank(const TomlReader& r, JointSpec& j) {
  r.reject_unknown_keys({"name", "type", "shaft", "crank", "rod", "slider", "radius", "rod_length", "guide", "offset",
                         "speed", "frequency", "phase"});
  j.parent = point(r, "shaft");
  j.parent_has_marker = j.parent.marker >= 0;
  if (j.parent.body == kGroundBody) r.fail("shaft", "the crank shaft must be on a body (the machine's frame)");
  SliderCrankSpec& s = j.slider_crank;
  const int joint_index = static_cast<int>(m_.joints.size());
  std::vector<int> parts;
  for (const char* key : {"crank", "rod", "slider"}) {
    const int b = body_named(r, key, r.string(key), false);
    if (b == j.parent.body) r.fail(key, "a part of the slider-crank cannot be its base");
    for (int p : parts)
      if (p == b) r.fail(key, "the crank, the rod and the slider must be three different bodies");
    BodySpec& body = m_.bodies[static_cast<std::size_t>(b)];
    if (body.driven_by >= 0) r.fail(key, fmt::format("body '{}' is already driven by another slider-crank", body.name));
    if (body.has_pose)
      throw InputError(fmt::format("{}: body '{}' is a part of slider-crank '{}', which sets its frame; remove its "
                                   "`pose` (docs/mbs-models.md, \"Slider-crank\")",
                                   body.where.describe(), body.name, j.name));
    body.driven_by = joint_index;
    parts.push_back(b);
  }
  s.crank = parts[0], s.rod = parts[1], s.slider = parts[2];
  s.radius = number(r, "radius");
  s.rod_length = number(r, "rod_length");
  s.guide_angle = number_or(r, "guide", -90.0);
  s.offset = number_or(r, "offset", 0.0);
  s.phase = number_or(r, "phase", 0.0);
  const bool has_speed = r.has("speed"), has_frequency = r.has("frequency");
  if (has_speed == has_frequency)
    r.fail(has_speed ? "speed" : "frequency",
           "a slider-crank needs exactly one of `frequency` (Hz) and `speed` (deg/s) for its crank");
  // rad/s: 2 pi f, or the speed in deg/s times pi/180, as an expression when the value depends on the design.
  const Number given = number(r, has_speed ? "speed" : "frequency");
  if (given.is_literal()) {
    s.omega = given;
    s.omega.literal = has_speed ? mbs::deg_to_rad(given.literal) : 2.0 * mbs::kPi * given.literal;
  } else {
    const toml::node* n = r.node(has_speed ? "speed" : "frequency");
    const std::string text = n->as_string()->get();
    s.omega = m_.expressions.compile(has_speed ? fmt::format("({})*_pi/180", text) : fmt::format("2*_pi*({})", text),
                                     given.where, false);
  }
}

}  // namespace solspace::mbs_model
