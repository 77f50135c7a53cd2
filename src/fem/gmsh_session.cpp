#include "solspace/fem/gmsh_session.hpp"

#include <chrono>

#include <fmt/format.h>
#include <gmsh.h>

#include "solspace/fem/error.hpp"

// gmsh 4.8 leaks memory in its OpenCASCADE extrusion (the attributes of the
// swept entities) and when a Delaunay triangulation fails. LeakSanitizer
// would fail every program that meshes; these leaks are gmsh's, so every
// program linking this file tells LeakSanitizer to ignore allocations made
// inside gmsh and OpenCASCADE. Unused outside sanitizer builds. Weak: the
// gmsh plugin's loader (src/rubber_mount/mesher_loader.cpp) defines the same,
// since LeakSanitizer reads it from the program, not from the plugin.
extern "C" const char* __lsan_default_suppressions();
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() { return "leak:libgmsh.so\nleak:libTKernel.so\n"; }

namespace solspace::fem {
namespace {

std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

// Called with the mutex held. gmsh is initialised once for the process and
// never finalised: finalising from a static destructor races with other
// static destructors, and the OS reclaims everything at exit.
void ensure_initialized() {
  static bool initialized = false;
  if (initialized) return;
  gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
  gmsh::option::setNumber("General.Terminal", 0);
  // gmsh's API sets AbortOnError = 2: errors throw. But some are raised inside
  // OpenMP regions (2D meshing), where an exception cannot leave and the
  // process terminates. With 0, errors are only logged; run() turns logged
  // errors into MeshError.
  gmsh::option::setNumber("General.AbortOnError", 0);
  gmsh::option::setNumber("General.Verbosity", 1);  // errors only
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads1D", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads3D", 1);
  initialized = true;
}

}  // namespace

GmshSession::GmshSession() {
  const auto t0 = std::chrono::steady_clock::now();
  lock_ = std::unique_lock<std::mutex>(gmsh_mutex());
  wait_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run("initialising gmsh", [] {
    ensure_initialized();
    gmsh::clear();  // a fresh model, whatever a failed session left behind
    gmsh::model::add("solspace");
  });
}

GmshSession::~GmshSession() {
  try {
    gmsh::clear();
  } catch (...) {
  }
}

void GmshSession::run(const std::string& what, const std::function<void()>& body) {
  std::vector<std::string> errors;
  try {
    gmsh::logger::start();
    body();
  } catch (const std::string& message) {
    errors.push_back(message);
  } catch (const MeshError&) {
    stop_logger();
    throw;
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
  std::vector<std::string> log;
  try {
    gmsh::logger::get(log);
  } catch (...) {
  }
  stop_logger();
  for (const auto& line : log)
    if (line.rfind("Error", 0) == 0) errors.push_back(line);
  if (errors.empty()) return;
  std::string joined;
  for (const auto& e : errors) joined += (joined.empty() ? "" : "; ") + e;
  throw MeshError(fmt::format("gmsh failed while {}: {}", what, joined));
}

void GmshSession::stop_logger() {
  try {
    gmsh::logger::stop();
  } catch (...) {
  }
}

GmshVolumeMesh GmshSession::volume_mesh(ElementType type) {
  GmshVolumeMesh out;
  out.mesh.type = type;
  run("reading the volume mesh", [&] {
    const int gmsh_type = type == ElementType::tet4 ? 4 : 11;
    std::vector<std::size_t> element_tags, element_nodes;
    gmsh::model::mesh::getElementsByType(gmsh_type, element_tags, element_nodes);
    std::vector<std::size_t> other_tags, other_nodes;
    gmsh::model::mesh::getElementsByType(type == ElementType::tet4 ? 11 : 4, other_tags, other_nodes);
    if (element_tags.empty())
      throw MeshError(fmt::format("the mesh has no {} elements{}", to_string(type),
                                  other_tags.empty() ? "" : " (it has elements of the other order)"));
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
    std::unordered_map<std::size_t, std::size_t> position;
    position.reserve(node_tags.size());
    for (std::size_t i = 0; i < node_tags.size(); ++i) position.emplace(node_tags[i], i);
    out.mesh.connectivity.reserve(element_nodes.size());
    for (std::size_t tag : element_nodes) {
      auto [it, inserted] = out.node_index.try_emplace(tag, static_cast<int>(out.mesh.nodes.size()));
      if (inserted) {
        const auto p = position.find(tag);
        if (p == position.end()) throw MeshError(fmt::format("element node {} has no coordinates", tag));
        const double* c = &coords[3 * p->second];
        out.mesh.nodes.emplace_back(c[0], c[1], c[2]);
      }
      out.mesh.connectivity.push_back(it->second);
    }
  });
  return out;
}

std::vector<int> GmshSession::surface_nodes(const GmshVolumeMesh& mesh, int surface_tag) {
  std::vector<int> out;
  run(fmt::format("reading the nodes of surface {}", surface_tag), [&] {
    std::vector<std::size_t> tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(tags, coords, parametric, 2, surface_tag, /*includeBoundary=*/true, false);
    for (std::size_t t : tags) {
      const auto it = mesh.node_index.find(t);
      if (it != mesh.node_index.end()) out.push_back(it->second);
    }
  });
  return out;
}

}  // namespace solspace::fem
