// The surrogate commands as a user runs them: sample an analytic problem,
// train, check on held-out samples, and use the model file as a model type.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/files.hpp"
#include "temp_dir.hpp"

namespace solspace {
namespace {

using test::run_cli;

// f is smooth, g is linear; the requirement f <= 0.3 cuts the square.
double truth_f(double x1, double x2) { return std::sin(1.5 * x1) * std::cos(x2 + 1.0) + 0.25 * x1 * (x2 + 1.0); }

const char* kProblem = R"toml(
[problem]
name = "analytic"

[model]
type = "expression"

[[variable]]
name = "x1"
lower = 0.0
upper = 2.0
reference = 1.0

[[variable]]
name = "x2"
lower = -1.0
upper = 1.0
reference = 0.0

[[qoi]]
name = "f"
expression = "sin(1.5*x1)*cos(x2+1) + 0.25*x1*(x2+1)"

[[qoi]]
name = "g"
expression = "3*x1 - 2*x2 + 1"

[[requirement]]
qoi = "f"
max = 0.3
)toml";

// The same problem evaluated by a saved surrogate.
std::string surrogate_problem(const std::string& extra) {
  std::string p = kProblem;
  const std::string model = "[model]\ntype = \"expression\"\n";
  p.replace(p.find(model), model.size(), "[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n" + extra);
  for (const std::string q : {"expression = \"sin(1.5*x1)*cos(x2+1) + 0.25*x1*(x2+1)\"\n", "expression = \"3*x1 - 2*x2 + 1\"\n"})
    p.erase(p.find(q), q.size());
  return p;
}

class SurrogateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    problem_ = dir_.write("problem.toml", kProblem).string();
    train_ = (dir_ / "train.csv").string();
    held_ = (dir_ / "held.csv").string();
    ASSERT_EQ(run_cli({"sample", problem_, "-n", "128", "--method", "sobol", "--seed", "1", "-o", train_}).exit_code, 0);
    ASSERT_EQ(run_cli({"sample", problem_, "-n", "300", "--method", "lhs", "--seed", "2", "-o", held_}).exit_code, 0);
  }
  test::TempDir dir_;
  std::string problem_, train_, held_;
};

