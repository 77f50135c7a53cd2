#include "solspace/mbs/system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"

namespace solspace::mbs {

namespace {
constexpr EnumName<JointType> kJointTypes[] = {
    {JointType::free, "free"},           {JointType::translational, "translational"}, {JointType::revolute, "revolute"},
    {JointType::prismatic, "prismatic"}, {JointType::prescribed, "prescribed"},       {JointType::weld, "weld"}};
}  // namespace

std::string to_string(JointType type) { return std::string(name_of(kJointTypes, type)); }

int coordinate_count(JointType type) {
  switch (type) {
    case JointType::free: return 3;
    case JointType::translational: return 2;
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
  if (joint.motion_cache >= 16)
    throw std::invalid_argument(fmt::format("mbs: body '{}': motion cache slots go from 0 to 15", body.name));
  motion_caches_ = std::max(motion_caches_, joint.motion_cache + 1);
  const int dofs = coordinate_count(joint.type);
  if (coordinates_ + dofs > kMaxCoordinates)
    throw std::invalid_argument(fmt::format("mbs: more than {} coordinates", kMaxCoordinates));
  std::vector<int> deps;
  if (joint.parent != kGround) deps = depends_[static_cast<std::size_t>(joint.parent)];
  for (int k = 0; k < dofs; ++k) deps.push_back(coordinates_ + k);
  depends_.push_back(std::move(deps));
  joint_rotation_.emplace_back(joint.parent_angle);
  child_inverse_.emplace_back(-joint.child_angle);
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

std::span<double> System::auxiliary_of(std::span<double> y, int element) const {
  const auto e = static_cast<std::size_t>(element);
  return y.subspan(static_cast<std::size_t>(2 * coordinates_ + aux_offsets_[e]),
                   static_cast<std::size_t>(elements_[e]->auxiliary_states()));
}

std::span<const double> System::auxiliary_of(std::span<const double> y, int element) const {
  const auto e = static_cast<std::size_t>(element);
  return y.subspan(static_cast<std::size_t>(2 * coordinates_ + aux_offsets_[e]),
                   static_cast<std::size_t>(elements_[e]->auxiliary_states()));
}

int System::find_body(const std::string& name) const {
  for (int i = 0; i < bodies(); ++i)
    if (bodies_[static_cast<std::size_t>(i)].name == name) return i;
  return -2;
}

void System::set_coordinate_names(std::vector<std::string> names) {
  if (static_cast<int>(names.size()) != coordinates_)
    throw std::invalid_argument(fmt::format("mbs: {} coordinate names for {} coordinates", names.size(), coordinates_));
  coordinate_names_ = std::move(names);
}

std::string System::coordinate_name(int k) const {
  if (!coordinate_names_.empty() && k >= 0 && k < coordinates_) return coordinate_names_[static_cast<std::size_t>(k)];
  for (int i = 0; i < bodies(); ++i) {
    const int off = offsets_[static_cast<std::size_t>(i)];
    const JointType type = joints_[static_cast<std::size_t>(i)].type;
    const int dofs = coordinate_count(type);
    if (k >= off && k < off + dofs) {
      const auto& name = bodies_[static_cast<std::size_t>(i)].name;
      if (type == JointType::free || type == JointType::translational) {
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
  ws.forces.wrench_.assign(bodies_.size(), Eigen::Vector3d::Zero());
  ws.mass.setZero(coordinates_, coordinates_);
  ws.factor.setZero(coordinates_, coordinates_);
  ws.generalized_force.setZero(coordinates_);
  ws.acceleration.setZero(coordinates_);
  ws.motions.resize(bodies_.size());
  ws.motion_caches.assign(static_cast<std::size_t>(motion_caches_), MotionCache{});
  ws.aux_scratch.assign(static_cast<std::size_t>(auxiliary_), 0.0);
  return ws;
}

void System::joint_motion(int body, double t, std::span<const double> q, std::span<const double> u, bool frozen,
                          RelativeMotion& m, Workspace& ws) const {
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
      m.rotation = Rotation(m.angle);
      break;
    case JointType::translational:
      m.position = {q[k], q[k + 1]};
      m.velocity = {u[k], u[k + 1]};
      m.angle = 0.0;
      m.angular_velocity = 0.0;
      m.rotation = Rotation();
      break;
    case JointType::revolute:
      m.position.setZero();
      m.velocity.setZero();
      m.angle = q[k];
      m.angular_velocity = u[k];
      m.rotation = Rotation(m.angle);
      break;
    case JointType::prismatic:
      m.position = {q[k], 0.0};
      m.velocity = {u[k], 0.0};
      m.angle = 0.0;
      m.angular_velocity = 0.0;
      m.rotation = Rotation();
      break;
    case JointType::prescribed:
      if (j.motion_cache >= 0) j.motion->evaluate(t, m, ws.motion_caches[static_cast<std::size_t>(j.motion_cache)]);
      else j.motion->evaluate(t, m);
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
    g.jacobian.setZero(3, kMaxCoordinates);
    return g;
  }();

  for (int i = 0; i < bodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Joint& j = joints_[ui];
    RelativeMotion& m = ws.motions[ui];
    joint_motion(i, t, q, u, frozen_drives, m, ws);
    const BodyState& p = j.parent == kGround ? ground : kin.bodies_[static_cast<std::size_t>(j.parent)];
    BodyState& b = kin.bodies_[ui];

    // Scalar arithmetic on purpose: building small Eigen vectors from
    // scalars here stalls on store forwarding, and this loop is the hot path.
    const Rotation rpj = p.rotation * joint_rotation_[ui];  // joint frame -> global
    const Rotation& jr = joint_rotation_[ui];
    const double lx = j.parent_point.x() + jr.c * m.position.x() - jr.s * m.position.y();
    const double lz = j.parent_point.y() + jr.s * m.position.x() + jr.c * m.position.y();
    const double rho_x = p.rotation.c * lx - p.rotation.s * lz;  // parent origin -> joint point
    const double rho_z = p.rotation.s * lx + p.rotation.c * lz;
    b.angle = p.angle + j.parent_angle + m.angle - j.child_angle;
    b.rotation = rpj * m.rotation * child_inverse_[ui];
    const double cx = j.child_point.x(), cz = j.child_point.y();
    const double sig_x = b.rotation.c * cx - b.rotation.s * cz;  // child origin -> its joint point
    const double sig_z = b.rotation.s * cx + b.rotation.c * cz;
    b.position = Vec2(p.position.x() + rho_x - sig_x, p.position.y() + rho_z - sig_z);

    const double rv_x = rpj.c * m.velocity.x() - rpj.s * m.velocity.y();
    const double rv_z = rpj.s * m.velocity.x() + rpj.c * m.velocity.y();
    const double wp = p.angular_velocity;
    const double wc = wp + m.angular_velocity;
    b.angular_velocity = wc;
    b.velocity = Vec2(p.velocity.x() - wp * rho_z + rv_x + wc * sig_z, p.velocity.y() + wp * rho_x + rv_z - wc * sig_x);

    // Jacobian over the coordinates the body depends on (the others stay zero):
    // the parent's, carried over the lever rho, plus the joint's own columns,
    // minus the child's rotation carrying its joint point.
    double* jb = b.jacobian.data();  // column-major, 3 rows
    const double* jp = p.jacobian.data();
    const double pr_x = -rho_z, pr_z = rho_x;  // perp(rho)
    const int k0 = offsets_[ui];
    const int dofs = coordinate_count(j.type);
    const std::vector<int>& deps = depends_[ui];
    const std::size_t inherited = deps.size() - static_cast<std::size_t>(dofs);
    for (std::size_t d = 0; d < inherited; ++d) {
      const int c = deps[d];
      const double* src = jp + 3 * c;
      double* dst = jb + 3 * c;
      dst[0] = src[0] + pr_x * src[2];
      dst[1] = src[1] + pr_z * src[2];
      dst[2] = src[2];
    }
    switch (j.type) {
      case JointType::free: {
        double* c0 = jb + 3 * k0;
        c0[0] = rpj.c, c0[1] = rpj.s, c0[2] = 0.0;
        c0[3] = -rpj.s, c0[4] = rpj.c, c0[5] = 0.0;
        c0[6] = 0.0, c0[7] = 0.0, c0[8] = 1.0;
        break;
      }
      case JointType::translational: {
        double* c0 = jb + 3 * k0;
        c0[0] = rpj.c, c0[1] = rpj.s, c0[2] = 0.0;
        c0[3] = -rpj.s, c0[4] = rpj.c, c0[5] = 0.0;
        break;
      }
      case JointType::revolute: {
        double* c0 = jb + 3 * k0;
        c0[0] = 0.0, c0[1] = 0.0, c0[2] = 1.0;
        break;
      }
      case JointType::prismatic: {
        double* c0 = jb + 3 * k0;
        c0[0] = rpj.c, c0[1] = rpj.s, c0[2] = 0.0;
        break;
      }
      case JointType::prescribed:
      case JointType::weld: break;
    }
    const double ps_x = -sig_z, ps_z = sig_x;  // perp(sigma)
    for (int c : deps) {
      double* col = jb + 3 * c;
      col[0] -= ps_x * col[2];
      col[1] -= ps_z * col[2];
    }

    // Bias acceleration (the acceleration at q'' = 0): centripetal, Coriolis and driven terms.
    const double ap = p.bias.z();  // parent's angular bias acceleration
    const double alpha_c = ap + m.angular_acceleration;
    const double ra_x = rpj.c * m.acceleration.x() - rpj.s * m.acceleration.y();
    const double ra_z = rpj.s * m.acceleration.x() + rpj.c * m.acceleration.y();
    const double bx = p.bias.x() - ap * rho_z - wp * wp * rho_x - 2.0 * wp * rv_z + ra_x - alpha_c * ps_x + wc * wc * sig_x;
    const double bz = p.bias.y() + ap * rho_x - wp * wp * rho_z + 2.0 * wp * rv_x + ra_z - alpha_c * ps_z + wc * wc * sig_z;
    b.bias = Eigen::Vector3d(bx, bz, alpha_c);
  }
}

void System::compute_forces(std::span<const double> y, Workspace& ws, std::span<double> aux_rate) const {
  Forces& f = ws.forces;
  f.kinematics_ = &ws.kinematics;  // set here, not once: a Workspace may be moved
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
  double* mass = ws.mass.data();  // column-major n x n
  double* force = ws.generalized_force.data();
  std::fill(mass, mass + n * n, 0.0);
  std::fill(force, force + n, 0.0);
  for (int i = 0; i < bodies(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const BodyState& b = ws.kinematics.bodies_[ui];
    const Body& body = bodies_[ui];
    const Eigen::Vector3d& w = ws.forces.wrench_[ui];
    const double net0 = w.x() - body.mass * b.bias.x();
    const double net1 = w.y() - body.mass * b.bias.y();
    const double net2 = w.z() - body.inertia * b.bias.z();
    const double* jac = b.jacobian.data();
    const std::vector<int>& deps = depends_[ui];
    for (std::size_t a = 0; a < deps.size(); ++a) {
      const int c = deps[a];
      const double* jc = jac + 3 * c;
      force[c] += jc[0] * net0 + jc[1] * net1 + jc[2] * net2;
      const double m0 = body.mass * jc[0], m1 = body.mass * jc[1], m2 = body.inertia * jc[2];
      for (std::size_t bb = a; bb < deps.size(); ++bb) {
        const int r = deps[bb];  // deps are ascending, so r >= c: the lower triangle
        const double* jr = jac + 3 * r;
        mass[r + n * c] += m0 * jr[0] + m1 * jr[1] + m2 * jr[2];
      }
    }
  }
}

void System::symmetrize_mass(Workspace& ws) const {
  const int n = coordinates_;
  double* mass = ws.mass.data();
  for (int c = 0; c < n; ++c)
    for (int r = c + 1; r < n; ++r) mass[c + n * r] = mass[r + n * c];
}

namespace {
// In-place LDL^T factorisation of a small SPD matrix (column-major n x n:
// L below the diagonal, the reciprocals of D on it) and the solve of
// L D L^T x = b. No square roots, and one division per column: for the
// handful of coordinates of a mechanism plain loops beat a general library.
bool ldlt(double* a, int n) {
  double d[kMaxCoordinates];
  for (int j = 0; j < n; ++j) {
    double djj = a[j + n * j];
    for (int k = 0; k < j; ++k) djj -= a[j + n * k] * a[j + n * k] * d[k];
    if (!(djj > 0.0)) return false;
    d[j] = djj;
    const double inv = 1.0 / djj;
    for (int i = j + 1; i < n; ++i) {
      double v = a[i + n * j];
      for (int k = 0; k < j; ++k) v -= a[i + n * k] * a[j + n * k] * d[k];
      a[i + n * j] = v * inv;
    }
    a[j + n * j] = inv;
  }
  return true;
}

void ldlt_solve(const double* a, int n, double* x) {
  for (int i = 0; i < n; ++i) {
    double v = x[i];
    for (int k = 0; k < i; ++k) v -= a[i + n * k] * x[k];
    x[i] = v;
  }
  for (int i = 0; i < n; ++i) x[i] *= a[i + n * i];
  for (int i = n - 1; i >= 0; --i) {
    double v = x[i];
    for (int k = i + 1; k < n; ++k) v -= a[k + n * i] * x[k];
    x[i] = v;
  }
}
}  // namespace

bool System::derivatives(double t, std::span<const double> y, std::span<double> dydt, Workspace& ws) const {
  const auto n = static_cast<std::size_t>(coordinates_);
  compute_kinematics(t, y, ws, false);
  compute_forces(y, ws, dydt.subspan(2 * n));
  assemble(ws);
  const int nc = coordinates_;
  std::copy(ws.mass.data(), ws.mass.data() + nc * nc, ws.factor.data());  // lower triangle used
  if (!ldlt(ws.factor.data(), nc)) return false;
  std::copy(ws.generalized_force.data(), ws.generalized_force.data() + nc, ws.acceleration.data());
  ldlt_solve(ws.factor.data(), nc, ws.acceleration.data());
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
