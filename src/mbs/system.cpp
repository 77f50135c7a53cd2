#include "solspace/mbs/system.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <fmt/format.h>

namespace solspace::mbs {

std::string to_string(JointType type) {
  switch (type) {
    case JointType::free: return "free";
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::prescribed: return "prescribed";
    case JointType::weld: return "weld";
  }
  return "?";
}

int coordinate_count(JointType type) {
  switch (type) {
    case JointType::free: return 3;
    case JointType::revolute:
    case JointType::prismatic: return 1;
    case JointType::prescribed:
    case JointType::weld: return 0;
  }
  return 0;
}

Vec2 Kinematics::point_position(int body, const Vec2& local) const {
  if (body == kGround) return local;
  const BodyState& b = bodies_[static_cast<std::size_t>(body)];
  return b.position + b.rotation * local;
}

Vec2 Kinematics::point_velocity(int body, const Vec2& local) const {
  if (body == kGround) return Vec2::Zero();
  const BodyState& b = bodies_[static_cast<std::size_t>(body)];
  return b.velocity + b.angular_velocity * perp(b.rotation * local);
}

void Forces::add_force(int body, const Vec2& point, const Vec2& force) {
  if (body == kGround) return;
  const Vec2 lever = point - kinematics_->body(body).position;
  Eigen::Vector3d& w = wrench_[static_cast<std::size_t>(body)];
  w.x() += force.x();
  w.y() += force.y();
  w.z() += cross(lever, force);
}

void Forces::add_torque(int body, double torque) {
  if (body == kGround) return;
  wrench_[static_cast<std::size_t>(body)].z() += torque;
}

void Forces::clear() {
  for (auto& w : wrench_) w.setZero();
}

int System::add_body(Body body, Joint joint) {
  if (!(body.mass > 0.0) || !(body.inertia > 0.0) || !std::isfinite(body.mass) || !std::isfinite(body.inertia))
    throw std::invalid_argument(fmt::format("mbs: body '{}' needs a positive, finite mass and inertia", body.name));
  if (joint.parent < kGround || joint.parent >= bodies())
    throw std::invalid_argument(fmt::format("mbs: body '{}' refers to parent {}, which does not exist yet", body.name,
                                            joint.parent));
  if (joint.type == JointType::prescribed && !joint.motion)
    throw std::invalid_argument(fmt::format("mbs: body '{}' has a prescribed joint without a motion law", body.name));
  const int dofs = coordinate_count(joint.type);
  if (coordinates_ + dofs > kMaxCoordinates)
    throw std::invalid_argument(fmt::format("mbs: more than {} coordinates", kMaxCoordinates));
  offsets_.push_back(coordinates_);
  coordinates_ += dofs;
  bodies_.push_back(std::move(body));
  joints_.push_back(std::move(joint));
  return bodies() - 1;
}

int System::add_force(std::shared_ptr<const ForceElement> element) {
  if (!element) throw std::invalid_argument("mbs: null force element");
  aux_offsets_.push_back(auxiliary_);
  auxiliary_ += element->auxiliary_states();
  elements_.push_back(std::move(element));
  return static_cast<int>(elements_.size()) - 1;
}

int System::find_body(const std::string& name) const {
  for (int i = 0; i < bodies(); ++i)
    if (bodies_[static_cast<std::size_t>(i)].name == name) return i;
  return -2;
}

std::string System::coordinate_name(int k) const {
  for (int i = 0; i < bodies(); ++i) {
    const int off = offsets_[static_cast<std::size_t>(i)];
    const JointType type = joints_[static_cast<std::size_t>(i)].type;
    const int dofs = coordinate_count(type);
    if (k >= off && k < off + dofs) {
      const auto& name = bodies_[static_cast<std::size_t>(i)].name;
      if (type == JointType::free) {
        static const char* parts[] = {"x", "z", "angle"};
        return fmt::format("{}.{}", name, parts[k - off]);
      }
      return fmt::format("{}.{}", name, type == JointType::revolute ? "angle" : "slide");
    }
  }
  return fmt::format("q{}", k);
}

State System::make_state(double time) const {
  State s;
  s.time = time;
  s.n = coordinates_;
  s.m = auxiliary_;
  s.y.assign(static_cast<std::size_t>(state_size()), 0.0);
  return s;
}

Workspace System::make_workspace() const {
  Workspace ws;
  ws.kinematics.bodies_.resize(bodies_.size());
  for (auto& b : ws.kinematics.bodies_) b.jacobian.setZero(3, coordinates_);
  ws.forces.kinematics_ = &ws.kinematics;
  ws.forces.wrench_.assign(bodies_.size(), Eigen::Vector3d::Zero());
  ws.mass.setZero(coordinates_, coordinates_);
  ws.generalized_force.setZero(coordinates_);
  ws.acceleration.setZero(coordinates_);
  ws.motions.resize(bodies_.size());
  ws.aux_scratch.assign(static_cast<std::size_t>(auxiliary_), 0.0);
  return ws;
}

void System::joint_motion(int body, double t, std::span<const double> q, std::span<const double> u, bool frozen,
                          RelativeMotion& m) const {
  const Joint& j = joints_[static_cast<std::size_t>(body)];
  const auto k = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(body)]);
  m.acceleration.setZero();
  m.angular_acceleration = 0.0;
  switch (j.type) {
    case JointType::free:
      m.position = {q[k], q[k + 1]};
      m.velocity = {u[k], u[k + 1]};
      m.angle = q[k + 2];
      m.angular_velocity = u[k + 2];
      break;
    case JointType::revolute:
      m.position.setZero();
      m.velocity.setZero();
      m.angle = q[k];
      m.angular_velocity = u[k];
      break;
    case JointType::prismatic:
      m.position = {q[k], 0.0};
      m.velocity = {u[k], 0.0};
      m.angle = 0.0;
      m.angular_velocity = 0.0;
      break;
    case JointType::prescribed:
      j.motion->evaluate(t, m);
      if (frozen) {
        m.velocity.setZero();
        m.acceleration.setZero();
        m.angular_velocity = 0.0;
        m.angular_acceleration = 0.0;
      }
      break;
    case JointType::weld:
      m = RelativeMotion{};
      break;
  }
}

