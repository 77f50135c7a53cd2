#include "solspace/rammer/mechanism.hpp"

#include <cmath>
#include <stdexcept>

namespace solspace::rammer {

using mbs::Vec2;

SliderCrankLaw::SliderCrankLaw(Part part, std::shared_ptr<const Geometry> geometry) : part_(part), g_(std::move(geometry)) {
  if (!g_ || !(g_->rod_length > g_->radius && g_->radius >= 0.0))
    throw std::invalid_argument("slider-crank: the rod must be longer than the crank radius");
}

double SliderCrankLaw::piston_displacement(double t) const {
  const double psi = crank_angle(t);
  const double r = g_->radius, l = g_->rod_length, c0 = std::cos(g_->phase);
  const double w = r * std::cos(psi);
  return r * std::sin(psi) - std::sqrt(l * l - w * w) + std::sqrt(l * l - r * r * c0 * c0) - r * std::sin(g_->phase);
}

// v = {psi, sin, cos, w, w', w'', h, h', h'', qz, qz', qz''}: crank pin
// P = r (cos psi, sin psi), piston pin Q = (0, r sin psi - h) with
// h = sqrt(l^2 - w^2), w = r cos psi, in a frame at the crank shaft.
void SliderCrankLaw::compute(double t, double* v) const {
  const double r = g_->radius, l = g_->rod_length, om = g_->omega;
  const double psi = crank_angle(t);
  const double s = std::sin(psi), c = std::cos(psi);
  const double w = r * c, wd = -r * om * s, wdd = -om * om * w;
  const double h = std::sqrt(l * l - w * w);
  const double hd = -w * wd / h;
  const double hdd = -(wd * wd + w * wdd + hd * hd) / h;
  v[0] = psi, v[1] = s, v[2] = c, v[3] = w, v[4] = wd, v[5] = wdd, v[6] = h, v[7] = hd, v[8] = hdd;
  v[9] = r * s - h, v[10] = r * om * c - hd, v[11] = -r * om * om * s - hdd;
}

void SliderCrankLaw::fill(const double* v, mbs::RelativeMotion& out) const {
  const double psi = v[0], s = v[1], c = v[2], w = v[3], wd = v[4], wdd = v[5], h = v[6], hd = v[7], hdd = v[8];
  const double qz = v[9], qzd = v[10], qzdd = v[11];
  switch (part_) {
    case Part::crank:
      out.position.setZero();
      out.velocity.setZero();
      out.acceleration.setZero();
      out.angle = psi;
      out.angular_velocity = g_->omega;
      out.angular_acceleration = 0.0;
      out.rotation.c = c;
      out.rotation.s = s;
      return;
    case Part::piston:
      out.position = {0.0, qz - g_->piston_cog_below_pin};
      out.velocity = {0.0, qzd};
      out.acceleration = {0.0, qzdd};
      out.angle = 0.0;
      out.angular_velocity = 0.0;
      out.angular_acceleration = 0.0;
      out.rotation = mbs::Rotation();
      return;
    case Part::rod: {
      // Rod I: centre of gravity at Q + lambda (P - Q), angle of Q->P from the x axis minus 90 degrees.
      const double l = g_->rod_length, lam = g_->rod_cog_fraction;
      out.position = {lam * w, qz + lam * h};
      out.velocity = {lam * wd, qzd + lam * hd};
      out.acceleration = {lam * wdd, qzdd + lam * hdd};
      out.angle = std::atan2(h, w) - mbs::kPi / 2;
      out.angular_velocity = (w * hd - h * wd) / (l * l);
      out.angular_acceleration = (w * hdd - h * wdd) / (l * l);
      out.rotation.c = h / l;  // cos(beta - 90 deg) = sin(beta)
      out.rotation.s = -w / l;
      return;
    }
  }
}

void SliderCrankLaw::evaluate(double t, mbs::RelativeMotion& out) const {
  double v[12];
  compute(t, v);
  fill(v, out);
}

void SliderCrankLaw::evaluate(double t, mbs::RelativeMotion& out, mbs::MotionCache& cache) const {
  if (cache.owner != g_.get() || cache.time != t) {
    compute(t, cache.values);
    cache.owner = g_.get();
    cache.time = t;
  }
  fill(cache.values, out);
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
