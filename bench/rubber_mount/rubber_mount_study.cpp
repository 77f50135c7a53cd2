// The studies behind docs/rubber-mount.md, reproducible:
//   rubber_mount_study convergence       mesh-convergence table (markdown)
//   rubber_mount_study sensitivity       elasticities d ln c / d ln p at the reference
//   rubber_mount_study calibrate         how the reference's g_x, g_z, r_c were found
//   rubber_mount_study drawing FILE.svg  the section with its dimensions
//   rubber_mount_study mesh FILE.svg     the default mesh in the mid-plane
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "solspace/rubber_mount/stiffness.hpp"

using namespace solspace::rubber_mount;

namespace {

const Eigen::Vector3d kMeasured(0.76, 1.10, 5.12);  // paper Table 8

Eigen::Vector3d stiffness(const MountGeometry& g, const MountMeshOptions& o = {}) {
  const auto s = compute_stiffness(g, paper_rubber(), o);
  return {s.c_x, s.c_z, s.c_ry};
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int convergence() {
  const auto g = MountGeometry::reference();
  std::printf("| size (mm) | layers | nodes | unknowns | c_x (kN/mm) | c_z (kN/mm) | c_ry (N m/deg) | largest change | CPU (s) |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  MountMeshOptions o;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (double size = 4.5; size > 1.0; size *= 0.8) {
    o.size = size;
    const double c0 = cpu_seconds();
    const auto s = compute_stiffness(g, paper_rubber(), o);
    const double cpu = cpu_seconds() - c0;
    const Eigen::Vector3d c(s.c_x, s.c_z, s.c_ry);
    const std::string change =
        previous.isZero() ? "" : fmt::format("{:.2f} %", 100 * ((c - previous).cwiseQuotient(previous)).cwiseAbs().maxCoeff());
    std::printf("| %.2f | %d | %zu | %zu | %.4f | %.4f | %.4f | %s | %.2f |\n", size, o.layer_count(g), s.nodes,
                s.solve.unknowns, c[0], c[1], c[2], change.c_str(), cpu);
    std::fflush(stdout);
    previous = c;
  }
  const Eigen::Vector3d standard = stiffness(g);
  std::printf("\ndefault mesh (size %.1f) relative to the finest: %+.2f %%, %+.2f %%, %+.2f %%\n", MountMeshOptions{}.size,
              100 * (standard[0] / previous[0] - 1), 100 * (standard[1] / previous[1] - 1),
              100 * (standard[2] / previous[2] - 1));
  return 0;
}

int sensitivity() {
  const MountGeometry g0 = MountGeometry::reference();
  std::printf("| parameter | reference (mm) | d ln c_x / d ln p | d ln c_z / d ln p | d ln c_ry / d ln p |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  for (const auto& name : MountGeometry::parameter_names()) {
    const double v = *g0.get(name), h = 0.03 * v;
    MountGeometry a = g0, b = g0;
    a.set(name, v + h);
    b.set(name, v - h);
    const Eigen::Vector3d ca = stiffness(a), cb = stiffness(b);
    const double dl = std::log((v + h) / (v - h));
    std::printf("| %s | %g | %+.2f | %+.2f | %+.2f |\n", name.c_str(), v, std::log(ca[0] / cb[0]) / dl,
                std::log(ca[1] / cb[1]) / dl, std::log(ca[2] / cb[2]) / dl);
    std::fflush(stdout);
  }
  return 0;
}

// Newton's method on (g_x, g_z, r_c), relative residuals against Table 8,
// finite-difference Jacobian; starting from round values.
int calibrate() {
  MountGeometry g = MountGeometry::reference();
  g.g_x = 0.5;
  g.g_z = 2.5;
  g.r_c = 12.5;
  for (int it = 0; it < 6; ++it) {
    const Eigen::Vector3d c = stiffness(g);
    const Eigen::Vector3d r = (c - kMeasured).cwiseQuotient(kMeasured);
    std::printf("iteration %d: g_x = %.4f, g_z = %.4f, r_c = %.4f -> c = (%.4f, %.4f, %.4f), error %+.2f %%, %+.2f %%, %+.2f %%\n",
                it, g.g_x, g.g_z, g.r_c, c[0], c[1], c[2], 100 * r[0], 100 * r[1], 100 * r[2]);
    if (r.cwiseAbs().maxCoeff() < 0.002) break;
    Eigen::Matrix3d jac;
    const double step = 0.15;
    for (int k = 0; k < 3; ++k) {
      MountGeometry gk = g;
      const char* names[] = {"g_x", "g_z", "r_c"};
      gk.set(names[k], *g.get(names[k]) + step);
      jac.col(k) = (stiffness(gk) - c).cwiseQuotient(kMeasured) / step;
    }
    const Eigen::Vector3d d = jac.colPivHouseholderQr().solve(r);
    g.g_x -= d[0];
    g.g_z -= d[1];
    g.r_c -= d[2];
  }
  return 0;
}

// ---- drawings -------------------------------------------------------------

struct Svg {
  double scale = 12.0;  // px per mm
  double cx = 0, cy = 0;
  std::string body;
  double X(double x) const { return cx + scale * x; }
  double Y(double z) const { return cy - scale * z; }
  void path(const std::vector<Eigen::Vector2d>& p, const std::string& style, bool closed = true) {
    std::string d;
    for (std::size_t i = 0; i < p.size(); ++i) d += fmt::format("{}{:.2f},{:.2f} ", i ? "L" : "M", X(p[i].x()), Y(p[i].y()));
    body += fmt::format("<path d=\"{}{}\" style=\"{}\"/>\n", d, closed ? "Z" : "", style);
  }
  void line(double x0, double z0, double x1, double z1, const std::string& style) {
    body += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" style=\"{}\"/>\n", X(x0), Y(z0), X(x1),
                        Y(z1), style);
  }
  void text(double x, double z, const std::string& s, const std::string& anchor = "middle", int size = 15) {
    body += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-family=\"sans-serif\" font-size=\"{}\" text-anchor=\"{}\">{}</text>\n",
                        X(x), Y(z), size, anchor, s);
  }
  // A dimension: a line with arrow heads at both ends.
  void dimension(double x0, double z0, double x1, double z1) {
    line(x0, z0, x1, z1, "stroke:#000;stroke-width:1.2;marker-start:url(#arrow);marker-end:url(#arrow)");
  }
};

