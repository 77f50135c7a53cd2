// MountMeshOptions: built into the rubber_mount library and into the gmsh
// mesher (the plugin's code uses layer_count()).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "solspace/rubber_mount/mount_mesh.hpp"

namespace solspace::rubber_mount {

bool MountMeshOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(size) && size > 0.0)) {
    if (why) *why = fmt::format("mesh size must be positive (got {})", size);
    return false;
  }
  if (!(corner_size_ratio > 0.0 && corner_size_ratio <= 1.0)) {
    if (why) *why = fmt::format("corner_size_ratio must lie in (0, 1] (got {})", corner_size_ratio);
    return false;
  }
  if (!(layer_grading >= 1.0 && layer_grading <= 3.0)) {
    if (why) *why = fmt::format("layer_grading must lie in [1, 3] (got {})", layer_grading);
    return false;
  }
  if (layers < 0) {
    if (why) *why = fmt::format("layers must be 0 (automatic) or positive (got {})", layers);
    return false;
  }
  return true;
}

int MountMeshOptions::layer_count(const MountGeometry& g) const {
  if (layers > 0) return layers;
  return std::max(2, static_cast<int>(std::ceil(g.t / 2 / (2.0 * size) - 1e-9)));
}

}  // namespace solspace::rubber_mount
