#include "solspace/surrogate/surrogate_file.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"

namespace solspace {

using Json = nlohmann::ordered_json;

namespace {

// nlohmann writes doubles in a form that reads back to the same bits
// (Grisu2 with round-trip guarantee) and reads them with strtod.
Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json vector_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Json matrix_json(const Eigen::MatrixXd& m) {  // an array of rows
  Json a = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(vector_json(m.row(i).transpose()));
  return a;
}

Json accuracy_json(const AccuracyReport& r) {
  Json j;
  j["rows"] = r.rows;
  Json q = Json::object();
  for (const auto& a : r.qois)
    q[a.name] = {{"rmse", number_or_null(a.rmse)}, {"r2", number_or_null(a.r2)}, {"max_error", number_or_null(a.max_error)}};
  j["qoi"] = std::move(q);
  if (r.misclassification) {
    const auto& m = *r.misclassification;
    Json per = Json::object();
    for (std::size_t i = 0; i < m.requirement_ids.size(); ++i) per[m.requirement_ids[i]] = number_or_null(m.requirement_rates[i]);
    j["misclassification"] = {{"rate", number_or_null(m.rate)}, {"wrong", m.wrong}, {"false_good", m.false_good},
                              {"false_bad", m.false_bad}, {"by_requirement", std::move(per)}};
  } else {
    j["misclassification"] = nullptr;
  }
  return j;
}

void require_finite(const Surrogate& s) {
  auto check = [&](double v, const std::string& what) {
    if (!std::isfinite(v)) throw RuntimeError(fmt::format("surrogate: {} is not finite; the model cannot be saved", what));
  };
  for (const auto& out : s.outputs()) {
    check(out.mean, out.name + " scaling");
    check(out.sd, out.name + " scaling");
    if (const auto* net = std::get_if<MlpNetwork>(&out.regressor)) {
      for (std::size_t l = 0; l < net->weights().size(); ++l) {
        if (!net->weights()[l].allFinite() || !net->biases()[l].allFinite())
          check(std::numeric_limits<double>::quiet_NaN(), fmt::format("a weight of {} layer {}", out.name, l + 1));
      }
    } else {
      const auto& gp = std::get<GaussianProcess>(out.regressor);
      if (!gp.alpha().allFinite() || !gp.beta().allFinite() || !std::isfinite(gp.variance()))
        check(std::numeric_limits<double>::quiet_NaN(), "a GP coefficient of " + out.name);
    }
  }
}

}  // namespace

std::string surrogate_to_json(const Surrogate& s, int indent) {
  require_finite(s);
  Json j;
  j["format"] = std::string(kSurrogateFormat);
  j["version"] = kSurrogateFormatVersion;
  j["kind"] = std::string(to_string(s.kind()));
  Json inputs = Json::array();
  for (const auto& in : s.inputs())
    inputs.push_back({{"name", in.name}, {"lower", in.lower}, {"upper", in.upper}, {"data_min", in.data_min}, {"data_max", in.data_max}});
  j["inputs"] = std::move(inputs);
  Json outputs = Json::array();
  for (const auto& out : s.outputs()) {
    Json o = {{"name", out.name}, {"mean", out.mean}, {"sd", out.sd}};
    if (const auto* net = std::get_if<MlpNetwork>(&out.regressor)) {
      Json layers = Json::array();
      for (std::size_t l = 0; l < net->weights().size(); ++l)
        layers.push_back({{"weights", matrix_json(net->weights()[l])}, {"biases", vector_json(net->biases()[l])}});
      o["mlp"] = {{"activation", std::string(to_string(net->activation()))}, {"layers", std::move(layers)}};
    } else {
      const auto& gp = std::get<GaussianProcess>(out.regressor);
      Json ls = Json::array();
      for (double l : gp.hyperparameters().length_scales) ls.push_back(l);
      o["gp"] = {{"kernel", std::string(to_string(gp.kernel()))},
                 {"mean", std::string(to_string(gp.mean_function()))},
                 {"length_scales", std::move(ls)},
                 {"nugget", gp.hyperparameters().nugget},
                 {"variance", gp.variance()},
                 {"beta", vector_json(gp.beta())},
                 {"alpha", vector_json(gp.alpha())},
                 {"points", matrix_json(gp.training_inputs())}};
    }
    outputs.push_back(std::move(o));
  }
  j["outputs"] = std::move(outputs);
  Json reqs = Json::array();
  for (const auto& r : s.requirements()) {
    Json o = {{"id", r.id}, {"qoi", r.qoi}};
    if (r.min) o["min"] = *r.min;
    if (r.max) o["max"] = *r.max;
    o["scale"] = r.scale;
    o["group"] = r.group;
    reqs.push_back(std::move(o));
  }
  j["requirements"] = std::move(reqs);
  const auto& p = s.provenance();
  Json prov = {{"source", p.source}, {"rows", p.rows}, {"skipped", p.skipped}, {"seed", p.seed},
               {"options", p.options}, {"training_seconds", number_or_null(p.training_seconds)}, {"folds", p.folds}};
  prov["cross_validation"] = p.cross_validation ? accuracy_json(*p.cross_validation) : Json(nullptr);
  j["provenance"] = std::move(prov);
  return j.dump(indent) + "\n";
}

namespace {

// Reads the JSON tree with messages that name the file and the field.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", source_, path, what));
  }
  static std::string type_of(const Json& j) {
    if (j.is_null()) return "null";
    if (j.is_boolean()) return "a boolean";
    if (j.is_number()) return "a number";
    if (j.is_string()) return "a string";
    if (j.is_array()) return "an array";
    return "an object";
  }
  const Json& field(const Json& obj, const char* key, const std::string& path) const {
    if (!obj.is_object()) fail(path, "expected an object, found " + type_of(obj));
    auto it = obj.find(key);
    if (it == obj.end()) fail(path, fmt::format("the field '{}' is missing", key));
    return *it;
  }
  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, found " + type_of(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number");
    return v;
  }
  double number(const Json& obj, const char* key, const std::string& path) const {
    return number(field(obj, key, path), path + "." + key);
  }
  double number_or_nan(const Json& j, const std::string& path) const {
    return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : number(j, path);
  }
  std::string string(const Json& obj, const char* key, const std::string& path) const {
    const Json& j = field(obj, key, path);
    if (!j.is_string()) fail(path + "." + key, "expected a string, found " + type_of(j));
    return j.get<std::string>();
  }
  std::uint64_t count(const Json& obj, const char* key, const std::string& path) const {
    const Json& j = field(obj, key, path);
    if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
      fail(path + "." + key, "expected a non-negative integer, found " + type_of(j));
    return j.get<std::uint64_t>();
  }
  const Json& array(const Json& obj, const char* key, const std::string& path) const {
    const Json& j = field(obj, key, path);
    if (!j.is_array()) fail(path + "." + key, "expected an array, found " + type_of(j));
    return j;
  }
  Eigen::VectorXd vector(const Json& j, const std::string& path, Eigen::Index expected = -1) const {
    if (!j.is_array()) fail(path, "expected an array of numbers, found " + type_of(j));
    if (expected >= 0 && static_cast<Eigen::Index>(j.size()) != expected)
      fail(path, fmt::format("expected {} numbers, found {}", expected, j.size()));
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(j[i], fmt::format("{}[{}]", path, i));
    return v;
  }
  Eigen::MatrixXd matrix(const Json& j, const std::string& path, Eigen::Index rows, Eigen::Index cols) const {
    if (!j.is_array()) fail(path, "expected an array of rows, found " + type_of(j));
    if (rows >= 0 && static_cast<Eigen::Index>(j.size()) != rows) fail(path, fmt::format("expected {} rows, found {}", rows, j.size()));
    Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), cols);
    for (std::size_t i = 0; i < j.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = vector(j[i], fmt::format("{}[{}]", path, i), cols).transpose();
    return m;
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

MlpNetwork read_mlp(const Reader& rd, const Json& j, const std::string& path, Eigen::Index inputs) {
  const std::string name = rd.string(j, "activation", path);
  const auto act = parse_activation(name);
  if (!act) rd.fail(path + ".activation", fmt::format("unknown activation '{}' (expected tanh, relu or sigmoid)", name));
  const Json& layers = rd.array(j, "layers", path);
  if (layers.empty()) rd.fail(path + ".layers", "expected at least one layer");
  std::vector<Eigen::MatrixXd> W;
  std::vector<Eigen::VectorXd> b;
  Eigen::Index width = inputs;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string lp = fmt::format("{}.layers[{}]", path, l);
    const Json& biases = rd.field(layers[l], "biases", lp);
    b.push_back(rd.vector(biases, lp + ".biases"));
    W.push_back(rd.matrix(rd.field(layers[l], "weights", lp), lp + ".weights", b.back().size(), width));
    width = b.back().size();
  }
  if (width != 1) rd.fail(path + ".layers", fmt::format("the last layer must have one output, it has {}", width));
  try {
    return MlpNetwork(*act, std::move(W), std::move(b));
  } catch (const std::invalid_argument& e) {
    rd.fail(path, e.what());
  }
}

