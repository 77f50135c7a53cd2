#include "solspace/space2d/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace solspace {
namespace {

double segment_distance(Point2 a, Point2 b, Point2 q) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((q.x - a.x) * dx + (q.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(q.x - a.x - t * dx, q.y - a.y - t * dy);
}
double edge_length(const Polygon& p, std::size_t i) {
  const Point2 a = p[i], b = p[(i + 1) % p.size()];
  return std::hypot(b.x - a.x, b.y - a.y);
}
bool in_triangle(Point2 a, Point2 b, Point2 c, Point2 q) {
  return cross(a, b, q) >= 0 && cross(b, c, q) >= 0 && cross(c, a, q) >= 0;
}
// Closed segments ab and cd have a point in common.
bool segments_meet(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto within = [](Point2 p, Point2 q, Point2 r) {  // r on segment pq, given that the three are collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  return (d1 == 0 && within(c, d, a)) || (d2 == 0 && within(c, d, b)) || (d3 == 0 && within(a, b, c)) || (d4 == 0 && within(a, b, d));
}
// Below this relative size a turn counts as straight (a subdivided edge's midpoint).
constexpr double kFlat = 1e-12;
bool flat_turn(Point2 a, Point2 b, Point2 c) {
  return std::fabs(cross(a, b, c)) <= kFlat * std::hypot(b.x - a.x, b.y - a.y) * std::hypot(c.x - b.x, c.y - b.y);
}

}  // namespace

double signed_double_area(const Polygon& p) {
  double s = 0.0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % n];
    s += a.x * b.y - b.x * a.y;
  }
  return s;
}

double polygon_area(const Polygon& p) { return 0.5 * std::fabs(signed_double_area(p)); }

Point2 polygon_centroid(const Polygon& p) {
  const double a2 = signed_double_area(p);
  Point2 c;
  if (p.empty()) return c;
  if (std::fabs(a2) < 1e-300) {
    for (const Point2& v : p) c.x += v.x, c.y += v.y;
    return {c.x / static_cast<double>(p.size()), c.y / static_cast<double>(p.size())};
  }
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % n];
    const double w = a.x * b.y - b.x * a.y;
    c.x += (a.x + b.x) * w;
    c.y += (a.y + b.y) * w;
  }
  return {c.x / (3.0 * a2), c.y / (3.0 * a2)};
}

double boundary_distance(const Polygon& p, Point2 q) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = p.size(); i < n; ++i) d = std::min(d, segment_distance(p[i], p[(i + 1) % n], q));
  return d;
}

bool polygon_contains(const Polygon& p, Point2 q, double tolerance) {
  if (p.size() < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const Point2 a = p[i], b = p[j];
    if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside || (tolerance > 0.0 && boundary_distance(p, q) <= tolerance);
}

Polygon rectangle(double x0, double x1, double y0, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Polygon clip_half_plane(const Polygon& p, Point2 n, double offset) {
  Polygon out;
  for (std::size_t i = 0, m = p.size(); i < m; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % m];
    const double da = n.x * a.x + n.y * a.y - offset, db = n.x * b.x + n.y * b.y - offset;
    if (da <= 0) out.push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
      const double t = da / (da - db);
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out.size() >= 3 ? convex_hull(out) : Polygon{};
}

Polygon convex_hull(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end(), [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](Point2 a, Point2 b) { return a.x == b.x && a.y == b.y; }), pts.end());
  if (pts.size() < 3) return pts;
  Polygon h(2 * pts.size());
  std::size_t k = 0;
  // A relative tolerance drops near-collinear points, whose normals would be noise.
  auto turn = [](Point2 o, Point2 a, Point2 b) {
    const double scale = std::hypot(a.x - o.x, a.y - o.y) * std::hypot(b.x - o.x, b.y - o.y);
    return cross(o, a, b) > 1e-12 * scale;
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && !turn(h[k - 2], h[k - 1], pts[i])) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && !turn(h[k - 2], h[k - 1], pts[i])) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

