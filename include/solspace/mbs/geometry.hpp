#pragma once
// Planar geometry for the multibody layer. The plane is spanned by the global
// X (horizontal) and Z (up) axes; angles are in radians and positive
// counter-clockwise, i.e. they turn X towards Z.
#include <cmath>

#include <Eigen/Core>

namespace solspace::mbs {

using Vec2 = Eigen::Vector2d;

// A rotation by `angle`, stored as its cosine and sine.
struct Rotation {
  double c = 1.0;
  double s = 0.0;
  Rotation() = default;
  explicit Rotation(double angle) : c(std::cos(angle)), s(std::sin(angle)) {}
  Vec2 operator*(const Vec2& v) const { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
  Vec2 inverse_times(const Vec2& v) const { return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()}; }
  Rotation operator*(const Rotation& o) const {
    Rotation r;
    r.c = c * o.c - s * o.s;
    r.s = s * o.c + c * o.s;
    return r;
  }
};

// The vector turned by +90 degrees: omega x r in the plane is omega * perp(r).
inline Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }
// The scalar cross product a x b (the moment of force b at lever a).
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace solspace::mbs