GaussianProcess read_gp(const Reader& rd, const Json& j, const std::string& path, Eigen::Index inputs) {
  const std::string kname = rd.string(j, "kernel", path), mname = rd.string(j, "mean", path);
  const auto kernel = parse_gp_kernel(kname);
  if (!kernel) rd.fail(path + ".kernel", fmt::format("unknown kernel '{}' (expected squared_exponential or matern52)", kname));
  const auto mean = parse_gp_mean(mname);
  if (!mean) rd.fail(path + ".mean", fmt::format("unknown mean '{}' (expected constant or linear)", mname));
  GpHyperparameters hyper;
  const Eigen::VectorXd ls = rd.vector(rd.field(j, "length_scales", path), path + ".length_scales", inputs);
  hyper.length_scales.assign(ls.data(), ls.data() + ls.size());
  hyper.nugget = rd.number(j, "nugget", path);
  const double variance = rd.number(j, "variance", path);
  Eigen::VectorXd beta = rd.vector(rd.field(j, "beta", path), path + ".beta");
  Eigen::VectorXd alpha = rd.vector(rd.field(j, "alpha", path), path + ".alpha");
  Eigen::MatrixXd X = rd.matrix(rd.field(j, "points", path), path + ".points", alpha.size(), inputs);
  try {
    return GaussianProcess::restore(*kernel, *mean, std::move(X), std::move(hyper), std::move(beta), variance, std::move(alpha));
  } catch (const std::invalid_argument& e) {
    rd.fail(path, e.what());
  }
}