Polygon limit_vertices(Polygon p, std::size_t max_vertices) {
  max_vertices = std::max<std::size_t>(max_vertices, 3);
  while (p.size() > max_vertices) {
    std::size_t best = 0;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, n = p.size(); i < n; ++i) {
      const double cut = 0.5 * std::fabs(cross(p[(i + n - 1) % n], p[i], p[(i + 1) % n]));
      if (cut < least) least = cut, best = i;
    }
    p.erase(p.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return p;
}

Polygon subdivide_to(Polygon p, std::size_t n) {
  while (p.size() >= 3 && p.size() < n) {
    std::size_t longest = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (edge_length(p, i) > edge_length(p, longest)) longest = i;
    const Point2 a = p[longest], b = p[(longest + 1) % p.size()];
    p.insert(p.begin() + static_cast<std::ptrdiff_t>(longest + 1), Point2{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
  }
  return p;
}

Point2 edge_normal(const Polygon& p, std::size_t i) {
  const Point2 a = p[i], b = p[(i + 1) % p.size()];
  const double l = std::hypot(b.x - a.x, b.y - a.y);
  return l > 0 ? Point2{(b.y - a.y) / l, -(b.x - a.x) / l} : Point2{};
}

Point2 vertex_normal(const Polygon& p, std::size_t i) {
  const std::size_t n = p.size();
  const Point2 a = edge_normal(p, (i + n - 1) % n), b = edge_normal(p, i);
  const double l = std::hypot(a.x + b.x, a.y + b.y);
  return l > 0 ? Point2{(a.x + b.x) / l, (a.y + b.y) / l} : Point2{};
}

Point2 boundary_point(const Polygon& p, double s) {
  double perimeter = 0;
  for (std::size_t i = 0; i < p.size(); ++i) perimeter += edge_length(p, i);
  double left = std::clamp(s, 0.0, 1.0) * perimeter;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double l = edge_length(p, i);
    if (left <= l || i + 1 == p.size()) {
      const double t = l > 0 ? std::min(left / l, 1.0) : 0.0;
      const Point2 a = p[i], b = p[(i + 1) % p.size()];
      return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    }
    left -= l;
  }
  return p.empty() ? Point2{} : p.front();
}

bool is_convex(const Polygon& p) {
  const std::size_t n = p.size();
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    const double turn = ux * vy - uy * vx;
    // Relative to the two edges, so that axes of very different magnitude
    // (Pa against m) do not hide a reflex turn in an absolute tolerance.
    if (turn < -1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy)) return false;
    turning += std::atan2(turn, ux * vx + uy * vy);
  }
  return n >= 3 && std::abs(turning - 2.0 * std::acos(-1.0)) < 1e-6;
}

bool is_simple(const Polygon& p) {
  const std::size_t n = p.size();
  if (n < 3 || !(std::fabs(signed_double_area(p)) > 0)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    if (b.x == c.x && b.y == c.y) return false;
    // Neighbouring edges on one line that fold back overlap.
    if (cross(a, b, c) == 0 && (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) < 0) return false;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours across vertex 0
      if (segments_meet(p[i], p[i + 1], p[j], p[(j + 1) % n])) return false;
    }
  return true;
}

std::size_t nearest_edge(const Polygon& p, Point2 q) {
  std::size_t best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const double e = segment_distance(p[i], p[(i + 1) % n], q);
    if (e < d) d = e, best = i;
  }
  return best;
}

