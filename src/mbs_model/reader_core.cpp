// The mbs model file reader: numbers, names, and the sections up to the bodies.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reader.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace::mbs_model {

namespace {
const std::vector<std::string>& top_level_keys() {
  static const std::vector<std::string> keys = {"machine",   "inputs", "constants", "parameters", "gravity", "ground",
                                                "body",      "joint",  "force",     "load_case",  "output"};
  return keys;
}
}  // namespace

MachineReader::MachineReader(const toml::table& root, std::string file, const std::vector<ExtraInput>& extra_inputs,
                             const std::vector<std::string>& ignored_keys)
    : root_(root), file_(std::move(file)), extra_inputs_(extra_inputs), ignored_keys_(ignored_keys) {}

Machine MachineReader::read() {
  std::vector<std::string> allowed = top_level_keys();
  allowed.insert(allowed.end(), ignored_keys_.begin(), ignored_keys_.end());
  TomlReader(root_, file_, "model file").reject_unknown_keys(allowed);
  m_.file = file_;
  read_header();
  read_inputs();
  read_named_numbers("constants", &ExpressionSet::add_constant);
  read_named_numbers("parameters", &ExpressionSet::add_parameter);
  TomlReader top(root_, file_, "model file");
  m_.gravity = vector2_or(top, "gravity", 0.0, -9.81);
  read_ground();
  read_bodies();
  read_joints();
  read_forces();
  read_cases();
  resolve_force_cases();
  read_outputs();
  return std::move(m_);
}

// ---------------------------------------------------------------- numbers

Location MachineReader::location(const toml::node& node, const std::string& key) const {
  Location l;
  l.file = file_;
  l.line = static_cast<int>(node.source().begin.line);
  l.column = static_cast<int>(node.source().begin.column);
  l.key = key;
  return l;
}

Number MachineReader::number_at(const toml::node& node, const std::string& key, bool allow_time) {
  const Location where = location(node, key);
  if (node.is_integer() || node.is_floating_point()) {
    const double v = node.value<double>().value();
    if (!std::isfinite(v)) throw InputError(fmt::format("{}: must be a finite number", where.describe()));
    return m_.expressions.literal(v, where);
  }
  if (node.is_string()) {
    const std::string text = node.as_string()->get();
    if (text.find_first_not_of(" \t") == std::string::npos)
      throw InputError(fmt::format("{}: the expression is empty", where.describe()));
    return m_.expressions.compile(text, where, allow_time);
  }
  throw InputError(fmt::format("{}: expected a number or an expression (a string), found {}", where.describe(),
                               toml_type_name(node)));
}

Number MachineReader::number(const TomlReader& r, std::string_view key, bool allow_time) {
  const toml::node* n = r.node(key);
  if (!n) r.fail(key, "is required (a number or an expression)");
  return number_at(*n, fmt::format("{}.{}", r.context(), key), allow_time);
}

Number MachineReader::number_or(const TomlReader& r, std::string_view key, double fallback, bool allow_time) {
  if (!r.has(key)) return m_.expressions.literal(fallback, location(r.table(), fmt::format("{}.{}", r.context(), key)));
  return number(r, key, allow_time);
}

std::optional<Number> MachineReader::optional_number(const TomlReader& r, std::string_view key, bool allow_time) {
  if (!r.has(key)) return std::nullopt;
  return number(r, key, allow_time);
}

std::vector<Number> MachineReader::numbers(const TomlReader& r, std::string_view key, std::size_t count,
                                           bool allow_time) {
  const toml::node* n = r.node(key);
  if (!n) r.fail(key, fmt::format("is required (an array of {} numbers or expressions)", count));
  const toml::array* a = n->as_array();
  if (!a || a->size() != count)
    r.fail(key, fmt::format("expected an array of {} numbers or expressions, found {}", count,
                            a ? fmt::format("{} entries", a->size()) : std::string(toml_type_name(*n))));
  std::vector<Number> out;
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(number_at(*a->get(i), fmt::format("{}.{}[{}]", r.context(), key, i), allow_time));
  return out;
}

Vector2 MachineReader::vector2(const TomlReader& r, std::string_view key, bool allow_time) {
  auto v = numbers(r, key, 2, allow_time);
  return {v[0], v[1]};
}

Vector2 MachineReader::vector2_or(const TomlReader& r, std::string_view key, double x, double z, bool allow_time) {
  if (r.has(key)) return vector2(r, key, allow_time);
  const Location l = location(r.table(), fmt::format("{}.{}", r.context(), key));
  return {m_.expressions.literal(x, l), m_.expressions.literal(z, l)};
}