TEST_F(SurrogateCli, TrainPrintsTheCrossValidationTableAndCheckReportsHeldOutAccuracy) {
  const auto model = (dir_ / "gp.json").string();
  const auto r = run_cli({"surrogate", "train", train_, "--problem", problem_, "--kind", "gp", "--folds", "4", "--seed", "3",
                          "--starts", "2", "-o", model});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4-fold cross-validation (128 rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("misclassification:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("f (f <= 0.3):"), std::string::npos) << r.out;
  const CsvTable cv = read_csv_file((dir_ / "gp.cv.csv").string());
  EXPECT_EQ(cv.header, (std::vector<std::string>{"line", "fold", "f", "f_predicted", "g", "g_predicted"}));
  EXPECT_EQ(cv.rows.size(), 128u);

  // Held-out rows plus one failed run and one NaN row, which are skipped.
  std::string held = read_file(held_);
  held += "300,1.0,0.0,,,0,,failed,diverged\n301,0.5,0.5,nan,2.0,0,,ok,\n";
  const auto held2 = dir_.write("held2.csv", held).string();
  const auto c = run_cli({"surrogate", "check", model, held2, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["rows"], 300);
  EXPECT_EQ(j["skipped"], 2);
  // Independent truth: the analytic f; a GP on 128 Sobol points is accurate to ~1e-3.
  EXPECT_LT(j["qoi"]["f"]["rmse"].get<double>(), 5e-3);
  EXPECT_GT(j["qoi"]["f"]["r2"].get<double>(), 0.999);
  EXPECT_LT(j["qoi"]["g"]["max_error"].get<double>(), 1e-3);
  EXPECT_LT(j["misclassification"].get<double>(), 0.02);

  // Conservative classes can only remove designs from the predicted-good set,
  // so they never add a design that is predicted good but truly bad.
  const auto k = run_cli({"surrogate", "check", model, held_, "--json", "--kappa", "3"});
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const auto jk = nlohmann::json::parse(k.out);
  const auto plain = nlohmann::json::parse(run_cli({"surrogate", "check", model, held_, "--json"}).out);
  EXPECT_EQ(jk["kappa"], 3.0);
  EXPECT_LE(jk["false_good"].get<int>(), plain["false_good"].get<int>());
  EXPECT_GE(jk["false_bad"].get<int>(), plain["false_bad"].get<int>());
  EXPECT_EQ(jk["qoi"]["f"]["rmse"], plain["qoi"]["f"]["rmse"]);  // the metrics are on the mean

  // The text form names the source and the skipped rows.
  const auto t = run_cli({"surrogate", "check", model, held2});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("2 rows skipped (line 302: status failed: diverged; line 303: 'f' is NaN)"), std::string::npos) << t.out;
}

TEST_F(SurrogateCli, TheSavedModelEvaluatesAsAModelTypeAlsoConservatively) {
  ASSERT_EQ(run_cli({"surrogate", "train", train_, "--problem", problem_, "--folds", "0", "--starts", "2", "-o",
                     (dir_ / "gp.json").string()})
                .exit_code,
            0);
  const auto plain = dir_.write("plain.toml", surrogate_problem(""));
  const auto cons = dir_.write("cons.toml", surrogate_problem("conservative = true\nkappa = 3.0\n"));
  const auto a = run_cli({"evaluate", plain.string(), "--set", "x1=1.3", "--set", "x2=0.2", "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_NEAR(ja["qoi"]["f"].get<double>(), truth_f(1.3, 0.2), 5e-3);
  const auto b = run_cli({"evaluate", cons.string(), "--set", "x1=1.3", "--set", "x2=0.2", "--json"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto jb = nlohmann::json::parse(b.out);
  // f has a max requirement: the conservative value is the mean plus 3 sd, above the mean.
  EXPECT_GT(jb["qoi"]["f"].get<double>(), ja["qoi"]["f"].get<double>());
  EXPECT_EQ(jb["qoi"]["g"].get<double>(), ja["qoi"]["g"].get<double>());  // no requirement on g
  // No requirements at all: conservative mode is refused.
  std::string none = surrogate_problem("conservative = true\n");
  none.erase(none.find("[[requirement]]"));
  const auto e = run_cli({"check", dir_.write("none.toml", none).string()});
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("conservative mode needs requirements"), std::string::npos) << e.err;
}

TEST_F(SurrogateCli, AnMlpTrainsAndAProblemWithoutRequirementsHasNoMisclassification) {
  std::string p = kProblem;
  p.erase(p.find("[[requirement]]"));
  const auto free_problem = dir_.write("free.toml", p).string();
  const auto model = (dir_ / "mlp.json").string();
  const auto r = run_cli({"surrogate", "train", train_, "--problem", free_problem, "--kind", "mlp", "--qoi", "f", "--layers", "8",
                          "--max-iterations", "300", "--restarts", "1", "--folds", "3", "-o", model});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("misclassification: n/a"), std::string::npos) << r.out;
  const auto c = run_cli({"surrogate", "check", model, held_, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_TRUE(j["misclassification"].is_null());
  EXPECT_FALSE(j["qoi"].contains("g"));
  EXPECT_LT(j["qoi"]["f"]["rmse"].get<double>(), 0.05);
  const auto k = run_cli({"surrogate", "check", model, held_, "--kappa", "2"});
  EXPECT_EQ(k.exit_code, 2);
  EXPECT_NE(k.err.find("no standard deviation"), std::string::npos) << k.err;
}

TEST_F(SurrogateCli, BadInputGetsExitCodeTwoAndAClearMessage) {
  const auto model = (dir_ / "m.json").string();
  auto r = run_cli({"surrogate", "train", train_, "--problem", problem_, "--kind", "svm", "-o", model});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown surrogate kind 'svm'"), std::string::npos) << r.err;

  const auto no_x2 = dir_.write("no_x2.csv", "x1,f,g\n0.5,0.1,1\n");
  r = run_cli({"surrogate", "train", no_x2.string(), "--problem", problem_, "-o", model});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing the variable column 'x2'"), std::string::npos) << r.err;

  const auto few = dir_.write("few.csv", "x1,x2,f,g\n0.5,0.1,0.2,1\n0.7,0.3,0.1,2\n");
  r = run_cli({"surrogate", "train", few.string(), "--problem", problem_, "-o", model});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only 2 usable rows for 2 input variables"), std::string::npos) << r.err;

  const auto corrupt = dir_.write("corrupt.json", "{\"format\": \"solspace-surrogate\", \"version\": 1, \"kind\": ");
  r = run_cli({"surrogate", "check", corrupt.string(), held_});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("corrupt.json: not a valid surrogate file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(model));  // nothing was written
}

TEST_F(SurrogateCli, AWorkflowStepTrainsACrossValidatedSurrogateForTheReport) {
  std::string p = kProblem;
  p += R"toml(
[workflow]
seed = 4

[[workflow.step]]
kind = "sample"
name = "sample"
n = 128

[[workflow.step]]
kind = "surrogate"
name = "gp"
model = "gp"
folds = 4
starts = 2
)toml";
  const auto problem = dir_.write("wf.toml", p).string();
  const auto out = dir_ / "out";
  const auto r = run_cli({"run", problem, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out / "02-gp" / "model.json"));
  const CsvTable cv = read_csv_file((out / "02-gp" / "cv.csv").string());
  EXPECT_EQ(cv.rows.size(), 128u);
  const auto summary = nlohmann::json::parse(read_file(out / "02-gp" / "summary.json"));
  EXPECT_EQ(summary["rows"], 128);
  EXPECT_LT(summary["cross_validation"]["qoi"]["f"]["rmse"].get<double>(), 5e-3);
  EXPECT_TRUE(summary["cross_validation"]["misclassification"].is_object());
  // The report carries the step's data for the accuracy table and parity plots.
  const std::string html = read_file(out / "report.html");
  const std::string open_tag = "<script id=\"solspace-data\" type=\"application/json\">";
  const auto begin = html.find(open_tag);
  ASSERT_NE(begin, std::string::npos);
  const auto start = begin + open_tag.size();
  const auto data = nlohmann::json::parse(html.substr(start, html.find("</script>", start) - start));
  bool found = false;
  for (const auto& s : data["steps"])
    if (s["kind"] == "surrogate") found = s["files"].contains("cv.csv");
  EXPECT_TRUE(found);
  // The trained model checks against the held-out samples like any other.
  const auto c = run_cli({"surrogate", "check", (out / "02-gp" / "model.json").string(), held_, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;

  // A surrogate step needs training data: an earlier sample step or `samples`.
  std::string bad = kProblem;
  bad += "\n[workflow]\n[[workflow.step]]\nkind = \"surrogate\"\nname = \"gp\"\n";
  const auto e2 = run_cli({"run", dir_.write("bad.toml", bad).string(), "-o", (dir_ / "out2").string()});
  EXPECT_EQ(e2.exit_code, 2);
  EXPECT_NE(e2.err.find("needs an earlier 'sample' step"), std::string::npos) << e2.err;
}

}  // namespace
}  // namespace solspace