std::vector<Triangle2> triangulate(const Polygon& polygon) {
  std::vector<Triangle2> out;
  Polygon p = polygon;
  if (signed_double_area(p) < 0) std::reverse(p.begin(), p.end());
  // Ear clipping: a fan for a convex polygon, and correct for a simple non-convex one.
  while (p.size() >= 3) {
    const std::size_t n = p.size();
    std::size_t ear = n;
    for (std::size_t i = 0; i < n && ear == n; ++i) {
      const Point2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
      if (cross(a, b, c) <= 0 && n > 3) continue;
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j)
        if (j != i && j != (i + n - 1) % n && j != (i + 1) % n && in_triangle(a, b, c, p[j])) empty = false;
      if (empty) ear = i;
    }
    if (ear == n) ear = 0;  // degenerate input: clip anyway
    const Point2 a = p[(ear + n - 1) % n], b = p[ear], c = p[(ear + 1) % n];
    if (0.5 * std::fabs(cross(a, b, c)) > 0) out.push_back({a, b, c});
    p.erase(p.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  return out;
}

Point2 interior_point(const Polygon& p) {
  const Point2 c = polygon_centroid(p);
  if (polygon_contains(p, c) && boundary_distance(p, c) > 0) return c;
  double largest = -1.0;
  Point2 best = c;
  for (const Triangle2& t : triangulate(p)) {
    const double a = std::fabs(cross(t.a, t.b, t.c));
    if (a > largest) largest = a, best = {(t.a.x + t.b.x + t.c.x) / 3.0, (t.a.y + t.b.y + t.c.y) / 3.0};
  }
  return best;
}

std::vector<Polygon> clip_half_plane_pieces(const Polygon& p, Point2 n, double offset) {
  const std::size_t m = p.size();
  if (m < 3) return {};
  double scale = std::fabs(offset);
  for (const Point2& v : p) scale = std::max(scale, std::fabs(n.x * v.x + n.y * v.y));
  const double eps = 1e-13 * std::max(scale, 1e-300);
  std::vector<double> d(m);
  // No vertex on the line, so that every crossing is transversal and the
  // crossings alternate in and out along the line.
  for (int shift = 0;; ++shift) {
    bool on_line = false;
    for (std::size_t i = 0; i < m; ++i) {
      d[i] = n.x * p[i].x + n.y * p[i].y - offset;
      on_line = on_line || std::fabs(d[i]) <= eps;
    }
    if (!on_line) break;
    if (shift == 64) return {};
    offset -= 4 * eps;
  }
  if (std::all_of(d.begin(), d.end(), [](double v) { return v < 0; })) return {p};
  if (std::all_of(d.begin(), d.end(), [](double v) { return v > 0; })) return {};
  // The kept boundary: kept vertices and crossings, in boundary order.
  enum Kind { kept, entry, exit };
  struct Node {
    Point2 p;
    Kind kind;
    std::size_t partner = 0;
  };
  std::vector<Node> nodes;
  std::vector<std::size_t> crossings;
  for (std::size_t i = 0; i < m; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % m];
    const double da = d[i], db = d[(i + 1) % m];
    if (da < 0) nodes.push_back({a, kept});
    if ((da < 0) != (db < 0)) {
      const double t = da / (da - db);
      crossings.push_back(nodes.size());
      nodes.push_back({{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}, da < 0 ? exit : entry});
    }
  }
  // Along the line the polygon's inside is the stretch between the 1st and
  // 2nd crossing, the 3rd and 4th, ...: each exit continues at its partner.
  auto along = [&](std::size_t k) { return -n.y * nodes[k].p.x + n.x * nodes[k].p.y; };
  std::sort(crossings.begin(), crossings.end(), [&](std::size_t a, std::size_t b) { return along(a) < along(b); });
  for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
    nodes[crossings[k]].partner = crossings[k + 1];
    nodes[crossings[k + 1]].partner = crossings[k];
    if (nodes[crossings[k]].kind == nodes[crossings[k + 1]].kind) return {};  // not simple
  }
  std::vector<Polygon> pieces;
  std::vector<bool> done(nodes.size(), false);
  for (std::size_t start = 0; start < nodes.size(); ++start) {
    if (nodes[start].kind != entry || done[start]) continue;
    Polygon piece;
    std::size_t k = start, steps = 0;
    do {
      done[k] = true;
      piece.push_back(nodes[k].p);
      for (k = (k + 1) % nodes.size(); nodes[k].kind == kept; k = (k + 1) % nodes.size()) piece.push_back(nodes[k].p);
      if (nodes[k].kind != exit || ++steps > nodes.size()) return {};
      piece.push_back(nodes[k].p);
      k = nodes[k].partner;
    } while (k != start);
    if (is_simple(piece) && signed_double_area(piece) > 0) pieces.push_back(std::move(piece));
  }
  return pieces;
}

