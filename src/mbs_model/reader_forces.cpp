// The mbs model file reader: force elements.
#include <fmt/format.h>

#include "reader.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace::mbs_model {

void MachineReader::read_forces() {
  for (const NamedTable& named : named_tables("force", "force element")) {
    const toml::table* t = &named.table;
    const TomlReader& r = named.reader;
    ForceSpec f;
    f.name = named.name;
    const std::string type = r.string("type");
    const auto kind = force_kind_from_string(type);
    if (!kind)
      r.fail("type", fmt::format("unknown force element type '{}'; choose {}", type, force_kind_choices()));
    f.kind = *kind;
    f.where = location(*t, r.context());
    read_force_detail(r, f);
    if (const toml::node* cases = r.node("cases")) force_case_names_.emplace_back(static_cast<int>(m_.forces.size()), cases);
    m_.forces.push_back(std::move(f));
  }
}

void MachineReader::read_force_detail(const TomlReader& r, ForceSpec& f) {
  switch (f.kind) {
    case ForceKind::spring_damper: f.detail = read_spring_damper(r); return;
    case ForceKind::bushing: f.detail = read_bushing(r); return;
    case ForceKind::impact: f.detail = read_impact(r); return;
    case ForceKind::point_force: f.detail = read_point_force(r); return;
    case ForceKind::operator_hand: f.detail = read_operator(r, f); return;
  }
}

void MachineReader::two_points(const TomlReader& r, PointRef& a, PointRef& b) {
  const toml::node* n = r.node("between");
  const toml::array* arr = n ? n->as_array() : nullptr;
  if (!arr || arr->size() != 2) r.fail("between", "expected two points: [\"body.marker\", \"body.marker\"]");
  a = point_at(*arr->get(0), r.context() + ".between[0]");
  b = point_at(*arr->get(1), r.context() + ".between[1]");
  if (a.body == b.body) r.fail("between", "the two points must be on different bodies");
}

SpringDamperSpec MachineReader::read_spring_damper(const TomlReader& r) {
  r.reject_unknown_keys({"name", "type", "cases", "between", "stiffness", "damping", "free_length", "preload"});
  SpringDamperSpec s;
  two_points(r, s.a, s.b);
  s.stiffness = number_or(r, "stiffness", 0.0);
  s.damping = number_or(r, "damping", 0.0);
  s.preload = number_or(r, "preload", 0.0);
  s.free_length = optional_number(r, "free_length");
  return s;
}

BushingSpec MachineReader::read_bushing(const TomlReader& r) {
  r.reject_unknown_keys({"name", "type", "cases", "between", "stiffness", "damping", "pre_deflection", "angle"});
  BushingSpec b;
  two_points(r, b.a, b.b);
  auto three = [&](const char* key, std::array<Number, 3>& out) {
    if (!r.has(key)) {
      for (auto& v : out) v = m_.expressions.literal(0.0, location(r.table(), r.context() + "." + key));
      return;
    }
    const auto v = numbers(r, key, 3);
    for (std::size_t i = 0; i < 3; ++i) out[i] = v[i];
  };
  if (!r.has("stiffness")) r.fail("stiffness", "is required: [x (N/m), z (N/m), rotation (N m/rad)]");
  three("stiffness", b.stiffness);
  three("damping", b.damping);
  three("pre_deflection", b.pre_deflection);
  b.angle = number_or(r, "angle", 0.0);
  return b;
}