void System::compute_kinematics(double t, std::span<const double> y, Workspace& ws, bool frozen_drives) const {
  const int n = coordinates_;
  const std::span<const double> q = y.first(static_cast<std::size_t>(n));
  const std::span<const double> u = y.subspan(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
  Kinematics& kin = ws.kinematics;
  kin.time_ = t;
  kin.frozen_ = frozen_drives;
  static const BodyState ground = [] {
    BodyState g;
    g.jacobian.setZero(3, 0);
    return g;
  }();

  for (int i = 0; i < bodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Joint& j = joints_[ui];
    RelativeMotion& m = ws.motions[ui];
    joint_motion(i, t, q, u, frozen_drives, m);
    const bool on_ground = j.parent == kGround;
    const BodyState& p = on_ground ? ground : kin.bodies_[static_cast<std::size_t>(j.parent)];
    BodyState& b = kin.bodies_[ui];

    const Rotation joint_rot(j.parent_angle);
    const Rotation rpj = p.rotation * joint_rot;  // joint frame -> global
    const Vec2 rho = p.rotation * (j.parent_point + joint_rot * m.position);  // parent origin -> child joint point
    b.angle = p.angle + j.parent_angle + m.angle - j.child_angle;
    b.rotation = Rotation(b.angle);
    const Vec2 sigma = b.rotation * j.child_point;  // child origin -> child joint point
    b.position = p.position + rho - sigma;

    const Vec2 rel_velocity = rpj * m.velocity;
    b.angular_velocity = p.angular_velocity + m.angular_velocity;
    b.velocity = p.velocity + p.angular_velocity * perp(rho) + rel_velocity - b.angular_velocity * perp(sigma);

    // Jacobian: the parent's, carried over the lever rho, plus the joint's own columns.
    if (on_ground) {
      b.jacobian.setZero(3, n);
    } else {
      const Vec2 pr = perp(rho);
      b.jacobian.row(0) = p.jacobian.row(0) + pr.x() * p.jacobian.row(2);
      b.jacobian.row(1) = p.jacobian.row(1) + pr.y() * p.jacobian.row(2);
      b.jacobian.row(2) = p.jacobian.row(2);
    }
    const int k = offsets_[ui];
    switch (j.type) {
      case JointType::free: {
        const Vec2 ex = rpj * Vec2(1.0, 0.0);
        const Vec2 ez = rpj * Vec2(0.0, 1.0);
        b.jacobian(0, k) += ex.x();
        b.jacobian(1, k) += ex.y();
        b.jacobian(0, k + 1) += ez.x();
        b.jacobian(1, k + 1) += ez.y();
        b.jacobian(2, k + 2) += 1.0;
        break;
      }
      case JointType::revolute: b.jacobian(2, k) += 1.0; break;
      case JointType::prismatic: {
        const Vec2 ex = rpj * Vec2(1.0, 0.0);
        b.jacobian(0, k) += ex.x();
        b.jacobian(1, k) += ex.y();
        break;
      }
      case JointType::prescribed:
      case JointType::weld: break;
    }
    // The child's own rotation carries its joint point: v -= omega_c perp(sigma).
    const Vec2 ps = perp(sigma);
    b.jacobian.row(0) -= ps.x() * b.jacobian.row(2);
    b.jacobian.row(1) -= ps.y() * b.jacobian.row(2);

    // Bias acceleration (the acceleration at q'' = 0): centripetal, Coriolis and driven terms.
    const double wp = p.angular_velocity;
    const double wc = b.angular_velocity;
    const double alpha_c = p.bias.z() + m.angular_acceleration;
    const Vec2 ap = p.bias.head<2>();
    const Vec2 a = ap + p.bias.z() * perp(rho) - wp * wp * rho + 2.0 * wp * perp(rel_velocity) +
                   rpj * m.acceleration - alpha_c * ps + wc * wc * sigma;
    b.bias = {a.x(), a.y(), alpha_c};
  }
}

void System::compute_forces(std::span<const double> y, Workspace& ws, std::span<double> aux_rate) const {
  Forces& f = ws.forces;
  for (int i = 0; i < bodies(); ++i) {
    const double m = bodies_[static_cast<std::size_t>(i)].mass;
    f.wrench_[static_cast<std::size_t>(i)] = {m * gravity_.x(), m * gravity_.y(), 0.0};
  }
  const auto aux_start = static_cast<std::size_t>(2 * coordinates_);
  const std::span<double> rates = aux_rate.empty() ? std::span<double>(ws.aux_scratch) : aux_rate;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const auto off = static_cast<std::size_t>(aux_offsets_[e]);
    const auto cnt = static_cast<std::size_t>(elements_[e]->auxiliary_states());
    elements_[e]->apply(ws.kinematics, y.subspan(aux_start + off, cnt), f, rates.subspan(off, cnt));
  }
}

