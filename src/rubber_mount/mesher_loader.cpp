// Loads the gmsh mesher plugin on first use (mount_mesh_gmsh.hpp).
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mount_mesh_gmsh.hpp"
#include "solspace/fem/error.hpp"

// gmsh's own leaks (see src/fem/gmsh_session.cpp), for LeakSanitizer, which
// reads this from the program: the plugin's copy is hidden.
extern "C" const char* __lsan_default_suppressions();
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() { return "leak:libgmsh.so\nleak:libTKernel.so\n"; }

namespace solspace::rubber_mount {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPlugin = "libsolspace_gmsh_mesher.so";

// Where the plugin may be: $SOLSPACE_PLUGIN_DIR, the program's ../lib (the
// build tree and an installed tree), and the build tree this was built in.
std::vector<fs::path> plugin_candidates() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SOLSPACE_PLUGIN_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "lib");
  dirs.emplace_back(SOLSPACE_PLUGIN_DIR);
  std::vector<fs::path> out;
  for (const auto& d : dirs) out.push_back(d / kPlugin);
  return out;
}

struct Loaded {
  MountMesher mesher = nullptr;
  std::string error;
};

Loaded load() {
  Loaded l;
  std::string tried;
  for (const auto& path : plugin_candidates()) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path.string();
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      l.error = fmt::format("cannot load the gmsh mesher {}: {}", path.string(), dlerror());
      return l;
    }
    using Entry = MountMesher (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "solspace_gmsh_mesher"));
    if (!entry) {
      l.error = fmt::format("{} has no entry point solspace_gmsh_mesher", path.string());
      return l;
    }
    l.mesher = entry();
    return l;
  }
  l.error = fmt::format("the gmsh mesher {} was not found (looked for {}; set SOLSPACE_PLUGIN_DIR to its folder)", kPlugin, tried);
  return l;
}

}  // namespace

MountMesher gmsh_mesher() {
  static const Loaded loaded = load();  // once, thread-safe
  if (!loaded.mesher) throw fem::MeshError(loaded.error);
  return loaded.mesher;
}

}  // namespace solspace::rubber_mount
