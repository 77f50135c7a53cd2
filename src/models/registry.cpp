#include "solspace/models/registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>

namespace solspace {
namespace {
struct Registry {
  std::mutex mutex;
  std::map<std::string, ModelType> types;
};
Registry& registry() {
  static Registry r;
  return r;
}
}  // namespace

void register_model_type(ModelType type) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  auto name = type.name;
  r.types[name] = std::move(type);
}

const ModelType* find_model_type(const std::string& name) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = r.types.find(name);
  return it == r.types.end() ? nullptr : &it->second;
}

std::vector<std::string> model_type_names() {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [k, v] : r.types) names.push_back(k);
  return names;
}

}  // namespace solspace