void System::assemble(Workspace& ws) const {
  const int n = coordinates_;
  ws.mass.setZero(n, n);
  ws.generalized_force.setZero(n);
  for (int i = 0; i < bodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const BodyState& b = ws.kinematics.bodies_[ui];
    const Body& body = bodies_[ui];
    const Eigen::Vector3d d(body.mass, body.mass, body.inertia);
    const Eigen::Vector3d net = ws.forces.wrench_[ui] - d.cwiseProduct(b.bias);
    for (int c = 0; c < n; ++c) {
      const double j0 = b.jacobian(0, c), j1 = b.jacobian(1, c), j2 = b.jacobian(2, c);
      if (j0 == 0.0 && j1 == 0.0 && j2 == 0.0) continue;
      ws.generalized_force(c) += j0 * net.x() + j1 * net.y() + j2 * net.z();
      const double m0 = d.x() * j0, m1 = d.y() * j1, m2 = d.z() * j2;
      for (int r = c; r < n; ++r)
        ws.mass(r, c) += m0 * b.jacobian(0, r) + m1 * b.jacobian(1, r) + m2 * b.jacobian(2, r);
    }
  }
  for (int c = 0; c < n; ++c)
    for (int r = c + 1; r < n; ++r) ws.mass(c, r) = ws.mass(r, c);
}