Polygon notch(const Polygon& p, std::size_t edge, Point2 apex) {
  const std::size_t n = p.size();
  if (edge >= n || !(cross(p[edge], p[(edge + 1) % n], apex) > 0)) return {};
  Polygon q = p;
  q.insert(q.begin() + static_cast<std::ptrdiff_t>(edge + 1), apex);
  return is_simple(q) ? q : Polygon{};
}

Polygon pull_vertex(const Polygon& p, std::size_t v, Point2 to) {
  const std::size_t n = p.size();
  if (v >= n || n < 4 || (to.x == p[v].x && to.y == p[v].y) || !polygon_contains(p, to) || !(boundary_distance(p, to) > 0)) return {};
  // The new edges stay inside p: they meet none of its edges but those at
  // their far ends' vertices (p[v - 1], p[v + 1]).
  const std::size_t prev = (v + n - 1) % n, next = (v + 1) % n;
  for (std::size_t e = 0; e < n; ++e) {
    const Point2 a = p[e], b = p[(e + 1) % n];
    if (e != prev && (e + 1) % n != prev && segments_meet(p[prev], to, a, b)) return {};
    if (e != next && (e + 1) % n != next && segments_meet(to, p[next], a, b)) return {};
  }
  Polygon q = p;
  q[v] = to;
  return is_simple(q) ? q : Polygon{};
}

std::size_t vertex_at(const Polygon& p, Point2 q, double tolerance) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p[i].x - q.x, p[i].y - q.y) <= tolerance) return i;
  return p.size();
}

Polygon limit_vertices_simple(Polygon p, std::size_t max_vertices) {
  max_vertices = std::max<std::size_t>(max_vertices, 3);
  while (p.size() > max_vertices) {
    const std::size_t n = p.size();
    std::size_t best = n;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
      double cut = 0.0;
      if (flat_turn(a, b, c)) {
        if ((b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) <= 0) continue;
      } else {
        cut = 0.5 * cross(a, b, c);
        if (cut < 0) continue;  // a reflex vertex: removing it would add area
        bool empty = true;      // an ear: no other vertex in its triangle, so the chord stays inside
        for (std::size_t j = 0; j < n && empty; ++j)
          if (j != i && j != (i + n - 1) % n && j != (i + 1) % n && in_triangle(a, b, c, p[j])) empty = false;
        if (!empty) continue;
      }
      if (cut < least) least = cut, best = i;
    }
    if (best == n) break;  // no ear: not a simple polygon
    p.erase(p.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return p;
}

Polygon move_vertices_simple(Polygon p, const std::vector<Point2>& targets, Point2 lo, Point2 hi) {
  for (std::size_t i = 0; i < p.size() && i < targets.size(); ++i) {
    const Point2 from = p[i];
    for (const double share : {1.0, 0.5}) {
      p[i] = {std::clamp(from.x + share * (targets[i].x - from.x), lo.x, hi.x),
              std::clamp(from.y + share * (targets[i].y - from.y), lo.y, hi.y)};
      if (is_simple(p) && signed_double_area(p) > 0) break;
      p[i] = from;
    }
  }
  return p;
}

PolygonSampler::PolygonSampler(const Polygon& polygon) : triangles_(triangulate(polygon)) {
  for (const Triangle2& t : triangles_) {
    total_ += 0.5 * std::fabs(cross(t.a, t.b, t.c));
    cumulative_.push_back(total_);
  }
}

Point2 PolygonSampler::map(double u, double v) const {
  if (triangles_.empty()) return {};
  const double target = u * total_;
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin()),
      triangles_.size() - 1);
  const double before = k ? cumulative_[k - 1] : 0.0;
  double s = std::clamp((target - before) / (cumulative_[k] - before), 0.0, 1.0), t = v;
  if (s + t > 1.0) s = 1.0 - s, t = 1.0 - t;
  const Triangle2& tr = triangles_[k];
  return {tr.a.x + s * (tr.b.x - tr.a.x) + t * (tr.c.x - tr.a.x), tr.a.y + s * (tr.b.y - tr.a.y) + t * (tr.c.y - tr.a.y)};
}

}  // namespace solspace