// The file's format and version: InputError unless this solspace reads it.
void check_format(const Reader& rd, const Json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string())
    throw InputError(fmt::format("{}: not a surrogate file (expected a JSON object with \"format\": \"{}\")", source, kSurrogateFormat));
  if (j["format"].get<std::string>() != kSurrogateFormat)
    throw InputError(fmt::format("{}: the format is '{}', expected '{}'", source, j["format"].get<std::string>(), kSurrogateFormat));
  const Json& version = rd.field(j, "version", "file");
  if (!version.is_number_integer()) rd.fail("version", "expected an integer, found " + Reader::type_of(version));
  const auto v = version.get<std::int64_t>();
  if (v > kSurrogateFormatVersion)
    throw InputError(fmt::format("{}: format version {} was written by a newer solspace; this one reads version {}", source, v,
                                 kSurrogateFormatVersion));
  if (v != kSurrogateFormatVersion)
    throw InputError(fmt::format("{}: unsupported format version {} (this solspace reads version {})", source, v, kSurrogateFormatVersion));
}

std::vector<SurrogateInput> read_inputs(const Reader& rd, const Json& j) {
  std::vector<SurrogateInput> inputs;
  const Json& ins = rd.array(j, "inputs", "file");
  for (std::size_t i = 0; i < ins.size(); ++i) {
    const std::string p = fmt::format("inputs[{}]", i);
    inputs.push_back({rd.string(ins[i], "name", p), rd.number(ins[i], "lower", p), rd.number(ins[i], "upper", p),
                      rd.number(ins[i], "data_min", p), rd.number(ins[i], "data_max", p)});
  }
  return inputs;
}

std::vector<SurrogateOutput> read_outputs(const Reader& rd, const Json& j, SurrogateKind kind, Eigen::Index inputs) {
  std::vector<SurrogateOutput> outputs;
  const Json& outs = rd.array(j, "outputs", "file");
  const std::string key(to_string(kind));
  for (std::size_t i = 0; i < outs.size(); ++i) {
    const std::string p = fmt::format("outputs[{}]", i);
    SurrogateOutput o;
    o.name = rd.string(outs[i], "name", p);
    o.mean = rd.number(outs[i], "mean", p);
    o.sd = rd.number(outs[i], "sd", p);
    const Json& model = rd.field(outs[i], key.c_str(), p);
    if (kind == SurrogateKind::mlp) o.regressor = read_mlp(rd, model, p + "." + key, inputs);
    else o.regressor = read_gp(rd, model, p + "." + key, inputs);
    outputs.push_back(std::move(o));
  }
  return outputs;
}

// Requirements on the outputs, by name.
std::vector<Requirement> read_requirements(const Reader& rd, const Json& j, const std::vector<SurrogateOutput>& outputs) {
  std::vector<Requirement> reqs;
  const Json& rs = rd.array(j, "requirements", "file");
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const std::string p = fmt::format("requirements[{}]", i);
    Requirement r;
    r.id = rd.string(rs[i], "id", p);
    r.qoi = rd.string(rs[i], "qoi", p);
    if (rs[i].contains("min")) r.min = rd.number(rs[i], "min", p);
    if (rs[i].contains("max")) r.max = rd.number(rs[i], "max", p);
    if (!r.min && !r.max) rd.fail(p, "a requirement needs a min or a max");
    r.scale = rd.number(rs[i], "scale", p);
    if (!(r.scale > 0.0)) rd.fail(p + ".scale", "expected a positive number");
    r.group = rd.string(rs[i], "group", p);
    bool found = false;
    for (std::size_t k = 0; k < outputs.size() && !found; ++k)
      if (outputs[k].name == r.qoi) {
        r.qoi_index = k;
        found = true;
      }
    if (!found) rd.fail(p + ".qoi", fmt::format("'{}' is not an output of the surrogate", r.qoi));
    reqs.push_back(std::move(r));
  }
  return reqs;
}