ImpactSpec MachineReader::read_impact(const TomlReader& r) {
  r.reject_unknown_keys({"name", "type", "cases", "points", "surface", "normal", "stiffness", "exponent", "max_damping",
                         "penetration", "friction", "friction_velocity"});
  ImpactSpec c;
  const toml::node* pts = r.node("points");
  if (!pts) r.fail("points", "is required: the contact points, [\"body.marker\", ...]");
  if (pts->is_string()) {
    c.points.push_back(point_at(*pts, r.context() + ".points"));
  } else if (const toml::array* arr = pts->as_array(); arr && !arr->empty()) {
    for (std::size_t i = 0; i < arr->size(); ++i)
      c.points.push_back(point_at(*arr->get(i), fmt::format("{}.points[{}]", r.context(), i)));
  } else {
    r.fail("points", "expected a point or a non-empty array of points");
  }
  if (r.has("surface")) c.surface = point(r, "surface");
  else c.surface.text = "ground";
  for (const PointRef& p : c.points)
    if (p.body == c.surface.body) r.fail("points", fmt::format("'{}' is on the surface's own body", p.text));
  c.normal = vector2_or(r, "normal", 0.0, 1.0);
  c.stiffness = number(r, "stiffness");
  c.exponent = number_or(r, "exponent", 1.0);
  c.max_damping = number_or(r, "max_damping", 0.0);
  c.penetration = number_or(r, "penetration", 1e-4);
  c.friction = number_or(r, "friction", 0.0);
  c.friction_velocity = number_or(r, "friction_velocity", 1e-3);
  return c;
}

PointForceSpec MachineReader::read_point_force(const TomlReader& r) {
  r.reject_unknown_keys({"name", "type", "cases", "at", "force", "torque", "axes"});
  PointForceSpec p;
  p.at = point(r, "at");
  if (p.at.body == kGroundBody) r.fail("at", "a force on the ground does nothing; put it on a body");
  if (!r.has("force") && !r.has("torque")) r.fail("force", "a point force needs `force` = [fx, fz] or `torque`");
  p.force = vector2_or(r, "force", 0.0, 0.0, true);
  p.torque = number_or(r, "torque", 0.0, true);
  const std::string axes = r.string_or("axes", "global");
  if (axes != "global" && axes != "body") r.fail("axes", "expected \"global\" or \"body\" (a follower force)");
  p.follower = axes == "body";
  return p;
}

OperatorSpec MachineReader::read_operator(const TomlReader& r, const ForceSpec& f) {
  r.reject_unknown_keys({"name", "type", "cases", "at", "stiffness", "damping", "anchor", "follow", "follow_gain", "path"});
  OperatorSpec o;
  o.at = point(r, "at");
  if (o.at.body == kGroundBody) r.fail("at", "the hand must hold a body");
  o.stiffness = vector2(r, "stiffness");
  o.damping = vector2_or(r, "damping", 0.0, 0.0);
  const std::string anchor = r.string_or("anchor", "hold");
  const auto motion = mbs::anchor_motion_from_string(anchor);
  if (!motion) r.fail("anchor", fmt::format("unknown anchor motion '{}'; choose {}", anchor, mbs::anchor_motion_choices()));
  o.anchor = *motion;
  if (o.anchor == mbs::AnchorMotion::follow) {
    o.follow = point(r, "follow");
    o.follow_gain = number_or(r, "follow_gain", 0.5);
  } else {
    if (r.has("follow") || r.has("follow_gain")) r.fail("follow", "only an anchor = \"follow\" follows a point");
    o.follow_gain = m_.expressions.literal(0.0, f.where);
  }
  if (o.anchor == mbs::AnchorMotion::path) {
    const auto path = numbers(r, "path", 2, true);
    o.path_x = path[0];
    o.path_z = path[1];
  } else if (r.has("path")) {
    r.fail("path", "only an anchor = \"path\" follows a path");
  }
  return o;
}

void MachineReader::resolve_force_cases() {
  for (const auto& [index, node] : force_case_names_) {
    ForceSpec& f = m_.forces[static_cast<std::size_t>(index)];
    const TomlReader r(*root_.get("force")->as_array()->get(static_cast<std::size_t>(index))->as_table(), file_,
                       fmt::format("[[force]] '{}'", f.name));
    for (const auto& name : r.string_list("cases")) {
      const int c = m_.find_case(name);
      if (c < 0) {
        std::vector<std::string> names;
        for (const auto& cs : m_.cases) names.push_back(cs.name);
        const std::string hint = did_you_mean(name, names);
        r.fail("cases", fmt::format("no load case named '{}'{}", name,
                                    hint));
      }
      f.cases.push_back(c);
    }
    if (f.cases.empty()) r.fail("cases", "lists no load case (leave it out to act in every case)");
  }
}

}  // namespace solspace::mbs_model