double MachineReader::setting(const TomlReader& r, std::string_view key, double fallback) {
  if (!r.has(key)) return fallback;
  const Number n = number(r, key);
  if (!n.is_literal()) r.fail(key, "a numerical setting may use numbers and constants, not the design");
  return n.literal;
}

long MachineReader::integer_setting(const TomlReader& r, std::string_view key, long fallback, long min, long max) {
  if (!r.has(key)) return fallback;
  const toml::node* n = r.node(key);
  if (!n->is_integer()) r.fail(key, fmt::format("expected an integer, found {}", toml_type_name(*n)));
  const long v = static_cast<long>(n->as_integer()->get());
  if (v < min || v > max) r.fail(key, fmt::format("must be between {} and {}, found {}", min, max, v));
  return v;
}

// ------------------------------------------------------------------ names

void MachineReader::claim(std::vector<std::string>& taken, const std::string& name, const TomlReader& r,
                          std::string_view key, const std::string& kind) const {
  if (name.empty()) r.fail(key, fmt::format("a {} needs a non-empty name", kind));
  if (std::find(taken.begin(), taken.end(), name) != taken.end())
    r.fail(key, fmt::format("duplicate {} name '{}'", kind, name));
  taken.push_back(name);
}

std::vector<MachineReader::NamedTable> MachineReader::named_tables(std::string_view key, const std::string& kind) const {
  std::vector<NamedTable> out;
  std::vector<std::string> taken;
  std::size_t index = 0;
  for (const toml::table* t : table_array(key)) {
    ++index;
    const std::string name = TomlReader(*t, file_, fmt::format("[[{}]] #{}", key, index)).string("name");
    TomlReader r(*t, file_, fmt::format("[[{}]] '{}'", key, name));
    claim(taken, name, r, "name", kind);
    out.push_back({*t, std::move(r), name});
  }
  return out;
}

std::vector<const toml::table*> MachineReader::table_array(std::string_view key) const {
  std::vector<const toml::table*> out;
  const toml::node* n = root_.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) TomlReader(root_, file_, "model file").fail(key, fmt::format("must be an array of tables: [[{}]]", key));
  for (const auto& e : *a) {
    if (!e.is_table())
      TomlReader(root_, file_, "model file").fail(key, fmt::format("every [[{}]] entry must be a table", key));
    out.push_back(e.as_table());
  }
  return out;
}

int MachineReader::body_named(const TomlReader& r, std::string_view key, const std::string& name,
                              bool ground_allowed) const {
  if (name == "ground") {
    if (!ground_allowed) r.fail(key, "the ground is not allowed here");
    return kGroundBody;
  }
  const int b = m_.find_body(name);
  if (b >= 0) return b;
  std::vector<std::string> names;
  for (const auto& body : m_.bodies) names.push_back(body.name);
  const std::string hint = did_you_mean(name, names);
  r.fail(key, fmt::format("no body named '{}'{}", name, hint));
}

PointRef MachineReader::point_at(const toml::node& node, const std::string& key) {
  PointRef p;
  p.where = location(node, key);
  if (!node.is_string())
    throw InputError(fmt::format("{}: expected a point as \"body.marker\" or \"body\", found {}", p.where.describe(),
                                 toml_type_name(node)));
  p.text = node.as_string()->get();
  const auto dot = p.text.find('.');
  const std::string body = p.text.substr(0, dot);
  const TomlReader at(root_, file_, key);
  if (body == "ground") {
    p.body = kGroundBody;
  } else {
    p.body = m_.find_body(body);
    if (p.body < 0) {
      std::vector<std::string> names = {"ground"};
      for (const auto& b : m_.bodies) names.push_back(b.name);
      const std::string hint = did_you_mean(body, names);
      throw InputError(fmt::format("{}: no body named '{}'{}", p.where.describe(), body,
                                   hint));
    }
  }
  if (dot == std::string::npos) return p;
  const std::string marker = p.text.substr(dot + 1);
  const std::vector<MarkerSpec>& markers = p.body == kGroundBody ? m_.ground_markers
                                                                  : m_.bodies[static_cast<std::size_t>(p.body)].markers;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == marker) p.marker = static_cast<int>(i);
  if (p.marker < 0) {
    std::vector<std::string> names;
    for (const auto& mk : markers) names.push_back(mk.name);
    const std::string list = join_names(names);
    throw InputError(fmt::format("{}: body '{}' has no marker '{}'{}", p.where.describe(), body, marker,
                                 list.empty() ? " (it has no markers)" : fmt::format("; its markers: {}", list)));
  }
  return p;
}

