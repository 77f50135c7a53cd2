#include "solspace/rubber_mount/model.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/rubber_mount/stiffness.hpp"

namespace solspace::rubber_mount {
namespace {

std::string known_parameters() {
  std::string s;
  for (const auto& n : MountGeometry::parameter_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

bool RubberMountOptions::IsValid(std::string* why) const {
  std::string reason;
  auto valid = [&](bool ok, const char* part) {
    if (!ok && why) *why = part + (": " + reason);
    return ok;
  };
  return valid(material.IsValid(&reason), "material") && valid(mesh.IsValid(&reason), "mesh") &&
         valid(solver.IsValid(&reason), "solver") && valid(reference.IsValid(&reason), "reference geometry");
}

RubberMountModel::RubberMountModel(RubberMountOptions options, const std::vector<std::string>& variables)
    : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("rubber_mount: " + why);
  const auto& names = MountGeometry::parameter_names();
  for (const auto& v : variables) {
    if (std::find(names.begin(), names.end(), v) == names.end()) {
      const auto guess = did_you_mean(v, names);
      throw InputError(fmt::format("rubber_mount: variable '{}' is not a rubber-mount parameter{}; the parameters are {}",
                                   v, guess,
                                   known_parameters()));
    }
    if (std::count(variables.begin(), variables.end(), v) > 1)
      throw InputError(fmt::format("rubber_mount: variable '{}' appears twice", v));
    parameters_.push_back(v);
  }
}

MountGeometry RubberMountModel::geometry(std::span<const double> design) const {
  MountGeometry g = options_.reference;
  for (std::size_t j = 0; j < parameters_.size() && j < design.size(); ++j) g.set(parameters_[j], design[j]);
  return g;
}

void RubberMountModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  if (static_cast<std::size_t>(designs.cols()) != parameters_.size())
    throw std::invalid_argument(fmt::format("rubber_mount: designs have {} columns, the model has {} variables",
                                            designs.cols(), parameters_.size()));
  for (Eigen::Index i = 0; i < designs.rows(); ++i) {
    const auto row = static_cast<std::size_t>(i);
    const MountGeometry g = geometry(row_span(designs, i));
    std::string why;
    if (!g.IsValid(&why)) {
      out.fail(row, "invalid mount geometry: " + why);
      continue;
    }
    try {
      const MountStiffness s = compute_stiffness(g, options_.material, options_.mesh, options_.solver);
      out.values(i, 0) = s.c_x;
      out.values(i, 1) = s.c_z;
      out.values(i, 2) = s.c_ry;
    } catch (const RuntimeError& e) {  // MeshError, SingularSystemError, ConstraintError
      out.fail(row, fmt::format("rubber mount FE model failed: {}", e.what()));
    }
  }
}

Model make_rubber_mount_model(const ModelContext& context) {
  const TomlReader r(context.model_table, context.file, "[model]");
  r.reject_unknown_keys({"type", "mesh_size", "corner_size_ratio", "layers", "element", "youngs_modulus",
                         "poisson_ratio", "reference"});
  RubberMountOptions o;
  o.mesh.size = r.number_or("mesh_size", o.mesh.size);
  o.mesh.corner_size_ratio = r.number_or("corner_size_ratio", o.mesh.corner_size_ratio);
  const auto layers = r.integer_or("layers", o.mesh.layers);
  if (layers < 0 || layers > 1000) r.fail("layers", fmt::format("expected 0 (automatic) or a positive count, got {}", layers));
  o.mesh.layers = static_cast<int>(layers);
  const std::string element = r.string_or("element", "tet10");
  const auto type = fem::element_type_from_string(element);
  if (!type) r.fail("element", fmt::format("expected \"tet10\" or \"tet4\", got \"{}\"", element));
  o.mesh.element = *type;
  o.material.youngs_modulus = r.number_or("youngs_modulus", o.material.youngs_modulus);
  o.material.poisson_ratio = r.number_or("poisson_ratio", o.material.poisson_ratio);
  if (const toml::table* ref = r.optional_table("reference")) {
    const TomlReader rr(*ref, context.file, "[model.reference]");
    rr.reject_unknown_keys(MountGeometry::parameter_names());
    for (const auto& name : MountGeometry::parameter_names())
      if (rr.has(name)) o.reference.set(name, rr.number(name));
  }
  std::string why;
  if (!o.material.IsValid(&why)) r.fail("youngs_modulus", why);
  if (!o.mesh.IsValid(&why)) r.fail("mesh_size", why);
  if (!o.reference.IsValid(&why)) r.fail("reference", "the reference geometry is invalid: " + why);

  std::vector<std::string> names;
  for (const auto& v : context.problem.variables) {
    if (!v.unit.empty() && v.unit != "mm")
      throw InputError(fmt::format("{}: rubber_mount: variable '{}' has unit '{}'; the mount's parameters are in mm",
                                   context.file, v.name, v.unit));
    names.push_back(v.name);
  }
  try {
    return Model(RubberMountModel(std::move(o), names));
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", context.file, e.what()));
  }
}

ModelType rubber_mount_model_type() {
  return {"rubber_mount",
          "finite-element bonded rubber mount (gmsh + quadratic tetrahedra): c_x, c_z [kN/mm], c_ry [N m/deg]",
          make_rubber_mount_model,
          {}};
}

}  // namespace solspace::rubber_mount
