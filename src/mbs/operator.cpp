#include "solspace/mbs/operator.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"

namespace solspace::mbs {

namespace {
constexpr EnumName<AnchorMotion> kAnchorMotions[] = {
    {AnchorMotion::hold, "hold"}, {AnchorMotion::follow, "follow"}, {AnchorMotion::path, "path"}};
}  // namespace

std::string to_string(AnchorMotion m) { return std::string(name_of(kAnchorMotions, m)); }
std::optional<AnchorMotion> anchor_motion_from_string(std::string_view name) { return value_of(kAnchorMotions, name); }
std::string anchor_motion_choices() { return enum_choices(kAnchorMotions); }

Operator::Operator(std::string name, int body, Vec2 point, OperatorProperties properties)
    : ForceElement(std::move(name)), body_(body), point_(std::move(point)), p_(std::move(properties)) {
  auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!(ok(p_.stiffness_x) && ok(p_.stiffness_z) && ok(p_.damping_x) && ok(p_.damping_z)))
    throw std::invalid_argument(fmt::format("mbs: {}: stiffness and damping must be finite and >= 0", this->name()));
  if (!std::isfinite(p_.follow_gain) || p_.follow_gain < 0.0 || p_.follow_gain > 2.0)
    throw std::invalid_argument(fmt::format("mbs: {}: the follow gain must be in [0, 2]", this->name()));
  if (body_ == kGround) throw std::invalid_argument(fmt::format("mbs: {}: the hand must hold a body", this->name()));
}

Vec2 Operator::force(const Kinematics& kin, std::span<const double> aux) const {
  const Vec2 r = kin.point_position(body_, point_);
  const Vec2 v = kin.point_velocity(body_, point_);
  double ax = aux[anchor_x], az = aux[anchor_z], vx = aux[anchor_speed], vz = 0.0;
  if (p_.motion == AnchorMotion::path) {
    if (p_.path_x) {
      const TimeDerivatives d = differentiate(*p_.path_x, kin.time());
      ax += d.value;
      vx = d.rate;
    }
    if (p_.path_z) {
      const TimeDerivatives d = differentiate(*p_.path_z, kin.time());
      az += d.value;
      vz = d.rate;
    }
  }
  if (kin.drives_frozen()) vx = vz = 0.0;  // a locked mechanism (statics): the anchor stands where it is at t
  return {-p_.stiffness_x * (r.x() - ax) - p_.damping_x * (v.x() - vx),
          -p_.stiffness_z * (r.y() - az) - p_.damping_z * (v.y() - vz)};
}

void Operator::apply(const Kinematics& kin, std::span<const double> aux, Forces& forces,
                     std::span<double> aux_rate) const {
  const Vec2 r = kin.point_position(body_, point_);
  forces.add_force(body_, r, force(kin, aux));
  for (double& rate : aux_rate) rate = 0.0;
  aux_rate[anchor_x] = aux[anchor_speed];
  if (p_.motion == AnchorMotion::follow)
    aux_rate[distance_integral] = kin.point_position(p_.reference_body, p_.reference_point).x() - aux[anchor_x];
}

double Operator::potential_energy(const Kinematics& kin, std::span<const double> aux) const {
  const Vec2 r = kin.point_position(body_, point_);
  const double dx = r.x() - aux[anchor_x], dz = r.y() - aux[anchor_z];
  return 0.5 * (p_.stiffness_x * dx * dx + p_.stiffness_z * dz * dz);
}

void Operator::initialize(const Kinematics& kin, std::span<double> aux) const {
  const Vec2 handle = kin.point_position(body_, point_);
  const double ref = kin.point_position(p_.reference_body, p_.reference_point).x();
  aux[anchor_x] = handle.x();
  aux[anchor_z] = handle.y();
  aux[anchor_speed] = 0.0;
  aux[distance_integral] = 0.0;
  aux[hold_distance] = ref - handle.x();
  aux[reference_x] = ref;
}

void Operator::end_of_period(const Kinematics& kin, std::span<double> aux, double period) const {
  if (p_.motion != AnchorMotion::follow) return;
  const double ref = kin.point_position(p_.reference_body, p_.reference_point).x();
  const double distance_error = aux[distance_integral] / period - aux[hold_distance];
  aux[anchor_speed] = (ref - aux[reference_x]) / period + p_.follow_gain * distance_error / period;
  aux[distance_integral] = 0.0;
  aux[reference_x] = ref;
}

void Operator::periodic_values(const Kinematics& kin, std::span<const double> aux, std::vector<double>& positions,
                               std::vector<double>& rates) const {
  if (p_.motion != AnchorMotion::follow) return;
  positions.push_back(kin.point_position(body_, point_).x() - aux[anchor_x]);
  rates.push_back(aux[anchor_speed]);
}

}  // namespace solspace::mbs
