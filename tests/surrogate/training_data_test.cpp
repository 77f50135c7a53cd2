// Reading training data: the samples CSV of `solspace sample` and external
// CSVs, with failed rows skipped and reported, and bad input rejected clearly.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/surrogate/training_data.hpp"

namespace solspace {
namespace {

using test::input_error;
using test::two_variable_problem;

TEST(TrainingData, ReadsTheSamplesCsvAndSkipsFailedAndNanRows) {
  const std::string text =
      "id,x1,x2,f,g,good,violated,status,error\n"
      "0,0.5,0.1,0.2,1.0,1,,ok,\n"
      "1,1.5,-0.5,0.9,2.0,0,f,ok,\n"
      "2,1.0,0.0,,,0,,failed,solver diverged\n"
      "3,0.2,0.3,nan,0.5,0,,ok,\n"
      "4,0.7,0.9,0.4,,0,,ok,\n"
      "5,1.9,-0.9,0.3,4.0,1,,ok,\n";
  const auto data = training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem());
  ASSERT_EQ(data.rows(), 3u);
  EXPECT_EQ(data.lines, (std::vector<std::size_t>{2, 3, 7}));
  EXPECT_DOUBLE_EQ(data.inputs(1, 0), 1.5);
  EXPECT_DOUBLE_EQ(data.inputs(1, 1), -0.5);
  EXPECT_DOUBLE_EQ(data.outputs(2, 1), 4.0);
  ASSERT_EQ(data.skipped.count, 3u);
  EXPECT_EQ(data.skipped.lines, (std::vector<std::size_t>{4, 5, 6}));
  EXPECT_EQ(data.skipped.reasons[0], "status failed: solver diverged");
  EXPECT_EQ(data.skipped.reasons[1], "'f' is NaN");
  EXPECT_EQ(data.skipped.reasons[2], "'g' is empty");
  EXPECT_NE(data.skipped.describe().find("3 rows skipped (line 4: status failed"), std::string::npos);
  // The problem's requirement comes along, indexed into the outputs.
  ASSERT_EQ(data.requirements.size(), 1u);
  EXPECT_EQ(data.requirements[0].qoi, "f");
  EXPECT_EQ(data.requirements[0].qoi_index, 0u);
  EXPECT_EQ(data.lower, (std::vector<double>{0.0, -1.0}));
  EXPECT_EQ(data.upper, (std::vector<double>{2.0, 1.0}));
}

TEST(TrainingData, AcceptsAnExternalCsvWithOnlyVariableAndQoiColumnsInAnyOrder) {
  const std::string text =
      "g,x2,run,f,x1\n"
      "1.0,0.1,a,0.2,0.5\n"
      "2.0,-0.5,b,0.9,1.5\n";
  const auto data = training_data_from_csv(parse_csv(text, "adams.csv"), two_variable_problem());
  ASSERT_EQ(data.rows(), 2u);
  EXPECT_DOUBLE_EQ(data.inputs(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(data.inputs(0, 1), 0.1);
  EXPECT_DOUBLE_EQ(data.outputs(1, 0), 0.9);
  EXPECT_DOUBLE_EQ(data.outputs(1, 1), 2.0);
  EXPECT_EQ(data.skipped.count, 0u);
}

TEST(TrainingData, SelectsQoisAndTheirRequirements) {
  const std::string text = "x1,x2,f,g\n0.5,0.1,0.2,1.0\n";
  const auto only_g = training_data_from_csv(parse_csv(text, "s.csv"), two_variable_problem(), {"g"});
  EXPECT_EQ(only_g.output_names, (std::vector<std::string>{"g"}));
  EXPECT_TRUE(only_g.requirements.empty());
  const auto both = training_data_from_csv(parse_csv(text, "s.csv"), two_variable_problem(), {"g", "f"});
  ASSERT_EQ(both.requirements.size(), 1u);
  EXPECT_EQ(both.requirements[0].qoi_index, 1u);  // f is the second output now
  const auto msg = input_error([&] { training_data_from_csv(parse_csv(text, "s.csv"), two_variable_problem(), {"h"}); });
  EXPECT_NE(msg.find("QoI 'h' is not a QoI"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'f', 'g'"), std::string::npos) << msg;
}

TEST(TrainingData, AMissingVariableColumnNamesTheColumnAndTheFile) {
  const std::string text = "x1,f,g\n0.5,0.2,1.0\n";
  const auto msg = input_error([&] { training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem()); });
  EXPECT_NE(msg.find("samples.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing the variable column 'x2'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the header has: x1, f, g"), std::string::npos) << msg;
}

TEST(TrainingData, AMissingQoiColumnIsAnError) {
  const std::string text = "x1,x2,f\n0.5,0.2,1.0\n";
  const auto msg = input_error([&] { training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem()); });
  EXPECT_NE(msg.find("missing the QoI column 'g'"), std::string::npos) << msg;
}

TEST(TrainingData, TextInANumberColumnNamesTheLine) {
  const std::string text = "x1,x2,f,g\n0.5,0.2,1.0,2\n0.5,abc,1.0,2\n";
  const auto msg = input_error([&] { training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem()); });
  EXPECT_NE(msg.find("samples.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'x2'"), std::string::npos) << msg;
}

TEST(TrainingData, AnUnknownStatusIsAnError) {
  const std::string text = "x1,x2,f,g,status\n0.5,0.2,1.0,2,maybe\n";
  const auto msg = input_error([&] { training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem()); });
  EXPECT_NE(msg.find("samples.csv:2: column 'status'"), std::string::npos) << msg;
}

TEST(TrainingData, ConstantColumnsCannotTrain) {
  auto data = test::two_variable_data(20, 1);
  EXPECT_NO_THROW(data.check_trainable());
  auto constant_input = data;
  constant_input.inputs.col(1).setConstant(0.25);
  auto msg = input_error([&] { constant_input.check_trainable(); });
  EXPECT_NE(msg.find("variable 'x2' has the same value (0.25) in all 20 usable rows"), std::string::npos) << msg;
  auto constant_output = data;
  constant_output.outputs.col(0).setConstant(3.0);
  msg = input_error([&] { constant_output.check_trainable(); });
  EXPECT_NE(msg.find("QoI 'f' has the same value (3) in all 20 usable rows"), std::string::npos) << msg;
}

TEST(TrainingData, FewerRowsThanInputsCannotTrain) {
  const std::string text =
      "x1,x2,f,g,status\n"
      "0.5,0.2,1.0,2,ok\n"
      "0.7,0.1,1.5,3,ok\n"
      "0.9,0.3,nan,3,ok\n"
      "0.1,0.3,2.0,1,ok\n";
  const auto data = training_data_from_csv(parse_csv(text, "samples.csv"), two_variable_problem());
  ASSERT_EQ(data.rows(), 3u);
  const auto msg = input_error([&] { data.check_trainable(); });
  EXPECT_NE(msg.find("samples.csv: only 3 usable rows for 2 input variables; a surrogate needs at least 4"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("1 row skipped (line 4: 'f' is NaN)"), std::string::npos) << msg;
}

TEST(TrainingData, ReadColumnsNeedsNoProblem) {
  const std::string text = "a,b,c\n1,2,3\n4,5,6\n";
  const auto data = columns_from_csv(parse_csv(text, "held-out.csv"), {"c", "a"}, {"b"});
  ASSERT_EQ(data.rows(), 2u);
  EXPECT_DOUBLE_EQ(data.inputs(1, 0), 6.0);
  EXPECT_DOUBLE_EQ(data.inputs(1, 1), 4.0);
  EXPECT_DOUBLE_EQ(data.outputs(0, 0), 2.0);
  EXPECT_TRUE(data.lower.empty());
}

TEST(TrainingData, SubsetKeepsRowsAndLines) {
  const auto data = test::two_variable_data(10, 2);
  const auto s = data.subset({7, 2});
  ASSERT_EQ(s.rows(), 2u);
  EXPECT_EQ(s.inputs.row(0), data.inputs.row(7));
  EXPECT_EQ(s.outputs.row(1), data.outputs.row(2));
  EXPECT_EQ(s.lines, (std::vector<std::size_t>{data.lines[7], data.lines[2]}));
}

}  // namespace
}  // namespace solspace
