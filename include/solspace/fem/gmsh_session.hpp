#pragma once
// gmsh keeps global state and is not thread-safe. Every use of gmsh in the
// process goes through a GmshSession, which holds a process-wide mutex for its
// lifetime, initialises gmsh once (quietly, on one thread), and works on a
// fresh model that it removes at the end. Meshing is therefore serialised,
// while the finite-element solves that follow run in parallel outside it.
//
// gmsh errors (thrown strings or logged "Error" messages) become MeshError;
// gmsh is configured never to throw from inside its OpenMP regions, where an
// exception would terminate the process.
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "solspace/fem/mesh.hpp"

namespace solspace::fem {

// The volume mesh of the current gmsh model, with the map from gmsh node tags
// to mesh node indices (only nodes used by the volume elements are kept).
struct GmshVolumeMesh {
  Mesh mesh;
  std::unordered_map<std::size_t, int> node_index;
};

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  // Runs `body` (gmsh calls); a gmsh error, thrown or logged, becomes
  // MeshError with `what` as context.
  void run(const std::string& what, const std::function<void()>& body);

  // The tetrahedra of the current model (after mesh generation, and setOrder(2) for tet10).
  GmshVolumeMesh volume_mesh(ElementType type);
  // The mesh nodes classified on a surface entity or its boundary, as mesh node indices.
  std::vector<int> surface_nodes(const GmshVolumeMesh& mesh, int surface_tag);

  // Seconds spent waiting for the mutex (other threads meshing).
  double wait_seconds() const { return wait_seconds_; }

 private:
  static void stop_logger();
  std::unique_lock<std::mutex> lock_;
  double wait_seconds_ = 0.0;
};

}  // namespace solspace::fem
