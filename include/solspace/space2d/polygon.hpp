#pragma once
// Plane polygons for two-dimensional solution spaces: a vertex list in
// counter-clockwise order. Area (shoelace), containment (crossing number, so
// also for non-convex polygons), half-plane clipping, convex hull, vertex
// reduction that stays inside, and uniform sampling by triangles; for simple
// non-convex polygons: simplicity, clipping into connected pieces, notches,
// ear removal and vertex moves that keep the polygon simple.
#include <cstddef>
#include <vector>

namespace solspace {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

using Polygon = std::vector<Point2>;

// Twice the signed area of the triangle (o, a, b): positive when it turns left.
inline double cross(Point2 o, Point2 a, Point2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Absolute area by the shoelace formula.
double polygon_area(const Polygon& p);
// Twice the signed area: positive for counter-clockwise order.
double signed_double_area(const Polygon& p);
// The area centroid (the vertex mean for a degenerate polygon).
Point2 polygon_centroid(const Polygon& p);
// Inside or on the boundary (within `tolerance` of an edge).
bool polygon_contains(const Polygon& p, Point2 q, double tolerance = 0.0);
// The distance from q to the nearest edge.
double boundary_distance(const Polygon& p, Point2 q);

Polygon rectangle(double x0, double x1, double y0, double y1);
// The part of a convex polygon with n . x <= offset (Sutherland-Hodgman).
Polygon clip_half_plane(const Polygon& p, Point2 normal, double offset);
// Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped.
Polygon convex_hull(std::vector<Point2> points);
// A convex polygon with at most `max_vertices` vertices inside `p`: removes,
// one at a time, the vertex whose chord to its neighbours cuts off the least area.
Polygon limit_vertices(Polygon p, std::size_t max_vertices);
// Inserts midpoints of the longest edges until the polygon has `n` vertices
// (the same region, more vertices for growth to move).
Polygon subdivide_to(Polygon p, std::size_t n);
// The outward unit normal of edge i (from vertex i to i+1) of a counter-clockwise polygon.
Point2 edge_normal(const Polygon& p, std::size_t i);
// The outward unit bisector at vertex i: the mean of its two edges' normals.
Point2 vertex_normal(const Polygon& p, std::size_t i);
// The point at the share s in [0, 1] of the perimeter, from vertex 0.
Point2 boundary_point(const Polygon& p, double s);

// Convex and simple: every turn to the left (counter-clockwise order; collinear
// vertices allowed) and the turns add up to one revolution, so the boundary
// does not wind twice.
bool is_convex(const Polygon& p);
// Simple: three or more vertices, positive area, no zero-length edge, and no
// two edges that meet except neighbours at their shared vertex (no crossing,
// touching or folding back).
bool is_simple(const Polygon& p);
// The edge (from vertex i to i+1) nearest to q.
std::size_t nearest_edge(const Polygon& p, Point2 q);

struct Triangle2 {
  Point2 a, b, c;
};
// Ear clipping of a simple polygon (a fan for a convex one); triangles of
// positive area, counter-clockwise.
std::vector<Triangle2> triangulate(const Polygon& p);
// A point inside a simple polygon: its centroid when that lies inside, else
// the centroid of the largest triangle of its triangulation.
Point2 interior_point(const Polygon& p);

// The part of a simple polygon with n . x <= offset, as its connected pieces
// (Sutherland-Hodgman would join them by zero-width bridges along the line),
// each simple and counter-clockwise. A vertex on the line moves the line a
// little towards the kept side, so that the pieces stay inside the half-plane.
std::vector<Polygon> clip_half_plane_pieces(const Polygon& p, Point2 normal, double offset);
// `p` with `apex` inserted after vertex `edge`: the triangle (p[edge], apex,
// p[edge + 1]) cut out. Empty unless the apex lies on the inner side of the
// edge and the result is simple (then the triangle lay inside p).
Polygon notch(const Polygon& p, std::size_t edge, Point2 apex);
// `p` with vertex v moved inward to `to`: what lies between the old and the new
// edges at v is cut off. Empty unless `to` lies inside p, the new edges stay
// inside p, and the result is simple (so the result lies inside p).
Polygon pull_vertex(const Polygon& p, std::size_t v, Point2 to);
// The vertex within `tolerance` of q, or p.size() when there is none.
std::size_t vertex_at(const Polygon& p, Point2 q, double tolerance);
// A simple polygon reduced to `max_vertices` by removing ears (a convex or
// flat vertex whose chord to its neighbours stays inside), the least area
// first: the result lies inside p.
Polygon limit_vertices_simple(Polygon p, std::size_t max_vertices);
// Vertex i moved towards targets[i], clamped to [lo, hi] per coordinate, one
// vertex after the other; a move after which the polygon would not be simple
// (or would turn clockwise) is tried at half its length, then refused.
Polygon move_vertices_simple(Polygon p, const std::vector<Point2>& targets, Point2 lo, Point2 hi);

// Uniform points in a polygon from two uniform numbers in [0, 1): the first
// picks a triangle of a triangulation by area and, rescaled, serves again
// within it (fan triangulation for a convex polygon, ear clipping otherwise).
class PolygonSampler {
 public:
  explicit PolygonSampler(const Polygon& p);
  Point2 map(double u, double v) const;
  double area() const { return total_; }

 private:
  std::vector<Triangle2> triangles_;
  std::vector<double> cumulative_;
  double total_ = 0.0;
};

}  // namespace solspace
