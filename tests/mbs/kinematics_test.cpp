// Kinematics of the planar tree against finite differences of positions:
// velocities, Jacobians and bias accelerations must be the time derivatives
// of what compute_kinematics() returns for positions.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "solspace/mbs/elements.hpp"
#include "solspace/mbs/system.hpp"

namespace solspace::mbs {
namespace {

// A tree with every joint type: a free root, a revolute arm on it, a slider on
// the arm, a driven wheel on the root and a welded plate on the slider.
System make_tree() {
  System s;
  Joint root;
  root.type = JointType::free;
  root.parent_point = {0.1, 0.2};
  root.parent_angle = 0.3;
  root.child_point = {0.05, -0.02};
  root.child_angle = 0.1;
  const int a = s.add_body({"root", 3.0, 0.2}, root);

  Joint arm;
  arm.type = JointType::revolute;
  arm.parent = a;
  arm.parent_point = {0.3, 0.1};
  arm.parent_angle = -0.4;
  arm.child_point = {-0.2, 0.05};
  const int b = s.add_body({"arm", 1.0, 0.05}, arm);

  Joint slide;
  slide.type = JointType::prismatic;
  slide.parent = b;
  slide.parent_point = {0.1, 0.0};
  slide.parent_angle = 0.7;
  slide.child_point = {0.02, 0.03};
  slide.child_angle = -0.2;
  const int c = s.add_body({"slider", 0.5, 0.01}, slide);

  Joint wheel;
  wheel.type = JointType::prescribed;
  wheel.parent = a;
  wheel.parent_point = {-0.1, 0.1};
  wheel.child_point = {0.01, 0.0};
  wheel.motion = std::make_shared<HarmonicTranslation>(0.05, 7.0, 0.3);
  s.add_body({"wheel", 0.7, 0.02}, wheel);

  Joint spinner;
  spinner.type = JointType::prescribed;
  spinner.parent = b;
  spinner.parent_point = {0.2, -0.1};
  spinner.child_point = {0.03, 0.01};
  spinner.motion = std::make_shared<ConstantRotation>(9.0, 0.2);
  s.add_body({"spinner", 0.2, 0.003}, spinner);

  Joint weld;
  weld.type = JointType::weld;
  weld.parent = c;
  weld.parent_point = {0.0, -0.1};
  weld.parent_angle = 0.5;
  s.add_body({"plate", 0.4, 0.01}, weld);
  return s;
}

struct Snapshot {
  std::vector<Vec2> r;
  std::vector<double> angle;
};

Snapshot positions(const System& s, Workspace& ws, double t, const std::vector<double>& y) {
  s.compute_kinematics(t, y, ws);
  Snapshot out;
  for (int i = 0; i < s.bodies(); ++i) {
    out.r.push_back(ws.kinematics.body(i).position);
    out.angle.push_back(ws.kinematics.body(i).angle);
  }
  return out;
}

TEST(MbsKinematics, VelocitiesAndAccelerationsAreDerivativesOfPositions) {
  const System s = make_tree();
  ASSERT_EQ(s.coordinates(), 5);
  Workspace ws = s.make_workspace();
  const int n = s.coordinates();
  const std::vector<double> q0 = {0.2, -0.1, 0.4, 0.6, 0.03};
  const std::vector<double> u0 = {0.5, -0.3, 1.2, -2.0, 0.4};
  const std::vector<double> a0 = {1.0, 2.0, -3.0, 0.5, -1.5};
  const double t0 = 0.37;
  // q(t) = q0 + u0 (t - t0) + a0 (t - t0)^2 / 2, u = dq/dt.
  auto state_at = [&](double t) {
    std::vector<double> y(static_cast<std::size_t>(2 * n));
    const double d = t - t0;
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      y[i] = q0[i] + u0[i] * d + 0.5 * a0[i] * d * d;
      y[static_cast<std::size_t>(n) + i] = u0[i] + a0[i] * d;
    }
    return y;
  };
  const double h = 1e-5;
  const Snapshot plus = positions(s, ws, t0 + h, state_at(t0 + h));
  const Snapshot minus = positions(s, ws, t0 - h, state_at(t0 - h));
  const Snapshot mid = positions(s, ws, t0, state_at(t0));

  s.compute_kinematics(t0, state_at(t0), ws);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCoordinates, 1> qdd(n);
  for (int k = 0; k < n; ++k) qdd(k) = a0[static_cast<std::size_t>(k)];
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCoordinates, 1> u(n);
  for (int k = 0; k < n; ++k) u(k) = u0[static_cast<std::size_t>(k)];

