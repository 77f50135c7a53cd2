#include "solspace/rubber_mount/geometry.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace solspace::rubber_mount {
namespace {

struct Field {
  const char* name;
  double MountGeometry::*member;
};
constexpr Field kFields[] = {{"D", &MountGeometry::D},       {"t", &MountGeometry::t},
                             {"h1", &MountGeometry::h1},     {"h2", &MountGeometry::h2},
                             {"t_l1", &MountGeometry::t_l1}, {"t_l2", &MountGeometry::t_l2},
                             {"g_x", &MountGeometry::g_x},   {"g_z", &MountGeometry::g_z},
                             {"r_c", &MountGeometry::r_c}};

double chord(double radius, double offset) { return offset < radius ? std::sqrt(radius * radius - offset * offset) : 0.0; }

// The bonded length of the layer on one arm: its faces lie at `face` (on the
// core) and `face + thickness` (on the lug) from the arm's axis, the arm's tip
// at radius r_tip; the other arm's face and layer thickness bound it inside,
// the relief radius r_c too.
double bonded_length(double r_tip, double r_c, double face, double thickness, double other_face, double other_thickness) {
  const double at_core = face, at_lug = face + thickness;
  const double core = chord(r_tip, at_core) - std::max(other_face, chord(r_c, at_core));
  const double lug = chord(r_tip, at_lug) - std::max(other_face + other_thickness, chord(r_c, at_lug));
  return std::min(core, lug);
}

}  // namespace

const std::vector<std::string>& MountGeometry::parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFields) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

std::optional<double> MountGeometry::get(std::string_view name) const {
  for (const auto& f : kFields)
    if (name == f.name) return this->*(f.member);
  return std::nullopt;
}

bool MountGeometry::set(std::string_view name, double value) {
  for (const auto& f : kFields)
    if (name == f.name) {
      this->*(f.member) = value;
      return true;
    }
  return false;
}

std::string MountGeometry::Summary() const {
  std::string s;
  for (const auto& f : kFields) s += fmt::format("{}{} = {:g}", s.empty() ? "" : ", ", f.name, this->*(f.member));
  return s;
}

// The layer on the horizontal arm runs along x at z in [h1/2, h1/2 + t_l1].
// It is bonded to the core from the relief radius to the arm's tip (radius
// R - g_x) and to the lug from the lug's corner (x = h2/2 + t_l2) to where its
// face meets that tip radius. The shorter of the two is the bonded length.
double MountGeometry::bonded_length_horizontal() const { return bonded_length(D / 2 - g_x, r_c, h1 / 2, t_l1, h2 / 2, t_l2); }

// The same on the vertical arm, along z at x in [h2/2, h2/2 + t_l2].
double MountGeometry::bonded_length_vertical() const { return bonded_length(D / 2 - g_z, r_c, h2 / 2, t_l2, h1 / 2, t_l1); }

bool MountGeometry::IsValid(std::string* why) const {
  auto fail = [&](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  for (const auto& f : kFields) {
    const double v = this->*(f.member);
    const bool may_be_zero = f.member == &MountGeometry::r_c;
    if (!std::isfinite(v) || v < 0.0 || (!may_be_zero && v == 0.0))
      return fail(fmt::format("{} must be {} (got {:g} mm)", f.name, may_be_zero ? "non-negative" : "positive", v));
  }
  const double r = D / 2;
  if (g_x >= r / 2 || g_z >= r / 2)
    return fail(fmt::format("the arm clearances g_x = {:g}, g_z = {:g} mm must stay below a quarter of D = {:g} mm", g_x, g_z, D));
  const double corner = std::hypot(h2 / 2 + t_l2, h1 / 2 + t_l1);
  if (corner >= r - std::max(g_x, g_z))
    return fail(fmt::format(
        "the arms and layers do not fit in the bore: the lug corner at radius {:.3g} mm (from h1, h2, t_l1, t_l2) "
        "must lie inside the arm tips at radius {:.3g} mm (D/2 - max(g_x, g_z))",
        corner, r - std::max(g_x, g_z)));
  const double lh = bonded_length_horizontal(), lv = bonded_length_vertical();
  if (lh < min_bonded_length)
    return fail(fmt::format("the layer on the horizontal arm has a bonded length of {:.3g} mm (at least {:g} needed): "
                            "D too small, h1 + t_l1 or the relief radius r_c too large",
                            lh, min_bonded_length));
  if (lv < min_bonded_length)
    return fail(fmt::format("the layer on the vertical arm has a bonded length of {:.3g} mm (at least {:g} needed): "
                            "D too small, h2 + t_l2 or the relief radius r_c too large",
                            lv, min_bonded_length));
  return true;
}

}  // namespace solspace::rubber_mount
