// The gmsh half of build_mount_mesh(): built into the plugin
// libsolspace_gmsh_mesher.so (gmsh_mesher.cpp), so that a process loads gmsh
// and its libraries (OpenCASCADE, FLTK, X11: about 0.15 s of CPU at start-up)
// only when it meshes a mount.
#include "mount_mesh_gmsh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <gmsh.h>

#include "solspace/fem/error.hpp"
#include "solspace/fem/gmsh_session.hpp"

namespace solspace::rubber_mount {

namespace {

namespace occ = gmsh::model::occ;
using DimTags = gmsh::vectorpair;

int rectangle(double x0, double z0, double x1, double z1) { return occ::addRectangle(x0, z0, 0.0, x1 - x0, z1 - z0); }
int disk(double r) { return occ::addDisk(0.0, 0.0, 0.0, r, r); }

DimTags intersect(const DimTags& a, const DimTags& b) {
  DimTags out;
  std::vector<DimTags> map;
  occ::intersect(a, b, out, map);
  return out;
}
DimTags cut(const DimTags& a, const DimTags& b) {
  DimTags out;
  std::vector<DimTags> map;
  occ::cut(a, b, out, map);
  return out;
}
DimTags fuse(const DimTags& a, const DimTags& b) {
  DimTags out;
  std::vector<DimTags> map;
  occ::fuse(a, b, out, map);
  return out;
}
void append(DimTags& to, const DimTags& from) { to.insert(to.end(), from.begin(), from.end()); }

// The section in the OCC xy-plane, with OCC's y as the mount's z.
struct Section {
  DimTags rubber, housing, core;
};

Section build_section(const MountGeometry& g, bool one_quadrant) {
  const double r = g.D / 2;
  const double a = g.h1 / 2, b = g.h2 / 2;  // half height of the horizontal arm, half width of the vertical one
  const double big = r + 1.0;               // beyond the bore, clipped by the disks
  Section s;
  // Core: the two arms, each cut off at its tip radius.
  const DimTags horizontal = intersect({{2, rectangle(-big, -a, big, a)}}, {{2, disk(r - g.g_x)}});
  const DimTags vertical = intersect({{2, rectangle(-b, -big, b, big)}}, {{2, disk(r - g.g_z)}});
  s.core = fuse(horizontal, vertical);
  // Per quadrant: the L-shaped layer and the lug it is bonded to.
  DimTags lugs;
  for (int qx = one_quadrant ? 1 : -1; qx <= 1; qx += 2)
    for (int qz = one_quadrant ? 1 : -1; qz <= 1; qz += 2) {
      auto box = [&](double x0, double z0, double x1, double z1) {  // a rectangle given in quadrant I, mirrored
        const double xa = qx * x0, xb = qx * x1, za = qz * z0, zb = qz * z1;
        return rectangle(std::min(xa, xb), std::min(za, zb), std::max(xa, xb), std::max(za, zb));
      };
      const DimTags on_horizontal = intersect({{2, box(b, a, big, a + g.t_l1)}}, {{2, disk(r - g.g_x)}});
      const DimTags on_vertical = intersect({{2, box(b, a, b + g.t_l2, big)}}, {{2, disk(r - g.g_z)}});
      DimTags layer = fuse(on_horizontal, on_vertical);
      if (g.r_c > 0.0) layer = cut(layer, {{2, disk(g.r_c)}});
      append(s.rubber, layer);
      append(lugs, intersect({{2, box(b + g.t_l2, a + g.t_l1, big, big)}}, {{2, disk(r)}}));
    }
  s.housing = cut({{2, disk(r + 5.0)}}, {{2, disk(r)}});
  append(s.housing, lugs);
  return s;
}

std::set<int> boundary_curves(const std::vector<int>& faces) {
  std::set<int> curves;
  for (int f : faces) {
    DimTags b;
    gmsh::model::getBoundary({{2, f}}, b, /*combined=*/false, /*oriented=*/false, /*recursive=*/false);
    for (const auto& c : b) curves.insert(std::abs(c.second));
  }
  return curves;
}

std::vector<int> tags_of(const std::vector<DimTags>& map, std::size_t first, std::size_t count) {
  std::vector<int> tags;
  for (std::size_t i = first; i < first + count; ++i)
    for (const auto& p : map[i]) tags.push_back(p.second);
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

// The faces of each part after fragmenting them together, so that shared
// edges become single curves.
struct Parts {
  std::vector<int> rubber, housing, core;
};

Parts fragment(const Section& s) {
  DimTags all = s.rubber;
  append(all, s.housing);
  append(all, s.core);
  DimTags fragments;
  std::vector<DimTags> map;
  occ::fragment(all, {}, fragments, map);
  occ::synchronize();
  Parts p{tags_of(map, 0, s.rubber.size()), tags_of(map, s.rubber.size(), s.housing.size()),
          tags_of(map, s.rubber.size() + s.housing.size(), s.core.size())};
  for (int f : p.rubber)
    if (std::binary_search(p.housing.begin(), p.housing.end(), f) || std::binary_search(p.core.begin(), p.core.end(), f))
      throw fem::MeshError("the rubber section overlaps a metal part");
  return p;
}

// The curves of the section where the rubber is bonded to each metal part.
struct Bonds {
  std::set<int> housing, core;
};

Bonds bonded_curves(const Parts& p) {
  const auto rubber_curves = boundary_curves(p.rubber);
  const auto housing_curves = boundary_curves(p.housing);
  const auto core_curves = boundary_curves(p.core);
  Bonds b;
  for (int c : rubber_curves) {
    if (housing_curves.count(c)) b.housing.insert(c);
    if (core_curves.count(c)) b.core.insert(c);
  }
  if (b.housing.empty() || b.core.empty()) throw fem::MeshError("the rubber is not bonded to both metal parts");
  return b;
}

// The tops of `layers` layers along the axis as fractions of the length,
// graded towards the free end faces where the layers bulge: geometric
// heights with ratio `grading`.
std::vector<double> graded_heights(int layers, double grading) {
  std::vector<double> heights;
  double total = 0.0, h = 1.0;
  std::vector<double> w;
  for (int i = 0; i < layers; ++i, h /= grading) w.push_back(h);
  for (double x : w) total += x;
  double acc = 0.0;
  for (double x : w) heights.push_back((acc += x) / total);
  heights.back() = 1.0;
  return heights;
}

// Only the rubber is meshed: the metal faces go (their curves stay), and the
// rubber section is extruded along the axis, one half or both.
void extrude_rubber(const Parts& p, const MountGeometry& g, const MountMeshOptions& options) {
  DimTags metal;
  for (int f : p.housing) metal.push_back({2, f});
  for (int f : p.core) metal.push_back({2, f});
  occ::remove(metal, /*recursive=*/false);
  DimTags sources;
  for (int f : p.rubber) sources.push_back({2, f});
  // The mount's y is OCC's -z, so that extruding along -z gives y >= 0 (a
  // proper rotation of the axes, keeping the elements' orientation).
  DimTags extruded;
  const int layers = options.layer_count(g);  // per half
  const std::vector<int> counts(static_cast<std::size_t>(layers), 1);
  const std::vector<double> heights = graded_heights(layers, options.layer_grading);
  occ::extrude(sources, 0.0, 0.0, -g.t / 2, extruded, counts, heights, /*recombine=*/false);
  if (!options.half_model) occ::extrude(sources, 0.0, 0.0, g.t / 2, extruded, counts, heights, false);
  occ::synchronize();
}

// The extruded surfaces bonded to each metal part: a side surface of the
// extrusion contains the curve it was swept from.
void bonded_surfaces(const Parts& p, const Bonds& bonds, std::vector<int>& housing, std::vector<int>& core) {
  DimTags surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    if (std::binary_search(p.rubber.begin(), p.rubber.end(), tag)) continue;  // a source face (mid-plane or end)
    DimTags b;
    gmsh::model::getBoundary({{dim, tag}}, b, false, false, false);
    for (const auto& c : b) {
      if (bonds.housing.count(std::abs(c.second))) housing.push_back(tag);
      if (bonds.core.count(std::abs(c.second))) core.push_back(tag);
    }
  }
}

// Element sizes: refined towards the corners of the rubber section, where
// the bonded lines meet free surfaces and the stress is singular. gmsh's
// options are global: every one this mesh depends on is set.
void set_mesh_options(const Parts& p, const MountGeometry& g, const MountMeshOptions& options) {
  if (options.corner_size_ratio < 1.0) {
    std::set<int> corner_points;
    for (int f : p.rubber) {
      DimTags pts;
      gmsh::model::getBoundary({{2, f}}, pts, false, false, /*recursive=*/true);
      for (const auto& pt : pts)
        if (pt.first == 0) corner_points.insert(std::abs(pt.second));
    }
    const int distance = gmsh::model::mesh::field::add("Distance");
    gmsh::model::mesh::field::setNumbers(distance, "PointsList", std::vector<double>(corner_points.begin(), corner_points.end()));
    const int threshold = gmsh::model::mesh::field::add("Threshold");
    const double layer = std::min(g.t_l1, g.t_l2);
    gmsh::model::mesh::field::setNumber(threshold, "InField", distance);
    gmsh::model::mesh::field::setNumber(threshold, "SizeMin", options.size * options.corner_size_ratio);
    gmsh::model::mesh::field::setNumber(threshold, "SizeMax", options.size);
    gmsh::model::mesh::field::setNumber(threshold, "DistMin", 0.1 * layer);
    gmsh::model::mesh::field::setNumber(threshold, "DistMax", 1.0 * layer);
    gmsh::model::mesh::field::setAsBackgroundMesh(threshold);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  } else {
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  }
  gmsh::option::setNumber("Mesh.MeshSizeMax", options.size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay in the section
  gmsh::option::setNumber("Mesh.RandomFactor", 1e-9);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
  gmsh::option::setNumber("Mesh.SecondOrderLinear", 0);  // mid-edge nodes on the curved bore and relief
  gmsh::option::setNumber("Mesh.HighOrderOptimize", 0);
}

// The mesh in the mount's axes with its bonded and symmetry nodes.
void take_mesh(fem::GmshSession& session, const std::vector<int>& housing_surfaces,
               const std::vector<int>& core_surfaces, const MountGeometry& g, const MountMeshOptions& options,
               MountMesh& out) {
  fem::GmshVolumeMesh volume = session.volume_mesh(options.element);
  std::set<int> housing_nodes, core_nodes;
  for (int s : housing_surfaces)
    for (int n : session.surface_nodes(volume, s)) housing_nodes.insert(n);
  for (int s : core_surfaces)
    for (int n : session.surface_nodes(volume, s)) core_nodes.insert(n);
  out.mesh = std::move(volume.mesh);
  for (auto& x : out.mesh.nodes) x = Eigen::Vector3d(x.x(), -x.z(), x.y());
  std::vector<int> shared;
  std::set_intersection(housing_nodes.begin(), housing_nodes.end(), core_nodes.begin(), core_nodes.end(),
                        std::back_inserter(shared));
  if (!shared.empty())
    throw fem::MeshError(fmt::format("{} rubber nodes touch both metal parts: a layer has no thickness", shared.size()));
  out.housing_nodes.assign(housing_nodes.begin(), housing_nodes.end());
  out.core_nodes.assign(core_nodes.begin(), core_nodes.end());
  if (options.half_model) {
    const double tol = 1e-9 * g.D;
    for (std::size_t i = 0; i < out.mesh.nodes.size(); ++i) {
      const int n = static_cast<int>(i);
      if (std::abs(out.mesh.nodes[i].y()) < tol && !housing_nodes.count(n) && !core_nodes.count(n))
        out.symmetry_nodes.push_back(n);
    }
  }
}

}  // namespace

MountMesh build_mount_mesh_with_gmsh(const MountGeometry& g, const MountMeshOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  MountMesh out;
  out.half_model = options.half_model;
  out.one_quadrant = options.one_quadrant;

  fem::GmshSession session;
  out.wait_seconds = session.wait_seconds();
  std::vector<int> housing_surfaces, core_surfaces;
  session.run("building and meshing the rubber mount", [&] {
    const Parts parts = fragment(build_section(g, options.one_quadrant));
    const Bonds bonds = bonded_curves(parts);
    extrude_rubber(parts, g, options);
    bonded_surfaces(parts, bonds, housing_surfaces, core_surfaces);
    set_mesh_options(parts, g, options);
    gmsh::model::mesh::generate(3);
    if (options.element == fem::ElementType::tet10) gmsh::model::mesh::setOrder(2);
  });
  take_mesh(session, housing_surfaces, core_surfaces, g, options, out);
  out.mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace solspace::rubber_mount
