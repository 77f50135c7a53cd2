// The slider-crank drive: kinematic consistency and the harmonic content of
// the piston's stroke (paper eq. 1).
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "solspace/rammer/mechanism.hpp"

namespace solspace::rammer {
namespace {

std::shared_ptr<SliderCrankLaw::Geometry> geometry() {
  auto g = std::make_shared<SliderCrankLaw::Geometry>();
  g->radius = 0.025;
  g->rod_length = 0.1;
  g->rod_cog_fraction = 0.4;
  g->piston_cog_below_pin = 0.19;
  g->omega = 2 * mbs::kPi * 11.55;
  g->phase = 0.3;
  return g;
}

// The first harmonic of the piston's displacement is A sin(omega t) with A =
// the crank radius (eq. 1); the rod adds a second harmonic of about r^2 / (4 l).
TEST(SliderCrank, PistonStrokeFirstHarmonicIsTheCrankRadius) {
  auto g = geometry();
  g->phase = 0.0;
  const SliderCrankLaw piston(SliderCrankLaw::Part::piston, g);
  const int n = 4096;
  const double period = 2 * mbs::kPi / g->omega;
  double a1 = 0, b1 = 0, a2 = 0, b2 = 0;
  for (int i = 0; i < n; ++i) {
    const double t = period * i / n;
    const double u = piston.piston_displacement(t);
    const double ph = g->omega * t;
    a1 += u * std::sin(ph);
    b1 += u * std::cos(ph);
    a2 += u * std::sin(2 * ph);
    b2 += u * std::cos(2 * ph);
  }
  a1 *= 2.0 / n, b1 *= 2.0 / n, a2 *= 2.0 / n, b2 *= 2.0 / n;
  EXPECT_NEAR(a1, g->radius, 1e-12);
  EXPECT_NEAR(b1, 0.0, 1e-12);
  EXPECT_NEAR(std::hypot(a2, b2), g->radius * g->radius / (4 * g->rod_length), 0.03 * g->radius * g->radius / (4 * g->rod_length));
  EXPECT_NEAR(piston.piston_displacement(0.0), 0.0, 1e-15);
}

// Velocities and accelerations of every part are the derivatives of its pose,
// and the rod joins the crank pin to the piston pin at its length.
TEST(SliderCrank, PartsMoveConsistently) {
  auto g = geometry();
  const SliderCrankLaw crank(SliderCrankLaw::Part::crank, g), rod(SliderCrankLaw::Part::rod, g),
      piston(SliderCrankLaw::Part::piston, g);
  const double h = 1e-6;
  for (double t : {0.0, 0.013, 0.041, 0.07}) {
    for (const SliderCrankLaw* law : {&crank, &rod, &piston}) {
      mbs::RelativeMotion m0, mp, mm;
      law->evaluate(t, m0);
      law->evaluate(t + h, mp);
      law->evaluate(t - h, mm);
      EXPECT_NEAR(m0.velocity.x(), (mp.position.x() - mm.position.x()) / (2 * h), 1e-6);
      EXPECT_NEAR(m0.velocity.y(), (mp.position.y() - mm.position.y()) / (2 * h), 1e-6);
      EXPECT_NEAR(m0.angular_velocity, (mp.angle - mm.angle) / (2 * h), 1e-6);
      EXPECT_NEAR(m0.acceleration.x(), (mp.velocity.x() - mm.velocity.x()) / (2 * h), 1e-3);
      EXPECT_NEAR(m0.acceleration.y(), (mp.velocity.y() - mm.velocity.y()) / (2 * h), 1e-3);
      EXPECT_NEAR(m0.angular_acceleration, (mp.angular_velocity - mm.angular_velocity) / (2 * h), 1e-3);
      EXPECT_NEAR(m0.rotation.c, std::cos(m0.angle), 1e-12);
      EXPECT_NEAR(m0.rotation.s, std::sin(m0.angle), 1e-12);
    }
    // Rebuild the pins from the rod's pose: P = G + (1 - lambda) l e, Q = G - lambda l e.
    mbs::RelativeMotion r, p;
    rod.evaluate(t, r);
    piston.evaluate(t, p);
    const double beta = r.angle + mbs::kPi / 2;
    const mbs::Vec2 e(std::cos(beta), std::sin(beta));
    const mbs::Vec2 pin_q = r.position - g->rod_cog_fraction * g->rod_length * e;
    const mbs::Vec2 pin_p = r.position + (1 - g->rod_cog_fraction) * g->rod_length * e;
    const double psi = crank.crank_angle(t);
    EXPECT_NEAR(pin_p.x(), g->radius * std::cos(psi), 1e-12);
    EXPECT_NEAR(pin_p.y(), g->radius * std::sin(psi), 1e-12);
    EXPECT_NEAR(pin_q.x(), 0.0, 1e-12);  // on the main axis
    EXPECT_NEAR(pin_q.y(), p.position.y() + g->piston_cog_below_pin, 1e-12);
  }
}

TEST(SliderCrank, SharedCacheGivesTheSameMotion) {
  auto g = geometry();
  const SliderCrankLaw rod(SliderCrankLaw::Part::rod, g), piston(SliderCrankLaw::Part::piston, g);
  mbs::MotionCache cache;
  for (double t : {0.01, 0.02, 0.02, 0.05}) {
    mbs::RelativeMotion a, b, c, d;
    rod.evaluate(t, a);
    rod.evaluate(t, b, cache);
    piston.evaluate(t, c);
    piston.evaluate(t, d, cache);  // reuses what the rod stored
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.angular_acceleration, b.angular_acceleration);
    EXPECT_EQ(c.acceleration, d.acceleration);
  }
}

}  // namespace
}  // namespace solspace::rammer