Misclassification read_misclassification(const Reader& rd, const Json& mj, const std::string& mp, std::size_t rows) {
  Misclassification mc;
  mc.rows = rows;
  mc.rate = rd.number_or_nan(rd.field(mj, "rate", mp), mp + ".rate");
  mc.wrong = rd.count(mj, "wrong", mp);
  mc.false_good = rd.count(mj, "false_good", mp);
  mc.false_bad = rd.count(mj, "false_bad", mp);
  const Json& per = rd.field(mj, "by_requirement", mp);
  if (!per.is_object()) rd.fail(mp + ".by_requirement", "expected an object");
  for (const auto& [id, rate] : per.items()) {
    mc.requirement_ids.push_back(id);
    mc.requirement_rates.push_back(rd.number_or_nan(rate, mp + ".by_requirement." + id));
  }
  return mc;
}

AccuracyReport read_accuracy(const Reader& rd, const Json& cvj, const std::string& cp) {
  AccuracyReport cv;
  cv.rows = rd.count(cvj, "rows", cp);
  const Json& q = rd.field(cvj, "qoi", cp);
  if (!q.is_object()) rd.fail(cp + ".qoi", "expected an object");
  for (const auto& [name, m] : q.items()) {
    const std::string qp = cp + ".qoi." + name;
    QoiAccuracy a;
    a.name = name;
    a.rows = cv.rows;
    a.rmse = rd.number_or_nan(rd.field(m, "rmse", qp), qp + ".rmse");
    a.r2 = rd.number_or_nan(rd.field(m, "r2", qp), qp + ".r2");
    a.max_error = rd.number_or_nan(rd.field(m, "max_error", qp), qp + ".max_error");
    cv.qois.push_back(std::move(a));
  }
  const Json& mj = rd.field(cvj, "misclassification", cp);
  if (!mj.is_null()) cv.misclassification = read_misclassification(rd, mj, cp + ".misclassification", cv.rows);
  return cv;
}

// Where the surrogate came from; empty when the file has none.
SurrogateProvenance read_provenance(const Reader& rd, const Json& j) {
  SurrogateProvenance prov;
  if (!j.contains("provenance") || !j["provenance"].is_object()) return prov;
  const Json& pj = j["provenance"];
  const std::string p = "provenance";
  prov.source = rd.string(pj, "source", p);
  prov.rows = rd.count(pj, "rows", p);
  prov.skipped = rd.count(pj, "skipped", p);
  prov.seed = rd.count(pj, "seed", p);
  prov.options = rd.string(pj, "options", p);
  prov.training_seconds = rd.number_or_nan(rd.field(pj, "training_seconds", p), p + ".training_seconds");
  prov.folds = rd.count(pj, "folds", p);
  const Json& cvj = rd.field(pj, "cross_validation", p);
  if (!cvj.is_null()) prov.cross_validation = read_accuracy(rd, cvj, p + ".cross_validation");
  return prov;
}

}  // namespace

Surrogate surrogate_from_json(std::string_view text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(fmt::format("{}: not a valid surrogate file (corrupt JSON: {})", source, e.what()));
  }
  const Reader rd(source);
  check_format(rd, j, source);
  const std::string kind_name = rd.string(j, "kind", "file");
  const auto kind = parse_surrogate_kind(kind_name);
  if (!kind) rd.fail("kind", fmt::format("unknown kind '{}' (expected mlp or gp)", kind_name));
  std::vector<SurrogateInput> inputs = read_inputs(rd, j);
  std::vector<SurrogateOutput> outputs = read_outputs(rd, j, *kind, static_cast<Eigen::Index>(inputs.size()));
  std::vector<Requirement> reqs = read_requirements(rd, j, outputs);
  SurrogateProvenance prov = read_provenance(rd, j);
  try {
    return Surrogate(*kind, std::move(inputs), std::move(outputs), std::move(reqs), std::move(prov));
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: inconsistent surrogate: {}", source, e.what()));
  }
}

void save_surrogate(const Surrogate& surrogate, const std::filesystem::path& path) {
  write_file_atomically(path, surrogate_to_json(surrogate, 1));
}

Surrogate load_surrogate(const std::filesystem::path& path) { return surrogate_from_json(read_file(path), path.string()); }

}  // namespace solspace
