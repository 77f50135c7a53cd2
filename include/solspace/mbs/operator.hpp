#pragma once
// The operator's hand: springs and dampers in global x and z between a point
// of the machine (the holding point) and a hand anchor. The anchor starts
// where the handle stands when the run begins (initialize()) and then
//   - holds:    stays there;
//   - follows:  walks in x at the mean speed of a reference point (the
//               machine's base), updated once per period of a periodic run,
//               and makes up a share of its mean distance error per period,
//               so that the operator keeps his distance to the machine on
//               average; its height stays. Within a period the anchor moves
//               at constant speed, so the springs act with their full
//               stiffness at the excitation frequency;
//   - path:     follows prescribed offsets x(t), z(t) from the hold.
// A biodynamic hand-arm model (a chain of masses, springs and dampers) is
// built from bodies and bushings, with this element at its shoulder end.
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "solspace/mbs/motion.hpp"
#include "solspace/mbs/system.hpp"

namespace solspace::mbs {

enum class AnchorMotion { hold, follow, path };
std::string to_string(AnchorMotion m);
std::optional<AnchorMotion> anchor_motion_from_string(std::string_view name);
std::string anchor_motion_choices();

struct OperatorProperties {
  double stiffness_x = 0.0, damping_x = 0.0, stiffness_z = 0.0, damping_z = 0.0;  // N/m, N s/m
  AnchorMotion motion = AnchorMotion::hold;
  int reference_body = kGround;  // follow: the point whose mean speed the anchor takes
  Vec2 reference_point = Vec2::Zero();
  double follow_gain = 0.5;      // follow: share of the mean distance error made up per period
  std::shared_ptr<const TimeFunction> path_x, path_z;  // path: offsets from the hold (m); unset: 0
};

class Operator final : public ForceElement {
 public:
  // Auxiliary states: the anchor's x, its x speed, its height, the integral of
  // (reference x - anchor x) over the current period, the distance to keep,
  // and the reference point's x at the last period boundary. Only the anchor's
  // x has a rate; the others change in initialize() and end_of_period().
  enum Aux { anchor_x = 0, anchor_speed, anchor_z, distance_integral, hold_distance, reference_x, count };
  Operator(std::string name, int body, Vec2 point, OperatorProperties properties);

  int auxiliary_states() const override { return Aux::count; }
  void apply(const Kinematics& kin, std::span<const double> aux, Forces& forces,
             std::span<double> aux_rate) const override;
  double potential_energy(const Kinematics& kin, std::span<const double> aux) const override;
  void initialize(const Kinematics& kin, std::span<double> aux) const override;
  void end_of_period(const Kinematics& kin, std::span<double> aux, double period) const override;
  // follow: the hand's offset from the anchor (a position) and the anchor's speed (a rate).
  void periodic_values(const Kinematics& kin, std::span<const double> aux, std::vector<double>& positions,
                       std::vector<double>& rates) const override;

  // The force on the holding point.
  Vec2 force(const Kinematics& kin, std::span<const double> aux) const;
  const OperatorProperties& properties() const { return p_; }
  int body() const { return body_; }
  const Vec2& point() const { return point_; }

 private:
  int body_;
  Vec2 point_;
  OperatorProperties p_;
};

}  // namespace solspace::mbs
