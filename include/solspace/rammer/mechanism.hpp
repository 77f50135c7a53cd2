#pragma once
// The rammer's drive and operator as mbs elements.
//
// SliderCrankLaw: the crank gear turns at a constant rate about its shaft on
// the main axis; connection rod I joins the crank pin to the pin of
// connection rod II (the piston), which slides along the main axis. All three
// are driven relative to the rammer body; the law gives each one's pose in a
// frame at the crank shaft with the body's axes (x across, z up the axis).
// The piston's displacement is r sin(wt) + (sqrt(l^2 - r^2) - sqrt(l^2 - r^2
// cos^2 wt)): its first harmonic is exactly A sin(2 pi f t) of the paper's
// eq. (1) with A = r; the rod adds harmonics of relative size r / (4 l).
//
// OperatorHand: the dummy human of Table 4, springs and dampers in global x
// and z between the holding point and a hand anchor. The anchor's height
// stays where the hand took hold; it moves in x at a speed the simulation
// updates once per crank cycle so that it keeps its distance to a reference
// point on the machine's base (the sole): the operator walks along at the
// machine's mean speed. The springs act with their full stiffness at the
// blow frequency, and they hold the machine's pitch, because the anchor
// follows the base, not the handle.
#include <memory>

#include "solspace/mbs/system.hpp"

namespace solspace::rammer {

class SliderCrankLaw final : public mbs::MotionLaw {
 public:
  enum class Part { crank, rod, piston };
  struct Geometry {
    double radius = 0.0;           // m
    double rod_length = 0.0;       // m
    double rod_cog_fraction = 0.5; // from the piston pin towards the crank pin
    double piston_cog_below_pin = 0.0;
    double omega = 0.0;            // rad/s
    double phase = 0.0;            // rad, crank angle at t = 0
  };
  // The three parts of one mechanism share `geometry`; give their joints the
  // same motion cache slot and they compute the crank's state once per time.
  SliderCrankLaw(Part part, std::shared_ptr<const Geometry> geometry);
  void evaluate(double t, mbs::RelativeMotion& out) const override;
  void evaluate(double t, mbs::RelativeMotion& out, mbs::MotionCache& cache) const override;
  // The piston pin's displacement along the axis from its position at crank angle 0.
  double piston_displacement(double t) const;
  double crank_angle(double t) const { return g_->phase + g_->omega * t; }

 private:
  void compute(double t, double* v) const;  // the crank and piston-pin state shared by the parts
  void fill(const double* v, mbs::RelativeMotion& out) const;
  Part part_;
  std::shared_ptr<const Geometry> g_;
};

class OperatorHand final : public mbs::ForceElement {
 public:
  // Auxiliary states: anchor x, anchor x-speed, anchor height, and the
  // integral of (reference x - anchor x), from which the mean distance over a
  // cycle follows.
  enum Aux { anchor_x = 0, anchor_speed = 1, anchor_z = 2, distance_integral = 3, count = 4 };
  struct Properties {
    double stiffness_x = 0.0, damping_x = 0.0, stiffness_z = 0.0, damping_z = 0.0;
  };
  OperatorHand(std::string name, int body, mbs::Vec2 point, int reference_body, mbs::Vec2 reference_point,
               Properties properties);
  int auxiliary_states() const override { return Aux::count; }
  void apply(const mbs::Kinematics& kin, std::span<const double> aux, mbs::Forces& forces,
             std::span<double> aux_rate) const override;
  double potential_energy(const mbs::Kinematics& kin, std::span<const double> aux) const override;
  // The force on the holding point.
  mbs::Vec2 force(const mbs::Kinematics& kin, std::span<const double> aux) const;

 private:
  int body_;
  mbs::Vec2 point_;
  int reference_body_;
  mbs::Vec2 reference_point_;
  Properties p_;
};

}  // namespace solspace::rammer
