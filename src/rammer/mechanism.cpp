#include "solspace/rammer/mechanism.hpp"

#include <cmath>
#include <stdexcept>

namespace solspace::rammer {

using mbs::Vec2;

SliderCrankLaw::SliderCrankLaw(Part part, Geometry geometry) : part_(part), g_(geometry) {
  if (!(g_.rod_length > g_.radius && g_.radius >= 0.0))
    throw std::invalid_argument("slider-crank: the rod must be longer than the crank radius");
}

double SliderCrankLaw::piston_displacement(double t) const {
  const double psi = crank_angle(t);
  const double r = g_.radius, l = g_.rod_length;
  const double w = r * std::cos(psi);
  return r * std::sin(psi) - std::sqrt(l * l - w * w) + std::sqrt(l * l - r * r * std::cos(g_.phase) * std::cos(g_.phase)) -
         r * std::sin(g_.phase);
}

void SliderCrankLaw::evaluate(double t, mbs::RelativeMotion& out) const {
  const double psi = crank_angle(t);
  const double w_rate = g_.omega;
  if (part_ == Part::crank) {
    out.position.setZero();
    out.velocity.setZero();
    out.acceleration.setZero();
    out.angle = psi;
    out.angular_velocity = w_rate;
    out.angular_acceleration = 0.0;
    out.rotation = mbs::Rotation(psi);
    return;
  }
  const double r = g_.radius, l = g_.rod_length, om = g_.omega;
  const double s = std::sin(psi), c = std::cos(psi);
  // Crank pin P = r (cos psi, sin psi); piston pin Q = (0, r sin psi - h) with h = sqrt(l^2 - w^2), w = r cos psi.
  const double w = r * c, wd = -r * om * s, wdd = -om * om * w;
  const double h = std::sqrt(l * l - w * w);
  const double hd = -w * wd / h;
  const double hdd = -(wd * wd + w * wdd + hd * hd) / h;
  const double qz = r * s - h, qzd = r * om * c - hd, qzdd = -r * om * om * s - hdd;
  if (part_ == Part::piston) {
    out.position = {0.0, qz - g_.piston_cog_below_pin};
    out.velocity = {0.0, qzd};
    out.acceleration = {0.0, qzdd};
    out.angle = 0.0;
    out.angular_velocity = 0.0;
    out.angular_acceleration = 0.0;
    out.rotation = mbs::Rotation();
    return;
  }
  // Rod I: centre of gravity at Q + lambda (P - Q), angle of Q->P from the x axis (minus 90 degrees).
  const double lam = g_.rod_cog_fraction;
  out.position = {lam * w, qz + lam * h};
  out.velocity = {lam * wd, qzd + lam * hd};
  out.acceleration = {lam * wdd, qzdd + lam * hdd};
  out.angle = std::atan2(h, w) - mbs::kPi / 2;
  out.rotation.c = h / l;  // cos(beta - 90 deg) = sin(beta)
  out.rotation.s = -w / l;
  out.angular_velocity = (w * hd - h * wd) / (l * l);
  out.angular_acceleration = (w * hdd - h * wdd) / (l * l);
}

OperatorHand::OperatorHand(std::string name, int body, Vec2 point, int reference_body, Vec2 reference_point,
                           Properties properties)
    : ForceElement(std::move(name)), body_(body), point_(std::move(point)), reference_body_(reference_body),
      reference_point_(std::move(reference_point)), p_(properties) {}

Vec2 OperatorHand::force(const mbs::Kinematics& kin, std::span<const double> aux) const {
  const Vec2 r = kin.point_position(body_, point_);
  const Vec2 v = kin.point_velocity(body_, point_);
  return {-p_.stiffness_x * (r.x() - aux[anchor_x]) - p_.damping_x * (v.x() - aux[anchor_speed]),
          -p_.stiffness_z * (r.y() - aux[anchor_z]) - p_.damping_z * v.y()};
}

void OperatorHand::apply(const mbs::Kinematics& kin, std::span<const double> aux, mbs::Forces& forces,
                         std::span<double> aux_rate) const {
  const Vec2 r = kin.point_position(body_, point_);
  forces.add_force(body_, r, force(kin, aux));
  aux_rate[anchor_x] = aux[anchor_speed];
  aux_rate[anchor_speed] = 0.0;
  aux_rate[anchor_z] = 0.0;
  aux_rate[distance_integral] = kin.point_position(reference_body_, reference_point_).x() - aux[anchor_x];
}

double OperatorHand::potential_energy(const mbs::Kinematics& kin, std::span<const double> aux) const {
  const Vec2 r = kin.point_position(body_, point_);
  const double dx = r.x() - aux[anchor_x], dz = r.y() - aux[anchor_z];
  return 0.5 * (p_.stiffness_x * dx * dx + p_.stiffness_z * dz * dz);
}

}  // namespace solspace::rammer