bool System::derivatives(double t, std::span<const double> y, std::span<double> dydt, Workspace& ws) const {
  const auto n = static_cast<std::size_t>(coordinates_);
  compute_kinematics(t, y, ws, false);
  compute_forces(y, ws, dydt.subspan(2 * n));
  assemble(ws);
  ws.llt.compute(ws.mass);
  if (ws.llt.info() != Eigen::Success) return false;
  ws.acceleration = ws.llt.solve(ws.generalized_force);
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    dydt[i] = y[n + i];
    dydt[n + i] = ws.acceleration(static_cast<Eigen::Index>(i));
    finite = finite && std::isfinite(dydt[n + i]);
  }
  for (std::size_t i = 2 * n; i < dydt.size(); ++i) finite = finite && std::isfinite(dydt[i]);
  return finite;
}

void System::static_residual(double t, std::span<const double> y, Workspace& ws, CoordinateVector& residual) const {
  compute_kinematics(t, y, ws, true);
  compute_forces(y, ws, {});
  assemble(ws);
  residual = ws.generalized_force;
}

Vec2 System::point_acceleration(const Workspace& ws, int body, const Vec2& local) const {
  if (body == kGround) return Vec2::Zero();
  const BodyState& b = ws.kinematics.body(body);
  const Eigen::Vector3d a = b.jacobian * ws.acceleration + b.bias;
  const Vec2 r = b.rotation * local;
  return Vec2(a.x(), a.y()) + a.z() * perp(r) - b.angular_velocity * b.angular_velocity * r;
}

double System::angular_acceleration(const Workspace& ws, int body) const {
  if (body == kGround) return 0.0;
  const BodyState& b = ws.kinematics.body(body);
  return b.jacobian.row(2).dot(ws.acceleration) + b.bias.z();
}

double System::kinetic_energy(double t, std::span<const double> y, Workspace& ws) const {
  compute_kinematics(t, y, ws, false);
  double e = 0.0;
  for (int i = 0; i < bodies(); ++i) {
    const BodyState& b = ws.kinematics.body(i);
    const Body& body = bodies_[static_cast<std::size_t>(i)];
    e += 0.5 * body.mass * b.velocity.squaredNorm() + 0.5 * body.inertia * b.angular_velocity * b.angular_velocity;
  }
  return e;
}

double System::potential_energy(double t, std::span<const double> y, Workspace& ws) const {
  compute_kinematics(t, y, ws, false);
  double e = 0.0;
  for (int i = 0; i < bodies(); ++i)
    e -= bodies_[static_cast<std::size_t>(i)].mass * gravity_.dot(ws.kinematics.body(i).position);
  const auto aux_start = static_cast<std::size_t>(2 * coordinates_);
  for (std::size_t k = 0; k < elements_.size(); ++k) {
    const auto off = static_cast<std::size_t>(aux_offsets_[k]);
    const auto cnt = static_cast<std::size_t>(elements_[k]->auxiliary_states());
    e += elements_[k]->potential_energy(ws.kinematics, y.subspan(aux_start + off, cnt));
  }
  return e;
}

}  // namespace solspace::mbs