std::vector<Eigen::Vector2d> arc(double r, double a0, double a1, int n = 24) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    p.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return p;
}
double chord(double r, double o) { return std::sqrt(std::max(0.0, r * r - o * o)); }

std::vector<Eigen::Vector2d> mirrored(const std::vector<Eigen::Vector2d>& p, double sx, double sz) {
  std::vector<Eigen::Vector2d> q;
  for (const auto& v : p) q.emplace_back(sx * v.x(), sz * v.y());
  return q;
}

// Metal parts: the housing ring with its four lugs, and the cross core.
void draw_metal(Svg& s, const MountGeometry& g) {
  const double r = g.D / 2, a = g.h1 / 2, b = g.h2 / 2;
  const std::string steel = "fill:#c9d3dd;stroke:#3a4a5a;stroke-width:1.3";
  const std::string core = "fill:#e8c8a0;stroke:#6a4a2a;stroke-width:1.3";
  s.body += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" style=\"fill:none;stroke:#c9d3dd;stroke-width:{:.2f}\"/>\n",
                        s.X(0), s.Y(0), s.scale * (r + 2.0), s.scale * 4.0);
  for (double rr : {r, r + 4.0})
    s.body += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" style=\"fill:none;stroke:#3a4a5a;stroke-width:1.3\"/>\n",
                          s.X(0), s.Y(0), s.scale * rr);
  const double xl = b + g.t_l2, zl = a + g.t_l1;
  std::vector<Eigen::Vector2d> lug = {{xl, zl}, {chord(r, zl), zl}};
  for (const auto& p : arc(r, std::atan2(zl, chord(r, zl)), std::atan2(chord(r, xl), xl))) lug.push_back(p);
  lug.emplace_back(xl, chord(r, xl));
  for (double sx : {1.0, -1.0})
    for (double sz : {1.0, -1.0}) s.path(mirrored(lug, sx, sz), steel);
  const double rh = r - g.g_x, rv = r - g.g_z;
  const double xh = chord(rh, a), zv = chord(rv, b);
  std::vector<Eigen::Vector2d> c;
  auto add = [&](const std::vector<Eigen::Vector2d>& p) { c.insert(c.end(), p.begin(), p.end()); };
  c.emplace_back(b, a);
  c.emplace_back(xh, a);
  add(arc(rh, std::asin(a / rh), -std::asin(a / rh), 12));
  c.emplace_back(b, -a);
  c.emplace_back(b, -zv);
  add(arc(rv, -std::acos(b / rv), -std::numbers::pi + std::acos(b / rv), 12));
  c.emplace_back(-b, -a);
  c.emplace_back(-xh, -a);
  add(arc(rh, std::numbers::pi + std::asin(a / rh), std::numbers::pi - std::asin(a / rh), 12));
  c.emplace_back(-b, a);
  c.emplace_back(-b, zv);
  add(arc(rv, std::numbers::pi - std::acos(b / rv), std::acos(b / rv), 12));
  s.path(c, core);
}

