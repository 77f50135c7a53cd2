// The surrogate file: save -> load -> predict is bit-identical, and corrupt,
// foreign or newer files are rejected with messages naming the file and field.
#include <cstring>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/surrogate/surrogate_file.hpp"

namespace solspace {
namespace {

using test::input_error;

Surrogate small_surrogate(SurrogateKind kind) {
  const auto data = test::two_variable_data(50, 41);
  SurrogateOptions o;
  o.kind = kind;
  o.gp.starts = 1;
  o.mlp.hidden_layers = {6, 4};
  o.mlp.max_iterations = 100;
  o.mlp.restarts = 1;
  auto s = train_surrogate(data, o);
  AccuracyReport cv = accuracy_report(data.output_names, data.requirements, data.outputs, s.predict(data.inputs));
  s.provenance().cross_validation = cv;
  s.provenance().folds = 5;
  return s;
}

class SurrogateFile : public ::testing::TestWithParam<SurrogateKind> {};

TEST_P(SurrogateFile, SaveLoadPredictIsBitIdentical) {
  test::TempDir dir;
  const auto s = small_surrogate(GetParam());
  const auto path = dir.path() / "model.json";
  save_surrogate(s, path);
  const auto loaded = load_surrogate(path);
  const auto T = test::two_variable_data(300, 42).inputs;
  Matrix m1, m2, s1, s2;
  const bool sd = s.predicts_sd();
  s.predict(T, m1, sd ? &s1 : nullptr);
  loaded.predict(T, m2, sd ? &s2 : nullptr);
  EXPECT_EQ(m1, m2);  // exact, not approximate
  if (sd) {
    EXPECT_EQ(s1, s2);
  }
  // Writing the loaded model again gives the same bytes.
  EXPECT_EQ(surrogate_to_json(loaded, 1), read_file(path));
  EXPECT_EQ(loaded.requirements().size(), 1u);
  EXPECT_EQ(loaded.requirements()[0].max, 0.5);
  ASSERT_TRUE(loaded.provenance().cross_validation);
  EXPECT_EQ(loaded.provenance().cross_validation->qois[0].rmse, s.provenance().cross_validation->qois[0].rmse);
  EXPECT_EQ(loaded.provenance().cross_validation->misclassification->rate, s.provenance().cross_validation->misclassification->rate);
  EXPECT_EQ(loaded.inputs()[1].data_min, s.inputs()[1].data_min);
}

INSTANTIATE_TEST_SUITE_P(BothKinds, SurrogateFile, ::testing::Values(SurrogateKind::mlp, SurrogateKind::gp),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(SurrogateFileDoubles, ArbitraryDoublesRoundTripExactly) {
  // Weights with random bit patterns (finite ones) survive the file unchanged.
  std::mt19937_64 rng(43);
  Eigen::MatrixXd W1(5, 2), W2(1, 5);
  Eigen::VectorXd b1(5), b2(1);
  auto random_double = [&] {
    for (;;) {
      const std::uint64_t bits = rng();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      if (std::isfinite(v)) return v;
    }
  };
  for (Eigen::Index i = 0; i < W1.size(); ++i) W1.data()[i] = random_double();
  for (Eigen::Index i = 0; i < W2.size(); ++i) W2.data()[i] = random_double();
  for (Eigen::Index i = 0; i < 5; ++i) b1[i] = random_double();
  b2[0] = 5e-324;  // the smallest subnormal
  SurrogateOutput out{"q", 0.1, 3.0, MlpNetwork(Activation::tanh, {W1, W2}, {b1, b2})};
  const Surrogate s(SurrogateKind::mlp, {{"a", 0, 1, 0, 1}, {"b", -1, 1, -1, 1}}, {out}, {});
  const auto back = surrogate_from_json(surrogate_to_json(s), "mem.json");
  const auto& net = std::get<MlpNetwork>(back.outputs()[0].regressor);
  EXPECT_EQ(net.weights()[0], W1);
  EXPECT_EQ(net.weights()[1], W2);
  EXPECT_EQ(net.biases()[0], b1);
  EXPECT_EQ(net.biases()[1], b2);
}

TEST(SurrogateFileErrors, CorruptOrForeignFilesAreRejectedNamingTheFile) {
  const std::string good = surrogate_to_json(small_surrogate(SurrogateKind::gp), 1);
  auto error = [](const std::string& text) { return input_error([&] { surrogate_from_json(text, "model.json"); }); };

  auto msg = error(good.substr(0, good.size() / 2));  // truncated
  EXPECT_NE(msg.find("model.json: not a valid surrogate file (corrupt JSON"), std::string::npos) << msg;
  msg = error("");
  EXPECT_NE(msg.find("model.json: not a valid surrogate file"), std::string::npos) << msg;
  msg = error("[1, 2]");
  EXPECT_NE(msg.find("model.json: not a surrogate file"), std::string::npos) << msg;

  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return t.replace(pos, from.size(), to);
  };
  msg = error(edit("\"solspace-surrogate\"", "\"other-tool\""));
  EXPECT_NE(msg.find("model.json: the format is 'other-tool', expected 'solspace-surrogate'"), std::string::npos) << msg;
  msg = error(edit("\"version\": 1", "\"version\": 2"));
  EXPECT_NE(msg.find("model.json: format version 2 was written by a newer solspace; this one reads version 1"), std::string::npos)
      << msg;
  msg = error(edit("\"version\": 1", "\"version\": 0"));
  EXPECT_NE(msg.find("unsupported format version 0"), std::string::npos) << msg;
  msg = error(edit("\"kind\": \"gp\"", "\"kind\": \"svm\""));
  EXPECT_NE(msg.find("model.json: kind: unknown kind 'svm'"), std::string::npos) << msg;
  msg = error(edit("\"kernel\": \"matern52\"", "\"kernel\": \"linear\""));
  EXPECT_NE(msg.find("model.json: outputs[0].gp.kernel: unknown kernel 'linear'"), std::string::npos) << msg;
  msg = error(edit("\"nugget\":", "\"nuggets\":"));
  EXPECT_NE(msg.find("model.json: outputs[0].gp: the field 'nugget' is missing"), std::string::npos) << msg;
  msg = error(edit("\"length_scales\": [", "\"length_scales\": [\"x\", "));
  EXPECT_NE(msg.find("outputs[0].gp.length_scales"), std::string::npos) << msg;
  msg = error(edit("\"alpha\": [", "\"alpha\": [0.5, "));  // one weight too many for the points
  EXPECT_NE(msg.find("outputs[0].gp.points: expected 51 rows, found 50"), std::string::npos) << msg;
  msg = error(edit("\"qoi\": \"f\"", "\"qoi\": \"h\""));
  EXPECT_NE(msg.find("requirements[0].qoi: 'h' is not an output"), std::string::npos) << msg;
}

TEST(SurrogateFileErrors, AMissingFileIsAnInputError) {
  const auto msg = input_error([] { load_surrogate("does/not/exist.json"); });
  EXPECT_NE(msg.find("does/not/exist.json: cannot open the file"), std::string::npos) << msg;
}

}  // namespace
}  // namespace solspace
