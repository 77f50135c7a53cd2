#pragma once
// A volume mesh of tetrahedra: node coordinates and element connectivity.
// Lengths are in whatever unit the caller uses (the rubber mount uses mm);
// the solver never assumes one.
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace solspace::fem {

// tet4: linear tetrahedron (constant strain).
// tet10: quadratic tetrahedron. Node order is gmsh's (element type 11):
//   corners 0..3, then the mid-edge nodes of the edges
//   (0,1), (1,2), (2,0), (3,0), (3,2), (3,1).
enum class ElementType { tet4, tet10 };
std::string to_string(ElementType type);
std::optional<ElementType> element_type_from_string(std::string_view name);
int nodes_per_element(ElementType type);

struct Mesh {
  ElementType type = ElementType::tet10;
  std::vector<Eigen::Vector3d> nodes;
  std::vector<int> connectivity;  // nodes_per_element(type) indices per element

  std::size_t element_count() const;
  std::size_t node_count() const { return nodes.size(); }
  std::span<const int> element(std::size_t e) const;
  // Sum of element volumes (exact for straight-sided elements).
  double volume() const;
  // Indices in range, the connectivity a whole number of elements, every
  // element with a positive Jacobian at its integration points.
  bool IsValid(std::string* why = nullptr) const;
};

// The indices of the nodes for which `predicate` holds, ascending.
std::vector<int> select_nodes(const Mesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& predicate);

// A tet10 mesh from a tet4 mesh, with straight edges (mid-edge nodes at the
// edge midpoints, shared between elements).
Mesh to_quadratic(const Mesh& linear);

// A structured mesh of the box [lo, hi] with n[0] x n[1] x n[2] cells, each
// cut into six tetrahedra (Kuhn's triangulation, conforming across cells).
// For tests and closed-form checks, where no CAD is needed.
Mesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::array<int, 3>& cells,
              ElementType type);

}  // namespace solspace::fem
