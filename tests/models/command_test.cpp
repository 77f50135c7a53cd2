#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "solspace/models/command.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "temp_dir.hpp"

using namespace solspace;

namespace {
CommandSpec flaky_spec(std::size_t batch) {
  CommandSpec s;
  s.command = std::string(SOLSPACE_SOURCE_DIR) + "/tests/models/data/flaky_sim.sh {input} {output}";
  s.variables = {"x", "mode"};
  s.qois = {"y", "z"};
  s.timeout = std::chrono::milliseconds(1500);
  s.batch_size = batch;
  return s;
}
}  // namespace

TEST(CommandModel, ExactlyTheAffectedDesignsFail) {
  // mode: 0 fine, 1 crash, 2 hang, 3 garbage, 4 dropped row, 5 NaN, 6 reported error
  const std::vector<int> modes = {0, 0, 1, 0, 2, 0, 3, 4, 0, 5, 6, 0};
  Matrix x(static_cast<Eigen::Index>(modes.size()), 2);
  for (std::size_t i = 0; i < modes.size(); ++i) x.row(static_cast<Eigen::Index>(i)) << 0.5 + static_cast<double>(i), modes[i];
  for (std::size_t batch : {1U, 4U}) {
    EvaluatorOptions o;
    o.threads = 2;
    o.batch_size = batch;
    Evaluator ev(Model(CommandModel(flaky_spec(batch))), o);
    const auto r = ev.evaluate(x);
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const std::string& e = r.errors[i];
      switch (modes[i]) {
        case 0:
          ASSERT_TRUE(r.ok(i)) << "batch " << batch << " design " << i << ": " << e;
          EXPECT_DOUBLE_EQ(r.values(row, 0), 2 * x(row, 0));
          EXPECT_DOUBLE_EQ(r.values(row, 1), x(row, 0) * x(row, 0));
          break;
        case 1: EXPECT_NE(e.find("exited with status 3"), std::string::npos) << e; break;
        case 2: EXPECT_NE(e.find("timed out"), std::string::npos) << e; break;
        case 3: EXPECT_NE(e.find("not a number: 'garbage'"), std::string::npos) << e; break;
        case 4: EXPECT_NE(e.find("no result row"), std::string::npos) << e; break;
        case 5: EXPECT_NE(e.find("'z' is NaN"), std::string::npos) << e; break;
        case 6: EXPECT_NE(e.find("mesh failed"), std::string::npos) << e; break;
      }
      if (modes[i] != 0) {
        EXPECT_FALSE(r.ok(i)) << "batch " << batch << " design " << i;
      }
    }
  }
}

TEST(CommandModel, StderrOfACrashIsInTheReason) {
  Matrix x(1, 2);
  x << 1.0, 1.0;
  EvaluatorOptions o;
  o.threads = 1;
  const auto r = Evaluator(Model(CommandModel(flaky_spec(1))), o).evaluate(x);
  EXPECT_NE(r.errors[0].find("simulated crash"), std::string::npos) << r.errors[0];
}

TEST(CommandModel, LoadsFromAProblemFileAndRunsInItsDirectory) {
  test::TempDir dir;
  dir.write("sim.sh",
            "#!/bin/sh\nawk -F, 'BEGIN{OFS=\",\"} NR==1{print \"id\",\"y\"; next} {print $1, $2 + 1}' \"$1\" > \"$2\"\n");
  std::filesystem::permissions(dir / "sim.sh", std::filesystem::perms::owner_all);
  const auto problem = dir.write("problem.toml", R"(
[problem]
name = "cmd"
[model]
type = "command"
command = "./sim.sh {input} {output}"
timeout = 5
batch_size = 3
[[variable]]
name = "x"
lower = 0
upper = 10
reference = 2
[[qoi]]
name = "y"
[[requirement]]
qoi = "y"
max = 5
)");
  const auto lp = load_problem(problem);
  Evaluator ev(lp.model);
  Matrix x(5, 1);
  x << 0, 1, 2, 3, 4;
  const auto r = ev.evaluate(x);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(r.ok(static_cast<std::size_t>(i))) << r.errors[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(r.values(i, 0), i + 1.0);
  }
}