  for (int i = 0; i < s.bodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const BodyState& b = ws.kinematics.body(i);
    const Vec2 v_fd = (plus.r[ui] - minus.r[ui]) / (2 * h);
    const double w_fd = (plus.angle[ui] - minus.angle[ui]) / (2 * h);
    const Vec2 a_fd = (plus.r[ui] - 2 * mid.r[ui] + minus.r[ui]) / (h * h);
    const double alpha_fd = (plus.angle[ui] - 2 * mid.angle[ui] + minus.angle[ui]) / (h * h);
    EXPECT_NEAR(b.velocity.x(), v_fd.x(), 1e-7) << s.body(i).name;
    EXPECT_NEAR(b.velocity.y(), v_fd.y(), 1e-7) << s.body(i).name;
    EXPECT_NEAR(b.angular_velocity, w_fd, 1e-7) << s.body(i).name;
    const Eigen::Vector3d acc = b.jacobian * qdd + b.bias;
    EXPECT_NEAR(acc.x(), a_fd.x(), 2e-3) << s.body(i).name;
    EXPECT_NEAR(acc.y(), a_fd.y(), 2e-3) << s.body(i).name;
    EXPECT_NEAR(acc.z(), alpha_fd, 2e-3) << s.body(i).name;
    // The Jacobian's part of the velocity plus the driven part is the velocity:
    // check it on the bodies without drives (root, arm, slider, plate).
    if (s.joint(i).type != JointType::prescribed && i != 3 && i != 4) {
      const Eigen::Vector3d v = b.jacobian * u;
      EXPECT_NEAR(v.x(), b.velocity.x(), 1e-12);
      EXPECT_NEAR(v.y(), b.velocity.y(), 1e-12);
      EXPECT_NEAR(v.z(), b.angular_velocity, 1e-12);
    }
  }
}

TEST(MbsKinematics, PointVelocityIsDerivativeOfPointPosition) {
  const System s = make_tree();
  Workspace ws = s.make_workspace();
  std::vector<double> y = {0.1, 0.2, 0.3, -0.5, 0.02, 1.0, -1.0, 2.0, 3.0, -0.5};
  const Vec2 local(0.13, -0.07);
  const double h = 1e-6;
  auto pos = [&](double t) {
    std::vector<double> yy = y;
    for (int k = 0; k < 5; ++k) yy[static_cast<std::size_t>(k)] += y[static_cast<std::size_t>(5 + k)] * t;
    s.compute_kinematics(t, yy, ws);
    return ws.kinematics.point_position(4, local);
  };
  const Vec2 fd = (pos(h) - pos(-h)) / (2 * h);
  s.compute_kinematics(0.0, y, ws);
  const Vec2 v = ws.kinematics.point_velocity(4, local);
  EXPECT_NEAR(v.x(), fd.x(), 1e-7);
  EXPECT_NEAR(v.y(), fd.y(), 1e-7);
}

// A workspace is plain scratch memory: moved or copied, it gives the same result.
TEST(MbsSystem, MovedWorkspaceGivesTheSameDerivatives) {
  System s = make_tree();
  s.add_force(std::make_shared<SpringDamper>("spring", kGround, Vec2(1.0, 1.0), 2, Vec2::Zero(),
                                             SpringDamperProperties{500.0, 3.0, 0.5, 0.0}));
  std::vector<double> y = {0.1, 0.2, 0.3, -0.5, 0.02, 1.0, -1.0, 2.0, 3.0, -0.5};
  std::vector<double> a(y.size()), b(y.size());
  Workspace fresh = s.make_workspace();
  ASSERT_TRUE(s.derivatives(0.1, y, a, fresh));
  Workspace source = s.make_workspace();
  Workspace moved = std::move(source);
  std::vector<Workspace> many;
  many.push_back(std::move(moved));
  many.resize(4);  // reallocation moves it again
  many[1] = s.make_workspace();
  ASSERT_TRUE(s.derivatives(0.1, y, b, many[0]));
  EXPECT_EQ(a, b);
}

TEST(MbsSystem, RejectsInvalidBodiesAndJoints) {
  System s;
  EXPECT_THROW(s.add_body({"massless", 0.0, 1.0}, Joint{}), std::invalid_argument);
  EXPECT_THROW(s.add_body({"nan", std::nan(""), 1.0}, Joint{}), std::invalid_argument);
  Joint orphan;
  orphan.parent = 3;
  EXPECT_THROW(s.add_body({"orphan", 1.0, 1.0}, orphan), std::invalid_argument);
  Joint driven;
  driven.type = JointType::prescribed;
  EXPECT_THROW(s.add_body({"no law", 1.0, 1.0}, driven), std::invalid_argument);
}

TEST(MbsElements, StepIsAdamsCubicStep) {
  EXPECT_EQ(step(-1.0, 0.0, 2.0, 1.0, 5.0), 2.0);
  EXPECT_EQ(step(2.0, 0.0, 2.0, 1.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(step(0.5, 0.0, 2.0, 1.0, 5.0), 3.5);
  // zero slope at both ends, monotone in between
  const double h = 1e-6;
  EXPECT_NEAR((step(h, 0.0, 0.0, 1.0, 1.0) - step(0.0, 0.0, 0.0, 1.0, 1.0)) / h, 0.0, 1e-5);
  EXPECT_NEAR((step(1.0, 0.0, 0.0, 1.0, 1.0) - step(1.0 - h, 0.0, 0.0, 1.0, 1.0)) / h, 0.0, 1e-5);
  double last = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double v = step(i / 100.0, 0.0, 0.0, 1.0, 1.0);
    EXPECT_GE(v, last);
    last = v;
  }
}

}  // namespace
}  // namespace solspace::mbs
