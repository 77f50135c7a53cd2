// The right-hand side of the equations of motion must not touch the heap:
// it runs millions of times per solution space. Global operator new is
// replaced here by a counting one (this test is its own executable).
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include <gtest/gtest.h>

#include "solspace/mbs/elements.hpp"
#include "solspace/mbs/integrator.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The replaced operator new allocates with malloc, so free is the matching
// release; GCC 12 cannot see that through the replacement and warns.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace solspace::mbs {
namespace {

TEST(MbsAllocation, DerivativesAndIntegratorStepsDoNotAllocate) {
  System sys;
  Joint free;
  free.type = JointType::free;
  const int a = sys.add_body({"a", 5.0, 0.2}, free);
  Joint drive;
  drive.type = JointType::prescribed;
  drive.parent = a;
  drive.motion = std::make_shared<HarmonicTranslation>(0.01, 70.0);
  sys.add_body({"driven", 1.0, 0.01}, drive);
  Joint top;
  top.type = JointType::free;
  top.parent = a;
  top.parent_point = {0.0, 0.2};
  const int b = sys.add_body({"b", 2.0, 0.05}, top);
  BushingProperties bp;
  bp.stiffness_x = bp.stiffness_z = 1e5;
  bp.stiffness_rotation = 100;
  bp.damping_x = bp.damping_z = 50;
  sys.add_force(std::make_shared<Bushing>("mount", a, Vec2(0.0, 0.2), b, Vec2::Zero(), bp));
  ImpactProperties ip;
  ip.stiffness = 1e9;
  ip.exponent = 2.0;
  ip.max_damping = 1e3;
  ip.penetration_depth = 1e-4;
  ip.friction_coefficient = 0.5;
  ip.friction_velocity = 0.01;
  sys.add_force(std::make_shared<ImpactContact>("foot", a, Vec2(0.0, -0.1), ip));
  sys.add_force(std::make_shared<SpringDamper>("tether", kGround, Vec2(0.5, 0.5), b, Vec2::Zero(),
                                               SpringDamperProperties{100, 5, 0.3, 0}));
  State s = sys.make_state();
  s.q()[1] = 0.099;
  Workspace ws = sys.make_workspace();
  std::vector<double> dydt(s.y.size());
  const long before = allocations.load();
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sys.derivatives(0.001 * i, s.y, dydt, ws));
  EXPECT_EQ(allocations.load() - before, 0);

  Integrator integ(sys, IntegratorOptions{});
  ASSERT_TRUE(integ.start(s).ok());
  ASSERT_TRUE(integ.advance_to(0.01).ok());  // warm up (odeint sizes its buffers)
  std::vector<double> y(s.y.size());
  const long mid = allocations.load();
  ASSERT_TRUE(integ
                  .advance_to(0.2,
                              [&](double t0, double t1) {
                                integ.interpolate(0.5 * (t0 + t1), y);
                                return true;
                              })
                  .ok());
  EXPECT_EQ(allocations.load() - mid, 0);
}

}  // namespace
}  // namespace solspace::mbs