// The rubber as the mid-plane faces of the mesh, mirrored into the four quadrants.
void draw_rubber(Svg& s, const MountMesh& m, bool edges) {
  const auto& mesh = m.mesh;
  const std::set<int> housing(m.housing_nodes.begin(), m.housing_nodes.end());
  const std::set<int> core(m.core_nodes.begin(), m.core_nodes.end());
  const int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  const std::string fill = edges ? "fill:#5a5a5a;stroke:#ffffff;stroke-width:0.5" : "fill:#4a4a4a;stroke:#4a4a4a;stroke-width:0.3";
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto n = mesh.element(e);
    for (const auto& f : faces) {
      bool mid = true;
      for (int k : f) mid = mid && std::abs(mesh.nodes[static_cast<std::size_t>(n[static_cast<std::size_t>(k)])].y()) < 1e-9;
      if (!mid) continue;
      std::vector<Eigen::Vector2d> tri;
      for (int k : f) {
        const auto& x = mesh.nodes[static_cast<std::size_t>(n[static_cast<std::size_t>(k)])];
        tri.emplace_back(x.x(), x.z());
      }
      for (double sx : {1.0, -1.0})
        for (double sz : {1.0, -1.0}) s.path(mirrored(tri, sx, sz), fill);
      if (!edges) continue;
      for (int i = 0; i < 3; ++i) {  // bonded edges
        const int p = n[static_cast<std::size_t>(f[i])], q = n[static_cast<std::size_t>(f[(i + 1) % 3])];
        const char* colour = housing.count(p) && housing.count(q) ? "#1f5fbf" : core.count(p) && core.count(q) ? "#c0392b" : nullptr;
        if (!colour) continue;
        const auto& xp = mesh.nodes[static_cast<std::size_t>(p)];
        const auto& xq = mesh.nodes[static_cast<std::size_t>(q)];
        for (double sx : {1.0, -1.0})
          for (double sz : {1.0, -1.0})
            s.line(sx * xp.x(), sz * xp.z(), sx * xq.x(), sz * xq.z(), fmt::format("stroke:{};stroke-width:2", colour));
      }
    }
  }
}

std::string svg_document(const Svg& s, int width, int height, const std::string& title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">\n"
      "<title>{}</title>\n<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" "
      "markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\"/></marker></defs>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
      width, height, width, height, title, s.body);
}