PointRef MachineReader::point(const TomlReader& r, std::string_view key) {
  const toml::node* n = r.node(key);
  if (!n) r.fail(key, "is required (a point: \"body.marker\" or \"body\")");
  return point_at(*n, fmt::format("{}.{}", r.context(), key));
}

int MachineReader::force_named(const TomlReader& r, std::string_view key, const std::string& name) const {
  const int f = m_.find_force(name);
  if (f >= 0) return f;
  std::vector<std::string> names;
  for (const auto& e : m_.forces) names.push_back(e.name);
  const std::string hint = did_you_mean(name, names);
  r.fail(key, fmt::format("no force element named '{}'{}", name,
                          hint));
}

std::vector<int> MachineReader::bodies_list(const TomlReader& r, std::string_view key) {
  std::vector<int> out;
  if (!r.has(key)) return out;
  for (const auto& name : r.string_list(key)) out.push_back(body_named(r, key, name, false));
  return out;
}

std::vector<int> MachineReader::forces_list(const TomlReader& r, std::string_view key) {
  std::vector<int> out;
  if (!r.has(key)) return out;
  for (const auto& name : r.string_list(key)) out.push_back(force_named(r, key, name));
  return out;
}

CoordinateRef MachineReader::coordinate(const TomlReader& r, std::string_view key, const toml::node& node) {
  CoordinateRef c;
  c.where = location(node, fmt::format("{}.{}", r.context(), key));
  if (!node.is_string()) r.fail_at(node, fmt::format("{}: expected a joint or \"joint.coordinate\"", key));
  c.text = node.as_string()->get();
  std::string joint = c.text, part;
  // Joint names may hold dots themselves; the coordinate is the last part when it names one.
  if (const auto dot = c.text.rfind('.'); dot != std::string::npos) {
    joint = c.text.substr(0, dot);
    part = c.text.substr(dot + 1);
  }
  auto find_joint = [this](const std::string& name) {
    for (std::size_t j = 0; j < m_.joints.size(); ++j)
      if (m_.joints[j].name == name) return static_cast<int>(j);
    return -1;
  };
  c.joint = part.empty() ? -1 : find_joint(joint);
  if (c.joint >= 0) {
    const auto names = coordinate_names(m_.joints[static_cast<std::size_t>(c.joint)].kind);
    const auto it = std::find(names.begin(), names.end(), part);
    if (it == names.end()) {
      const std::string list = join_names(names);
      throw InputError(fmt::format("{}: joint '{}' has no coordinate '{}'{}", c.where.describe(), joint, part,
                                   list.empty() ? " (it has none)" : fmt::format("; it has: {}", list)));
    }
    c.coordinate = static_cast<int>(it - names.begin());
    return c;
  }
  c.joint = find_joint(c.text);
  if (c.joint < 0) {
    std::vector<std::string> names;
    for (const auto& j : m_.joints) names.push_back(j.name);
    const std::string hint = did_you_mean(c.text, names);
    throw InputError(fmt::format("{}: no joint named '{}'{}", c.where.describe(), c.text,
                                 hint));
  }
  return c;
}

std::vector<CoordinateRef> MachineReader::coordinates(const TomlReader& r, std::string_view key) {
  std::vector<CoordinateRef> out;
  const toml::node* n = r.node(key);
  if (!n) return out;
  if (n->is_string()) {
    out.push_back(coordinate(r, key, *n));
  } else if (const toml::array* a = n->as_array()) {
    for (const auto& e : *a) out.push_back(coordinate(r, key, e));
  } else {
    r.fail(key, "expected a coordinate (\"joint.coordinate\") or an array of them");
  }
  return out;
}

// ---------------------------------------------------------------- sections

void MachineReader::read_header() {
  const toml::node* n = root_.get("machine");
  if (!n) return;
  if (!n->is_table()) TomlReader(root_, file_, "model file").fail("machine", "must be a table");
  TomlReader r(*n->as_table(), file_, "[machine]");
  r.reject_unknown_keys({"name", "description", "source"});
  m_.name = r.string_or("name", "");
  m_.description = r.string_or("description", "");
  m_.source = r.string_or("source", "");
}

void MachineReader::read_inputs() {
  const toml::node* n = root_.get("inputs");
  if (!n) {
    for (const auto& e : extra_inputs_) {
      Location l;
      l.file = file_;
      l.key = fmt::format("variable '{}'", e.name);
      m_.expressions.add_input(e.name, e.value, l);
    }
    return;
  }
  if (!n->is_table()) TomlReader(root_, file_, "model file").fail("inputs", "must be a table of name = value");
  for (const auto& [name, node] : in_file_order(*n->as_table())) {
    const Location l = location(*node, fmt::format("[inputs].{}", name));
    if (!(node->is_integer() || node->is_floating_point()))
      throw InputError(fmt::format("{}: an input's value is a number (the value used when a problem does not set it)",
                                   l.describe()));
    m_.expressions.add_input(name, node->value<double>().value(), l);
  }
}

