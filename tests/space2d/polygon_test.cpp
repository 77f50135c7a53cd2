// Plane polygons against closed forms: shoelace areas of regular polygons,
// clipping, hulls, vertex reduction that stays inside, and uniform sampling
// (sample shares against areas, the sample mean against the centroid).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "solspace/space2d/polygon.hpp"

using namespace solspace;

namespace {

Polygon regular(std::size_t n, double r) {
  Polygon p;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

TEST(Polygon, RegularPolygonAreaIsTheClosedForm) {
  for (std::size_t n : {3u, 4u, 6u, 16u, 64u}) {
    const double expect = 0.5 * static_cast<double>(n) * std::sin(2 * std::numbers::pi / static_cast<double>(n)) * 4.0;
    EXPECT_NEAR(polygon_area(regular(n, 2.0)), expect, 1e-12) << n;
  }
  EXPECT_GT(signed_double_area(regular(5, 1.0)), 0.0);
}

TEST(Polygon, ContainmentAndCentroid) {
  const Polygon sq = rectangle(0, 2, 0, 1);
  EXPECT_TRUE(polygon_contains(sq, {1.0, 0.5}));
  EXPECT_FALSE(polygon_contains(sq, {2.1, 0.5}));
  EXPECT_TRUE(polygon_contains(sq, {2.0 + 1e-9, 0.5}, 1e-6));
  const Point2 c = polygon_centroid(sq);
  EXPECT_NEAR(c.x, 1.0, 1e-12);
  EXPECT_NEAR(c.y, 0.5, 1e-12);
  // A non-convex L: the notch is outside.
  const Polygon l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(polygon_contains(l, {0.5, 1.5}));
  EXPECT_FALSE(polygon_contains(l, {1.5, 1.5}));
  EXPECT_NEAR(polygon_area(l), 3.0, 1e-12);
}

TEST(Polygon, ClipHullAndVertexLimit) {
  const Polygon tri = clip_half_plane(rectangle(0, 1, 0, 1), {1, 1}, 1.0);  // x + y <= 1
  EXPECT_NEAR(polygon_area(tri), 0.5, 1e-12);
  EXPECT_EQ(tri.size(), 3u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point2> pts(200);
  for (auto& p : pts) p = {u(rng), u(rng)};
  const Polygon h = convex_hull(pts);
  for (const auto& p : pts) EXPECT_TRUE(polygon_contains(h, p, 1e-12));
  const Polygon small = limit_vertices(regular(32, 1.0), 8);
  EXPECT_EQ(small.size(), 8u);
  for (const auto& v : small) EXPECT_TRUE(polygon_contains(regular(32, 1.0), v, 1e-12));
  EXPECT_LE(polygon_area(small), polygon_area(regular(32, 1.0)));
  const Polygon more = subdivide_to(rectangle(0, 1, 0, 1), 16);
  EXPECT_EQ(more.size(), 16u);
  EXPECT_NEAR(polygon_area(more), 1.0, 1e-12);
}

// Every sample inside, and the sample mean at the centroid.
void check_uniform(const Polygon& p) {
  PolygonSampler s(p);
  EXPECT_NEAR(s.area(), polygon_area(p), 1e-12);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 200000;
  double mx = 0, my = 0;
  const Point2 c = polygon_centroid(p);
  for (int i = 0; i < n; ++i) {
    const Point2 q = s.map(u(rng), u(rng));
    ASSERT_TRUE(polygon_contains(p, q, 1e-12));
    mx += q.x, my += q.y;
  }
  EXPECT_NEAR(mx / n, c.x, 0.01);
  EXPECT_NEAR(my / n, c.y, 0.01);
}

TEST(Polygon, SamplingIsUniformConvex) {
  const Polygon p = regular(7, 1.0);
  check_uniform(p);
  // The share left of x = 0.2 against the clipped area.
  PolygonSampler s(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int in = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) in += s.map(u(rng), u(rng)).x < 0.2 ? 1 : 0;
  const double share = polygon_area(clip_half_plane(p, {1, 0}, 0.2)) / polygon_area(p);
  EXPECT_NEAR(static_cast<double>(in) / n, share, 4 * std::sqrt(share * (1 - share) / n));
}

TEST(Polygon, SamplingIsUniformNonConvex) {
  const Polygon l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  check_uniform(l);
  PolygonSampler s(l);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int top = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) top += s.map(u(rng), u(rng)).y > 1.0 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(top) / n, 1.0 / 3.0, 4 * std::sqrt(2.0 / 9.0 / n));
}

TEST(Polygon, BoundaryPointWalksThePerimeter) {
  const Polygon sq = rectangle(0, 1, 0, 1);
  const Point2 a = boundary_point(sq, 0.125), b = boundary_point(sq, 0.5), c = boundary_point(sq, 1.0);
  EXPECT_NEAR(a.x, 0.5, 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.y, 1.0, 1e-12);
  EXPECT_NEAR(c.x, 0.0, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
}

}  // namespace

// Simple non-convex polygons (the non-convex option of 2-D spaces).
namespace {

const Polygon kL{{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};                 // area 0.75
const Polygon kU{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};         // area 7

// A star-shaped polygon with n vertices at random radii: simple, mostly not convex.
Polygon random_star(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> r(0.3, 1.0);
  Polygon p;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n), rk = r(rng);
    p.push_back({rk * std::cos(a), rk * std::sin(a)});
  }
  return p;
}

TEST(PolygonNonConvex, SimpleAndConvexChecks) {
  EXPECT_TRUE(is_simple(kL));
  EXPECT_FALSE(is_convex(kL));
  EXPECT_TRUE(is_convex(rectangle(0, 1, 0, 1)));
  EXPECT_TRUE(is_convex(subdivide_to(rectangle(0, 1, 0, 1), 16)));  // collinear midpoints
  EXPECT_FALSE(is_simple({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));        // a bow tie
  EXPECT_FALSE(is_simple({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}));  // a vertex on another edge
  EXPECT_FALSE(is_simple({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));        // an edge folding back
  EXPECT_FALSE(is_simple({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));        // a zero-length edge
  for (std::uint64_t seed = 1; seed <= 5; ++seed) EXPECT_TRUE(is_simple(random_star(24, seed)));
}

TEST(PolygonNonConvex, InteriorPointAndTriangulation) {
  // The U's centroid (1.5, 9.5 / 7) lies in its gap; the interior point does not.
  const Point2 c = polygon_centroid(kU);
  EXPECT_NEAR(c.y, 9.5 / 7.0, 1e-12);
  EXPECT_FALSE(polygon_contains(kU, c));
  EXPECT_TRUE(polygon_contains(kU, interior_point(kU)));
  double area = 0;
  for (const Triangle2& t : triangulate(kU)) {
    EXPECT_GT(cross(t.a, t.b, t.c), 0.0);
    area += 0.5 * cross(t.a, t.b, t.c);
  }
  EXPECT_NEAR(area, 7.0, 1e-12);
}

TEST(PolygonNonConvex, HalfPlaneClipGivesTheConnectedPieces) {
  // Keeping y >= 1.5 of the U leaves its two arms, 1 x 1.5 each, not one
  // polygon joined along the line.
  const std::vector<Polygon> arms = clip_half_plane_pieces(kU, {0, -1}, -1.5);
  ASSERT_EQ(arms.size(), 2u);
  for (const Polygon& a : arms) {
    EXPECT_TRUE(is_simple(a));
    EXPECT_GT(signed_double_area(a), 0.0);
    EXPECT_NEAR(polygon_area(a), 1.5, 1e-12);
  }
  const std::vector<Polygon> base = clip_half_plane_pieces(kU, {0, 1}, 0.5);
  ASSERT_EQ(base.size(), 1u);
  EXPECT_NEAR(polygon_area(base[0]), 1.5, 1e-12);
  EXPECT_TRUE(clip_half_plane_pieces(kU, {0, 1}, -1.0).empty());
  // A line through vertices (y = 1 holds (2, 1) and (1, 1)): still pieces inside the half-plane.
  for (const Polygon& a : clip_half_plane_pieces(kU, {0, -1}, -1.0))
    for (const Point2& v : a) EXPECT_GE(v.y, 1.0);
  // Random star polygons and lines: a point lies in exactly one piece when it
  // lies in the polygon and the half-plane, else in none.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), ang(0, 2 * std::numbers::pi);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Polygon p = random_star(20, seed);
    const double a = ang(rng);
    const Point2 n{std::cos(a), std::sin(a)};
    const double offset = 0.5 * u(rng);
    const std::vector<Polygon> pieces = clip_half_plane_pieces(p, n, offset);
    double sum = 0;
    for (const Polygon& q : pieces) {
      sum += polygon_area(q);
      EXPECT_TRUE(is_simple(q));
    }
    for (int k = 0; k < 2000; ++k) {
      const Point2 q{u(rng), u(rng)};
      const double side = n.x * q.x + n.y * q.y - offset;
      if (std::fabs(side) < 1e-9 || boundary_distance(p, q) < 1e-9) continue;
      int in = 0;
      for (const Polygon& piece : pieces) in += polygon_contains(piece, q) ? 1 : 0;
      ASSERT_EQ(in, polygon_contains(p, q) && side < 0 ? 1 : 0) << "seed " << seed << " at (" << q.x << ", " << q.y << ")";
    }
    EXPECT_LE(sum, polygon_area(p) + 1e-12);
  }
}

TEST(PolygonNonConvex, NotchCutsOutATriangleWhileTheResultIsSimple) {
  const Polygon sq = rectangle(0, 1, 0, 1);
  const Polygon n = notch(sq, 0, {0.5, 0.3});  // from the bottom edge up to (0.5, 0.3)
  ASSERT_EQ(n.size(), 5u);
  EXPECT_TRUE(is_simple(n));
  EXPECT_NEAR(polygon_area(n), 1.0 - 0.5 * 1.0 * 0.3, 1e-12);
  EXPECT_FALSE(polygon_contains(n, {0.5, 0.2}));
  EXPECT_TRUE(notch(sq, 0, {0.5, -0.3}).empty());  // outward: it would add area
  // From the L's bottom edge up through its upper arm's edge x = 0.5: the edges cross.
  EXPECT_TRUE(notch(kL, 0, {0.8, 0.9}).empty());
  EXPECT_FALSE(notch(kL, 0, {0.8, 0.4}).empty());
}

TEST(PolygonNonConvex, EarRemovalStaysInsideAndKeepsReflexVertices) {
  // The L with its edges subdivided: removing the midpoints costs nothing,
  // and the notch vertex (0.5, 0.5) is reflex, so it stays.
  const Polygon fine = subdivide_to(kL, 16);
  const Polygon six = limit_vertices_simple(fine, 6);
  EXPECT_EQ(six.size(), 6u);
  EXPECT_NEAR(polygon_area(six), 0.75, 1e-12);
  // Random stars reduced to 8 vertices: simple, and inside the original
  // (every point of the reduced polygon, checked on a grid, is in it).
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Polygon p = random_star(30, seed), r = limit_vertices_simple(p, 8);
    EXPECT_EQ(r.size(), 8u);
    EXPECT_TRUE(is_simple(r));
    EXPECT_LE(polygon_area(r), polygon_area(p));
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 60; ++j) {
        const Point2 q{-1 + (i + 0.5) / 30.0, -1 + (j + 0.5) / 30.0};
        if (polygon_contains(r, q)) {
          ASSERT_TRUE(polygon_contains(p, q, 1e-12)) << seed;
        }
      }
  }
}

TEST(PolygonNonConvex, VertexMovesStaySimpleAndInsideTheBounds) {
  // Every vertex of the L far outward: clamped to the unit square, still simple.
  std::vector<Point2> out;
  for (const Point2& v : kL) out.push_back({3 * v.x - 1, 3 * v.y - 1});
  const Polygon moved = move_vertices_simple(kL, out, {0, 0}, {1, 1});
  EXPECT_TRUE(is_simple(moved));
  for (const Point2& v : moved) EXPECT_TRUE(v.x >= 0 && v.x <= 1 && v.y >= 0 && v.y <= 1);
  // (1, 0.5) towards (0.3, 0.8): the edge from (1, 0) would cross the upper
  // arm's edge x = 0.5, so it moves half way, to (0.65, 0.65).
  std::vector<Point2> t = kL;
  t[2] = {0.3, 0.8};
  const Polygon half = move_vertices_simple(kL, t, {0, 0}, {1, 1});
  EXPECT_NEAR(half[2].x, 0.65, 1e-12);
  EXPECT_NEAR(half[2].y, 0.65, 1e-12);
  EXPECT_TRUE(is_simple(half));
  // Towards (-0.5, 1.5): clamped onto the vertex (0, 1), and half way it
  // still crosses x = 0.5: refused.
  t[2] = {-0.5, 1.5};
  const Polygon kept = move_vertices_simple(kL, t, {0, 0}, {1, 1});
  EXPECT_EQ(kept[2].x, 1.0);
  EXPECT_EQ(kept[2].y, 0.5);
}

}  // namespace