int write(const std::string& path, const std::string& content) {
  std::ofstream f(path);
  f << content;
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

int drawing(const std::string& path) {
  const auto g = MountGeometry::reference();
  const auto m = build_mount_mesh(g, {});
  const double r = g.D / 2, a = g.h1 / 2, b = g.h2 / 2;
  Svg s;
  s.scale = 10;
  s.cx = 420;
  s.cy = 370;
  draw_metal(s, g);
  draw_rubber(s, m, false);
  s.body += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" style=\"fill:none;stroke:#888;stroke-dasharray:5,4\"/>\n",
                        s.X(0), s.Y(0), s.scale * g.r_c);
  // Dimensions.
  const double d45 = r / std::sqrt(2.0);
  s.dimension(-d45, -d45, d45, d45);
  s.text(4.0, 1.5, "D", "start");
  s.dimension(-15.5, -a, -15.5, a);
  s.text(-14.5, -1.0, "h1", "start");
  s.dimension(-b, -15.0, b, -15.0);
  s.text(-3.5, -14.0, "h2", "end");
  const std::string leader = "stroke:#000;stroke-width:0.8";
  s.line(r - 4.5, a + g.t_l1 / 2, r + 8.0, a + 6.0, leader);
  s.text(r + 8.5, a + 5.6, "t_l1: rubber layer on the horizontal arm", "start", 14);
  s.line(b + g.t_l2 / 2, r - 4.5, r + 8.0, r + 1.0, leader);
  s.text(r + 8.5, r + 0.6, "t_l2: rubber layer on the vertical arm", "start", 14);
  s.line(r - g.g_x / 2, -1.0, r + 8.0, -6.0, leader);
  s.text(r + 8.5, -6.4, "g_x: tip clearance, horizontal arm", "start", 14);
  s.line(1.0, -(r - g.g_z / 2), r + 8.0, -(r + 0.5), leader);
  s.text(r + 8.5, -(r + 0.9), "g_z: tip clearance, vertical arm", "start", 14);
  s.line(g.r_c * std::cos(2.55), g.r_c * std::sin(2.55), -r - 2.0, r - 2.0, leader);
  s.text(-r - 2.5, r - 1.0, "r_c: relief radius", "end", 14);
  s.text(r + 8.5, 2.0, "housing (fixed)", "start", 14);
  s.line(r + 2.0, 2.5, r + 8.0, 2.3, leader);
  s.text(r + 8.5, -2.2, "core (loaded)", "start", 14);
  s.line(r - 8.0, -2.0, r + 8.0, -2.6, leader);
  s.line(-r - 3, -r - 3, -r + 3, -r - 3, "stroke:#000;stroke-width:1;marker-end:url(#arrow)");
  s.line(-r - 3, -r - 3, -r - 3, -r + 3, "stroke:#000;stroke-width:1;marker-end:url(#arrow)");
  s.text(-r + 4.2, -r - 3.6, "x", "start", 14);
  s.text(-r - 3, -r + 4.0, "z", "middle", 14);
  s.text(0.0, r + 7.0, "section x-z (the mount axis y points out of the page)", "middle", 15);
  // Side view: the thickness t along y.
  Svg side = s;
  side.body.clear();
  const double y0 = 76.0;
  side.path({{y0, -r - 4}, {y0 + g.t, -r - 4}, {y0 + g.t, r + 4}, {y0, r + 4}}, "fill:#c9d3dd;stroke:#3a4a5a;stroke-width:1.3");
  side.path({{y0, -a}, {y0 + g.t, -a}, {y0 + g.t, a}, {y0, a}}, "fill:#e8c8a0;stroke:#6a4a2a;stroke-width:1.3");
  for (double sz : {1.0, -1.0})
    side.path({{y0, sz * a}, {y0 + g.t, sz * a}, {y0 + g.t, sz * (a + g.t_l1)}, {y0, sz * (a + g.t_l1)}},
              "fill:#4a4a4a;stroke:#4a4a4a");
  side.dimension(y0, -r - 7, y0 + g.t, -r - 7);
  side.text(y0 + g.t / 2, -r - 9.8, "t");
  side.text(y0 + g.t / 2, r + 7.0, "side view y-z, cut at x = 15 mm", "middle", 15);
  s.body += side.body;
  return write(path, svg_document(s, 1480, 700, "Cross-core rubber mount: section and side view"));
}

int mesh_picture(const std::string& path) {
  const auto g = MountGeometry::reference();
  const auto m = build_mount_mesh(g, {});
  const double r = g.D / 2;
  Svg s;
  s.scale = 12;
  s.cx = 330;
  s.cy = 340;
  draw_metal(s, g);
  draw_rubber(s, m, true);
  // One quadrant enlarged, clipped to a window.
  Svg zoom;
  zoom.scale = 34;
  zoom.cx = 700 - zoom.scale * 6.5;
  zoom.cy = 40 + zoom.scale * 20.5;
  draw_metal(zoom, g);
  draw_rubber(zoom, m, true);
  s.body += "<clipPath id=\"window\"><rect x=\"700\" y=\"40\" width=\"520\" height=\"560\"/></clipPath>\n";
  s.body += "<g clip-path=\"url(#window)\">\n" + zoom.body + "</g>\n";
  s.body += "<rect x=\"700\" y=\"40\" width=\"520\" height=\"560\" style=\"fill:none;stroke:#000\"/>\n";
  s.text(0.0, -(r + 5.5), "mid-plane y = 0, mirrored into the four quadrants", "middle", 14);
  s.body += fmt::format(
      "<text x=\"960\" y=\"625\" font-family=\"sans-serif\" font-size=\"14\" text-anchor=\"middle\">the computed eighth: "
      "{} tet10 elements, {} nodes</text>\n<text x=\"960\" y=\"645\" font-family=\"sans-serif\" font-size=\"14\" "
      "text-anchor=\"middle\">edges bonded to the housing in blue, to the core in red</text>\n",
      m.mesh.element_count(), m.mesh.node_count());
  return write(path, svg_document(s, 1240, 680, "Rubber mount mesh, default settings"));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    if (cmd == "convergence") return convergence();
    if (cmd == "sensitivity") return sensitivity();
    if (cmd == "calibrate") return calibrate();
    if (cmd == "drawing" && argc > 2) return drawing(argv[2]);
    if (cmd == "mesh" && argc > 2) return mesh_picture(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rubber_mount_study: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: rubber_mount_study convergence|sensitivity|calibrate|drawing FILE.svg|mesh FILE.svg\n");
  return 2;
}
