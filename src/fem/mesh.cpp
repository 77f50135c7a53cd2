#include "solspace/fem/mesh.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "element.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/fem/error.hpp"

namespace solspace::fem {

namespace {
constexpr EnumName<ElementType> kElementTypes[] = {{ElementType::tet4, "tet4"}, {ElementType::tet10, "tet10"}};
}  // namespace

std::string to_string(ElementType type) { return std::string(name_of(kElementTypes, type)); }
std::optional<ElementType> element_type_from_string(std::string_view name) { return value_of(kElementTypes, name); }
int nodes_per_element(ElementType type) { return type == ElementType::tet4 ? 4 : 10; }

std::size_t Mesh::element_count() const {
  return connectivity.size() / static_cast<std::size_t>(nodes_per_element(type));
}

std::span<const int> Mesh::element(std::size_t e) const {
  const auto n = static_cast<std::size_t>(nodes_per_element(type));
  return {connectivity.data() + e * n, n};
}

namespace {
std::vector<Eigen::Vector3d> element_coords(const Mesh& mesh, std::size_t e) {
  std::vector<Eigen::Vector3d> x;
  for (int n : mesh.element(e)) x.push_back(mesh.nodes[static_cast<std::size_t>(n)]);
  return x;
}
}  // namespace

double Mesh::volume() const {
  double v = 0.0;
  for (std::size_t e = 0; e < element_count(); ++e) v += element_volume(type, element_coords(*this, e));
  return v;
}

bool Mesh::IsValid(std::string* why) const {
  const auto n = static_cast<std::size_t>(nodes_per_element(type));
  if (connectivity.size() % n != 0) {
    if (why) *why = fmt::format("connectivity has {} entries, not a multiple of {}", connectivity.size(), n);
    return false;
  }
  for (std::size_t i = 0; i < connectivity.size(); ++i) {
    if (connectivity[i] < 0 || static_cast<std::size_t>(connectivity[i]) >= nodes.size()) {
      if (why) *why = fmt::format("element {} refers to node {}, outside 0..{}", i / n, connectivity[i], nodes.size() - 1);
      return false;
    }
  }
  for (std::size_t e = 0; e < element_count(); ++e) {
    try {
      (void)element_volume(type, element_coords(*this, e));
    } catch (const MeshError& err) {
      if (why) *why = fmt::format("element {}: {}", e, err.what());
      return false;
    }
  }
  return true;
}

std::vector<int> select_nodes(const Mesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& predicate) {
  std::vector<int> out;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (predicate(mesh.nodes[i])) out.push_back(static_cast<int>(i));
  return out;
}

Mesh to_quadratic(const Mesh& linear) {
  if (linear.type != ElementType::tet4) throw MeshError("to_quadratic: the mesh is not made of tet4 elements");
  constexpr std::array<std::array<int, 2>, 6> edges = {{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}}};
  Mesh out;
  out.type = ElementType::tet10;
  out.nodes = linear.nodes;
  std::map<std::pair<int, int>, int> mid;
  out.connectivity.reserve(linear.element_count() * 10);
  for (std::size_t e = 0; e < linear.element_count(); ++e) {
    const auto c = linear.element(e);
    out.connectivity.insert(out.connectivity.end(), c.begin(), c.end());
    for (const auto& edge : edges) {
      int a = c[static_cast<std::size_t>(edge[0])];
      int b = c[static_cast<std::size_t>(edge[1])];
      const auto key = std::minmax(a, b);
      auto [it, inserted] = mid.try_emplace({key.first, key.second}, static_cast<int>(out.nodes.size()));
      if (inserted) {
        const Eigen::Vector3d m = 0.5 * (linear.nodes[static_cast<std::size_t>(a)] + linear.nodes[static_cast<std::size_t>(b)]);
        out.nodes.push_back(m);
      }
      out.connectivity.push_back(it->second);
    }
  }
  return out;
}

Mesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::array<int, 3>& cells,
              ElementType type) {
  for (int d = 0; d < 3; ++d) {
    if (cells[static_cast<std::size_t>(d)] < 1) throw MeshError("box_mesh: every direction needs at least one cell");
    if (!(hi[d] > lo[d])) throw MeshError("box_mesh: hi must exceed lo in every direction");
  }
  const int nx = cells[0], ny = cells[1], nz = cells[2];
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  Mesh m;
  m.type = ElementType::tet4;
  m.nodes.resize(static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1)));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.nodes[static_cast<std::size_t>(id(i, j, k))] =
            Eigen::Vector3d(lo.x() + (hi.x() - lo.x()) * i / nx, lo.y() + (hi.y() - lo.y()) * j / ny,
                            lo.z() + (hi.z() - lo.z()) * k / nz);
  // Kuhn: the six paths from corner 000 to corner 111 along the cell's edges.
  std::array<int, 3> perm = {0, 1, 2};
  std::vector<std::array<int, 3>> paths;
  do paths.push_back(perm);
  while (std::next_permutation(perm.begin(), perm.end()));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : paths) {
          std::array<int, 3> at = {i, j, k};
          std::array<int, 4> tet{};
          tet[0] = id(at[0], at[1], at[2]);
          for (int s = 0; s < 3; ++s) {
            ++at[static_cast<std::size_t>(p[static_cast<std::size_t>(s)])];
            tet[static_cast<std::size_t>(s + 1)] = id(at[0], at[1], at[2]);
          }
          const auto& x = m.nodes;
          const Eigen::Vector3d a = x[static_cast<std::size_t>(tet[1])] - x[static_cast<std::size_t>(tet[0])];
          const Eigen::Vector3d b = x[static_cast<std::size_t>(tet[2])] - x[static_cast<std::size_t>(tet[0])];
          const Eigen::Vector3d c = x[static_cast<std::size_t>(tet[3])] - x[static_cast<std::size_t>(tet[0])];
          if (a.cross(b).dot(c) < 0.0) std::swap(tet[1], tet[2]);
          m.connectivity.insert(m.connectivity.end(), tet.begin(), tet.end());
        }
  return type == ElementType::tet4 ? m : to_quadratic(m);
}

}  // namespace solspace::fem
