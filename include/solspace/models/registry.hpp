#pragma once
// The model registry: `[model] type = "NAME"` in a problem file is looked up
// here. A new model type is one file with a factory, registered in
// src/problem/builtin_models.cpp.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "solspace/core/problem.hpp"
#include "solspace/models/model.hpp"

namespace solspace {

// What a factory sees. The problem is complete except for its QoIs, which the
// model defines (its output names); `qoi_tables` are the file's [[qoi]] entries.
struct ModelContext {
  const Problem& problem;
  const toml::table& model_table;          // the [model] table
  const toml::array* qoi_tables = nullptr; // [[qoi]], may be null
  std::string file;                        // for messages
  std::filesystem::path base_dir;          // relative paths in [model] resolve here
};

using ModelFactory = std::function<Model(const ModelContext&)>;

struct ModelType {
  std::string name;
  std::string summary;
  ModelFactory factory;
  std::vector<std::string> qoi_keys;  // keys a [[qoi]] entry may add for this model (e.g. "expression")
  // Optional: called once the whole problem is read (requirements included,
  // which the factory cannot see, because they name the model's QoIs). For
  // models whose values depend on the requirements, such as the conservative
  // GP surrogate. Returns the model to use; may throw InputError.
  std::function<Model(Model, const Problem&)> bind_problem = {};
};

// Registering a name twice replaces the factory (tests use this).
void register_model_type(ModelType type);
const ModelType* find_model_type(const std::string& name);
std::vector<std::string> model_type_names();

}  // namespace solspace
