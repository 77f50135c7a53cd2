#pragma once
// Motion laws of prescribed (driven) joints: the pose of the child body in
// the joint frame of its parent as a function of time, with its first and
// second time derivatives. A driven body has no degrees of freedom of its
// own, but its mass and inertia enter the dynamics through this motion.
#include <memory>

#include "solspace/mbs/geometry.hpp"

namespace solspace::mbs {

struct RelativeMotion {
  Vec2 position = Vec2::Zero();      // displacement of the joint (child side relative to parent side)
  Vec2 velocity = Vec2::Zero();
  Vec2 acceleration = Vec2::Zero();
  double angle = 0.0;                // rotation of the joint
  double angular_velocity = 0.0;
  double angular_acceleration = 0.0;
  Rotation rotation;                 // of `angle`: laws fill it, to spare the system a sine and cosine
};

// Scratch memory, one per Workspace and cache slot, for laws that drive
// several bodies of one mechanism from the same input (a crank and its
// rods): the first law evaluated at a time stores what the others reuse.
struct MotionCache {
  const void* owner = nullptr;  // the shared part of the laws that filled it
  double time = 0.0;
  double values[16] = {};
};

class MotionLaw {
 public:
  virtual ~MotionLaw() = default;
  // Fills every field of `out`, `rotation` consistent with `angle`. Must not
  // allocate: it is called inside the equations of motion.
  virtual void evaluate(double t, RelativeMotion& out) const = 0;
  // With a cache slot (Joint::motion_cache); laws without shared work ignore it.
  virtual void evaluate(double t, RelativeMotion& out, MotionCache& /*cache*/) const { evaluate(t, out); }
};

// Rotation at a constant rate about the joint point: angle = angle0 + rate * t.
class ConstantRotation final : public MotionLaw {
 public:
  ConstantRotation(double rate_rad_s, double angle0 = 0.0) : rate_(rate_rad_s), angle0_(angle0) {}
  void evaluate(double t, RelativeMotion& out) const override;

 private:
  double rate_;
  double angle0_;
};

// Translation along the joint frame's x axis: x = amplitude * sin(omega t + phase).
class HarmonicTranslation final : public MotionLaw {
 public:
  HarmonicTranslation(double amplitude, double omega, double phase = 0.0)
      : amplitude_(amplitude), omega_(omega), phase_(phase) {}
  void evaluate(double t, RelativeMotion& out) const override;

 private:
  double amplitude_;
  double omega_;
  double phase_;
};

}  // namespace solspace::mbs
