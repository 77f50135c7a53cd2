#include "solspace/mbs/motion.hpp"

#include <cmath>

namespace solspace::mbs {

void ConstantRotation::evaluate(double t, RelativeMotion& out) const {
  out.position.setZero();
  out.velocity.setZero();
  out.acceleration.setZero();
  out.angle = angle0_ + rate_ * t;
  out.angular_velocity = rate_;
  out.angular_acceleration = 0.0;
  out.rotation = Rotation(out.angle);
}

void HarmonicTranslation::evaluate(double t, RelativeMotion& out) const {
  const double ph = omega_ * t + phase_;
  const double s = std::sin(ph), c = std::cos(ph);
  out.position = {amplitude_ * s, 0.0};
  out.velocity = {amplitude_ * omega_ * c, 0.0};
  out.acceleration = {-amplitude_ * omega_ * omega_ * s, 0.0};
  out.angle = 0.0;
  out.angular_velocity = 0.0;
  out.angular_acceleration = 0.0;
  out.rotation = Rotation();
}

}  // namespace solspace::mbs