// [constants] and [parameters]: name = number or expression, in file order,
// each seeing the names before it.
void MachineReader::read_named_numbers(const char* section,
                                       void (ExpressionSet::*define)(const std::string&, const Number&)) {
  const toml::node* n = root_.get(section);
  if (!n) return;
  if (!n->is_table()) TomlReader(root_, file_, "model file").fail(section, "must be a table of name = value");
  for (const auto& [name, node] : in_file_order(*n->as_table()))
    (m_.expressions.*define)(name, number_at(*node, fmt::format("[{}].{}", section, name), false));
}

namespace {
// Markers: a table of name = [x, z].
template <typename NumberAt>
std::vector<MarkerSpec> read_markers(const TomlReader& r, const std::string& owner, NumberAt&& number_at) {
  std::vector<MarkerSpec> markers;
  const toml::table* t = r.optional_table("markers");
  if (!t) {
    if (r.has("markers")) r.fail("markers", "must be a table of name = [x, z]");
    return markers;
  }
  for (const auto& [name, node] : in_file_order(*t)) {
    const toml::array* a = node->as_array();
    if (!a || a->size() != 2) r.fail_at(*node, fmt::format("markers.{}: expected [x, z]", name));
    if (name.empty() || name.find('.') != std::string::npos)
      r.fail_at(*node, fmt::format("markers.{}: a marker name must be non-empty and without '.'", name));
    MarkerSpec mk;
    mk.name = name;
    mk.position.x = number_at(*a->get(0), fmt::format("{}.markers.{}[0]", owner, name));
    mk.position.z = number_at(*a->get(1), fmt::format("{}.markers.{}[1]", owner, name));
    markers.push_back(std::move(mk));
  }
  return markers;
}
}  // namespace

void MachineReader::read_ground() {
  const toml::node* n = root_.get("ground");
  if (!n) return;
  if (!n->is_table()) TomlReader(root_, file_, "model file").fail("ground", "must be a table");
  TomlReader r(*n->as_table(), file_, "[ground]");
  r.reject_unknown_keys({"markers"});
  m_.ground_markers = read_markers(r, "[ground]", [this](const toml::node& node, const std::string& key) {
    return number_at(node, key, false);
  });
}

void MachineReader::read_bodies() {
  std::vector<std::string> taken = {"ground"};
  std::size_t index = 0;
  for (const toml::table* t : table_array("body")) {
    ++index;
    TomlReader first(*t, file_, fmt::format("[[body]] #{}", index));
    const std::string name = first.string("name");
    TomlReader r(*t, file_, fmt::format("[[body]] '{}'", name));
    r.reject_unknown_keys({"name", "description", "mass", "inertia", "cog", "pose", "markers"});
    if (name == "ground") r.fail("name", "'ground' is the fixed frame; give the body another name");
    if (name.find('.') != std::string::npos) r.fail("name", "a body name must not contain '.' (it separates markers)");
    claim(taken, name, r, "name", "body");
    BodySpec b;
    b.name = name;
    b.where = location(*t, r.context());
    b.description = r.string_or("description", "");
    b.mass = number(r, "mass");
    b.inertia = number(r, "inertia");
    for (const Number* v : {&b.mass, &b.inertia})
      if (v->is_literal() && !(v->literal > 0.0))
        throw InputError(fmt::format("{}: must be > 0 (found {})", v->where.describe(), v->literal));
    b.cog = vector2_or(r, "cog", 0.0, 0.0);
    if (r.has("pose")) {
      const auto pose = numbers(r, "pose", 3);
      b.pose_x = pose[0], b.pose_z = pose[1], b.pose_angle = pose[2];
      b.has_pose = true;
    } else {
      const Location l = location(*t, r.context() + ".pose");
      b.pose_x = b.pose_z = b.pose_angle = m_.expressions.literal(0.0, l);
    }
    b.markers = read_markers(r, r.context(), [this](const toml::node& node, const std::string& key) {
      return number_at(node, key, false);
    });
    m_.bodies.push_back(std::move(b));
  }
  if (m_.bodies.empty())
    throw InputError(fmt::format("{}: the model has no [[body]]", file_));
}

}  // namespace solspace::mbs_model
