// The CLI as a hostile but realistic user meets it: malformed problem files
// by the dozen, absurd counts, odd output targets, misbehaving simulator
// scripts, concurrent runs, files cut short, and runs killed or interrupted
// at several points and resumed. Every case must end in a result or a clear
// error (exit 2 naming the file and the line or field), never in a signal,
// a mixed output folder or an orphaned simulator (docs/reliability.md).
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli.hpp"
#include "command_problem.hpp"
#include "solspace/core/files.hpp"
#include "temp_dir.hpp"

namespace solspace {
namespace {

namespace fs = std::filesystem;
using test::CliProcess;
using test::run_cli;

const std::string kCrash = std::string(SOLSPACE_SOURCE_DIR) + "/examples/crash2d/problem.toml";
const std::string kScript = std::string(SOLSPACE_SOURCE_DIR) + "/tests/hostile/data/sim.sh";

// A problem on the test simulator (sim.sh MODE), in `dir`, with an optional workflow.
std::string command_problem(const std::string& mode, const std::string& workflow = "", const std::string& extra = "") {
  return test::command_problem_toml("hostile", fmt::format("{} {} {{input}} {{output}}", kScript, mode), "scratch = \"scratch\"\n" + extra,
                                    workflow);
}

const char* kWorkflow = R"toml([workflow]
seed = 3
[[workflow.step]]
kind = "evaluate"
[[workflow.step]]
kind = "sample"
n = 40
[[workflow.step]]
kind = "sweep"
variable = "x"
designs = ["reference"]
points = 12
[[workflow.step]]
kind = "validate"
designs = ["reference"]
)toml";

// No signal and no crash: only the documented exit codes.
void expect_clean_exit(const test::CliResult& r, int code, const std::string& what) {
  EXPECT_EQ(r.exit_code, code) << what << "\nstdout: " << r.out << "\nstderr: " << r.err;
}

// Polls `done` every 10 ms for at most `seconds`.
bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }

std::vector<pid_t> pids_in(const fs::path& dir) {
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) pids.push_back(std::stoi(e.path().filename().string()));
  return pids;
}

std::size_t batch_folders(const fs::path& scratch) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scratch, ec))
    if (e.path().filename().string().rfind("solspace-cmd-", 0) == 0) ++n;
  return n;
}

// ---------------------------------------------------------------- counts

TEST(Hostile, CountsOutOfRangeAreUsageErrorsNamingTheOption) {
  test::TempDir dir;
  const std::string out = (dir / "s.csv").string();
  for (const auto& [args, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"sample", kCrash, "-n", "-1", "-o", out}, "-n"},
           {{"sample", kCrash, "-n", "9223372036854775808", "-o", out}, "-n"},
           {{"sample", kCrash, "-n", "18446744073709551615", "-o", out}, "-n"},
           {{"sample", kCrash, "-n", "0", "-o", out}, "-n"},
           {{"sample", kCrash, "-n", "1e3", "-o", out}, "-n"},
           {{"sample", kCrash, "-n", "10", "--threads", "-1", "-o", out}, "--threads"},
           {{"sample", kCrash, "-n", "10", "--threads", "100000", "-o", out}, "--threads"},
           {{"box", kCrash, "--budget", "-1", "-o", (dir / "b.json").string()}, "--budget"},
           {{"verify", kCrash, "--box", kCrash, "-n", "-5"}, "-n"},
       }) {
    const auto r = run_cli(args);
    expect_clean_exit(r, 2, fmt::format("{}", fmt::join(args, " ")));
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  // The same in a workflow's steps: the key and its line.
  const std::string base = test::TempDir().path().string();
  for (const auto& [step, key] : std::vector<std::pair<std::string, std::string>>{
           {"kind = \"sample\"\nn = -1", "n"},
           {"kind = \"sample\"\nn = 100000000000", "n"},
           {"kind = \"sweep\"\nvariable = \"F1\"\npoints = 1000000000000", "points"},
           {"kind = \"verify\"\nsamples = -3", "samples"},
           {"kind = \"box\"\nbudget = -1", "budget"}}) {
    const std::string text = fmt::format("{}\n[workflow]\n[[workflow.step]]\n{}\n", read_file(kCrash).substr(0, read_file(kCrash).find("[workflow]")), step);
    const auto p = dir.write("w.toml", text);
    const auto r = run_cli({"check", p.string()});
    expect_clean_exit(r, 2, step);
    EXPECT_NE(r.err.find(fmt::format(".{}: must be an integer from", key)), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("OK"), std::string::npos) << "check says OK and fails:\n" << r.out;
  }
}

// -------------------------------------------------- malformed problem files

// Dozens of broken variants of a valid problem: each is exit 2 with the
// file's name and a line or a field, never a crash.
TEST(Hostile, MalformedProblemFilesGiveExitTwoWithTheirLocation) {
  test::TempDir dir;
  const std::string good = read_file(kCrash).substr(0, read_file(kCrash).find("[workflow]"));
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  std::vector<std::pair<std::string, std::string>> cases = {
      {"unclosed table", "[problem\nname = \"x\"\n"},
      {"missing equals", replace("name = \"F1\"", "name \"F1\"")},
      {"unterminated string", replace("name = \"F1\"", "name = \"F1")},
      {"duplicate key", replace("name = \"F1\"", "name = \"F1\"\nname = \"F2\"")},
      {"duplicate table", good + "\n[problem]\nname = \"again\"\n"},
      {"unknown top-level section", good + "\n[modle]\ntype = \"x\"\n"},
      {"unknown key in a variable", replace("name = \"F1\"", "name = \"F1\"\nlowr = 0")},
      {"unknown model type", replace("type = \"expression\"", "type = \"expresion\"")},
      {"NaN constant", replace("[constants]", "[constants]\nbad = nan")},
      {"infinite constant", replace("[constants]", "[constants]\nbad = inf")},
      {"overflowing number", replace("[constants]", "[constants]\nbad = 1e999")},
      {"division by zero in a constant", replace("[constants]", "[constants]\nzero = 0\nbad = \"1/zero\"")},
      {"a constant of unknown names", replace("[constants]", "[constants]\nbad = \"nope*2\"")},
      {"a string where a number goes", replace("lower = ", "lower = \"low\" # ")},
      {"a boolean bound", replace("lower = ", "lower = true # ")},
      {"an array of tables where a table goes", good + "\n[[problem]]\nname = \"x\"\n"},
      {"a variable without a name", replace("name = \"F1\"", "")},
      {"an unknown QoI in a requirement", replace("qoi = ", "qoi = \"nosuch\" # ")},
      {"a requirement without limits", good + "\n[[requirement]]\nqoi = \"" + std::string("F1") + "\"\n"},
      {"a design of an unknown variable", good + "\n[design.odd]\nnope = 1\n"},
      {"a design value that is not finite", good + "\n[design.odd]\nF1 = nan\n"},
      {"a box of infinite range", good + "\n[box.wide]\nF1 = [-inf, 1]\n"},
      {"a box the wrong way round", good + "\n[box.wrong]\nF1 = [2, 1]\n"},
      {"an invalid expression", replace("expression = ", "expression = \"(\" # ")},
      {"control characters", "[problem]\nname = \"\x01\x02\"\n"},
      {"binary garbage", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0>\0", 20)},
      {"a UTF-16 byte order mark", "\xff\xfe[\0p\0r\0o\0"},
      {"nothing", ""},
      {"only a comment", "# nothing here\n"},
      {"deep table header", "[" + std::string(40000, 'a').replace(1, 0, "") + "]\n"},
      {"deeply dotted header", [] {
         std::string s = "[a";
         for (int i = 0; i < 40000; ++i) s += ".a";
         return s + "]\n";
       }()},
      {"deeply dotted key", [] {
         std::string s = "a";
         for (int i = 0; i < 40000; ++i) s += ".a";
         return s + " = 1\n";
       }()},
      {"deeply nested arrays", "x = " + std::string(40000, '[') + std::string(40000, ']') + "\n"},
      {"deeply nested inline tables", [] {
         std::string s = "x = ";
         for (int i = 0; i < 40000; ++i) s += "{a = ";
         s += "1";
         for (int i = 0; i < 40000; ++i) s += "}";
         return s + "\n";
       }()},
  };
  // A variable's range the wrong way round, from either end (F1 is [5, 1e6] N).
  cases.push_back({"lower above upper", replace("lower = ", "lower = 2e6 # ")});
  cases.push_back({"upper below lower", replace("upper = ", "upper = 1 # ")});
  std::size_t index = 0;
  for (const auto& [what, text] : cases) {
    const auto p = dir.write(fmt::format("bad{:02}.toml", index++), text);
    const auto r = run_cli({"check", p.string()});
    if (what == "deep table header") {
      EXPECT_LT(r.exit_code, 3) << what;  // a valid variant: fine either way, but never a signal
      continue;
    }
    expect_clean_exit(r, 2, what);
    EXPECT_NE(r.err.find(p.filename().string()), std::string::npos) << what << ": " << r.err;
    EXPECT_EQ(r.out.find(": OK"), std::string::npos) << what;
  }
  // Deep nesting is refused before the parser's stack can overflow, with the line.
  const auto deep = dir.write("deep.toml", "x = " + std::string(40000, '[') + std::string(40000, ']') + "\n");
  const auto r = run_cli({"check", deep.string()});
  expect_clean_exit(r, 2, "deep");
  EXPECT_NE(r.err.find("deep.toml:1: tables, arrays or dotted keys nested more than 100 levels deep"), std::string::npos)
      << r.err;
}

TEST(Hostile, HugeFilesAndDirectoriesAreRefusedByName) {
  test::TempDir dir;
  const auto huge = dir / "huge.toml";
  { std::ofstream(huge.string()) << "[problem]\n"; }
  fs::resize_file(huge, (64u << 20) + 1);  // sparse: no time spent writing it
  auto r = run_cli({"check", huge.string()});
  expect_clean_exit(r, 2, "huge");
  EXPECT_NE(r.err.find("huge.toml: 67108865 bytes; a problem or model file is at most 64 MiB"), std::string::npos) << r.err;
  r = run_cli({"check", dir.path().string()});
  expect_clean_exit(r, 2, "directory");
  EXPECT_NE(r.err.find("is a directory; a TOML file was expected"), std::string::npos) << r.err;
}

TEST(Hostile, NonFiniteConstantsAreErrorsAtTheirOwnLine) {
  test::TempDir dir;
  const std::string head = "[problem]\nname = \"c\"\n[model]\ntype = \"expression\"\n[constants]\nm = 2000\n";
  const std::string tail = "[[variable]]\nname = \"x\"\nlower = 0\nupper = 1\nreference = 0.5\n[[qoi]]\nname = \"y\"\nexpression = \"x*d2c\"\n";
  for (const std::string constant : {"d2c = nan", "d2c = \"0.3/(m-2000)\"", "d2c = inf", "d2c = -inf"}) {
    const auto p = dir.write("c.toml", head + constant + "\n" + tail);
    const auto r = run_cli({"check", p.string()});
    expect_clean_exit(r, 2, constant);
    EXPECT_NE(r.err.find("c.toml:7:"), std::string::npos) << constant << ": " << r.err;
    EXPECT_NE(r.err.find("constant 'd2c'"), std::string::npos) << r.err;
  }
}

// ------------------------------------------------------------ output targets

TEST(Hostile, OutputTargetsThatAreNotRegularFilesAreRefusedOrFollowed) {
  test::TempDir dir;
  // A symbolic link: the file it names is written, the link stays a link.
  const auto real = dir / "real.csv";
  { std::ofstream(real.string()) << "old\n"; }
  fs::create_symlink(real, dir / "link.csv");
  auto r = run_cli({"sample", kCrash, "-n", "8", "-o", (dir / "link.csv").string()});
  expect_clean_exit(r, 0, "symlink");
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_NE(read_file(real).find("id,F1,F2"), std::string::npos);
  // A FIFO, a directory, a device: exit 2 with the path, and they stay what they are.
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_directory(dir / "folder");
  std::vector<std::pair<fs::path, std::string>> targets = {{dir / "fifo", "a FIFO"}, {dir / "folder", "a directory"}};
  // A device node (the same as /dev/full) where the test may make one (as root, in CI).
  const bool device = ::mknod((dir / "full").c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0;
  if (device) targets.push_back({dir / "full", "a character device"});
  for (const auto& [target, kind] : targets) {
    r = run_cli({"sample", kCrash, "-n", "8", "-o", target.string()});
    expect_clean_exit(r, 2, kind);
    EXPECT_NE(r.err.find(target.string() + ": is " + kind), std::string::npos) << r.err;
  }
  EXPECT_EQ(fs::status(dir / "fifo").type(), fs::file_type::fifo);
  EXPECT_TRUE(fs::is_directory(dir / "folder"));
  if (device) {
    EXPECT_EQ(fs::status(dir / "full").type(), fs::file_type::character);
  }
  // No temporary files left beside them.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// ------------------------------------------------------- misbehaving scripts

TEST(Hostile, AResultRowGivenTwiceFailsTheDesignsItNames) {
  test::TempDir dir;
  const auto p = dir.write("p.toml", command_problem("twice", "", "batch_size = 4"));
  const auto out = dir / "s.csv";
  const auto r = run_cli({"sample", p.string(), "-n", "64", "--threads", "2", "-o", out.string()});
  expect_clean_exit(r, 0, "twice");
  const std::string csv = read_file(out);
  // In each of the 16 batches of 4 the first design (id 0) had two rows: it fails; the others are fine.
  std::size_t failed = 0, good = 0;
  for (std::size_t at = 0; (at = csv.find("the command's output has 2 rows for id 0", at)) != std::string::npos; ++at) ++failed;
  for (std::size_t at = 0; (at = csv.find(",ok,", at)) != std::string::npos; ++at) ++good;
  EXPECT_EQ(failed, 16U) << csv;
  EXPECT_EQ(good, 48U) << csv;
  EXPECT_EQ(csv.find("1e9"), std::string::npos);
  EXPECT_EQ(csv.find("1000000000"), std::string::npos) << "the bogus row counted";
}

TEST(Hostile, AMissingOrNonExecutableScriptIsCaughtByCheck) {
  test::TempDir dir;
  auto problem = [&](const std::string& command) {
    std::string text = command_problem("ok");
    const auto at = text.find("command = ");
    text.replace(at, text.find('\n', at) - at, "command = " + command);
    return dir.write("p.toml", text);
  };
  { std::ofstream((dir / "plain.sh").string()) << "#!/bin/sh\n"; }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"\"./missing.sh {input} {output}\"", "the program './missing.sh' does not exist"},
      {"\"./plain.sh {input} {output}\"", "is not an executable file"},
      {"\"no-such-program-here {input} {output}\"", "the program 'no-such-program-here' is not on PATH"},
      {"\"python3 nosuch.py {input} {output}\"", "the script 'nosuch.py' of 'python3' does not exist"},
      {"\"\"", "is empty"},
      {"\"   \"", "is empty"},
  };
  for (const auto& [command, message] : cases) {
    const auto p = problem(command);
    const auto r = run_cli({"check", p.string()});
    expect_clean_exit(r, 2, command);
    EXPECT_NE(r.err.find("p.toml:5:"), std::string::npos) << command << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << command << ": " << r.err;
  }
}

// A script that fails every design the same way stops the step after the
// first few, instead of spending the whole budget.
TEST(Hostile, ASimulatorThatFailsEveryDesignTheSameWayStopsTheRun) {
  test::TempDir dir;
  const auto p = dir.write("p.toml", command_problem("fail"));
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_cli({"sample", p.string(), "-n", "2000", "--threads", "2", "-o", (dir / "s.csv").string()});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_clean_exit(r, 1, "fail");
  EXPECT_NE(r.err.find("the first 8 runs of the command all failed the same way"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("licence server not reachable"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 20.0);
  EXPECT_FALSE(fs::exists(dir / "s.csv"));
}

TEST(Hostile, FailureReasonsNameBatchFoldersOnlyWhenTheyAreKept) {
  test::TempDir dir;
  // Half the designs fail (the script crashes when w > 0.5); with 2 good and 2 bad per
  // batch the model never stops early.
  const std::string script = (dir / "half.sh").string();
  {
    std::ofstream f(script);
    f << "#!/bin/sh\nawk -F, 'NR > 1 && $3 > 0.5 { bad = 1 } END { exit bad }' \"$1\" || { echo broken >&2; exit 4; }\n"
         "awk -F, 'BEGIN { OFS = \",\" } NR == 1 { print \"id\", \"y\", \"z\"; next } { print $1, 2 * $2, $2 * $2 }' \"$1\" > \"$2\"\n";
  }
  fs::permissions(script, fs::perms::owner_all);
  for (const bool keep : {false, true}) {
    std::string text = command_problem("ok", "", keep ? "keep_files = true" : "");
    const auto at = text.find("command = ");
    text.replace(at, text.find('\n', at) - at, fmt::format("command = \"{} {{input}} {{output}}\"", script));
    const auto p = dir.write("p.toml", text);
    const auto out = dir / "s.csv";
    const auto r = run_cli({"sample", p.string(), "-n", "16", "--method", "sobol", "-o", out.string()});
    expect_clean_exit(r, 0, keep ? "kept" : "removed");
    const std::string csv = read_file(out);
    EXPECT_NE(csv.find("exited with status 4"), std::string::npos);
    if (!keep) {
      EXPECT_EQ(csv.find("solspace-cmd-"), std::string::npos) << csv;
      EXPECT_EQ(batch_folders(dir / "scratch"), 0U);
    } else {
      // Every folder a reason names exists, for the user to look into.
      const auto at2 = csv.find("batch folder ");
      ASSERT_NE(at2, std::string::npos) << csv;
      const std::string folder = csv.substr(at2 + 13, csv.find_first_of(",\n\"", at2 + 13) - at2 - 13);
      EXPECT_TRUE(fs::is_directory(folder)) << folder;
      EXPECT_TRUE(fs::exists(fs::path(folder) / "stderr.log"));
    }
  }
}

// --------------------------------------------- concurrency, stale files

TEST(Hostile, ASecondRunIntoTheSameFolderIsRefusedWhileTheFirstRuns) {
  test::TempDir dir;
  const auto p = dir.write("p.toml", command_problem("slow", kWorkflow));
  { std::ofstream((dir / "SLOW").string()) << ""; }
  const std::string out = (dir / "out").string();
  CliProcess first({"run", p.string(), "-o", out});
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "pids") && !pids_in(dir / "pids").empty(); }, 20.0));
  {
    // Bounded: without the lock the second run would wait on the slow simulator too.
    CliProcess second({"run", p.string(), "-o", out});
    EXPECT_EQ(second.wait(20.0), 2) << "second run (-1: still running after 20 s)\n" << second.err();
    EXPECT_NE(second.err().find(out + ": the output folder is in use by process " + std::to_string(first.pid())),
              std::string::npos)
        << second.err();
  }
  first.signal(SIGKILL);
  first.wait(10.0);
  // A lock dies with its process: the next run gets the folder.
  fs::remove(dir / "SLOW");
  const auto third = run_cli({"run", p.string(), "-o", out, "--resume"});
  expect_clean_exit(third, 0, "after the holder died");
}

TEST(Hostile, ResumeRerunsAStepWhoseFilesWereCutShortOrCorrupted) {
  test::TempDir dir;
  const std::string crash = read_file(kCrash);
  const auto p = dir.write("p.toml", crash.substr(0, crash.find("[workflow]")) +
                                         "[workflow]\nseed = 5\n[[workflow.step]]\nkind = \"sample\"\nn = 300\n"
                                         "[[workflow.step]]\nkind = \"box\"\nmode = \"probabilistic\"\n");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(run_cli({"run", p.string(), "-o", out}).exit_code, 0);
  const fs::path samples = dir / "out" / "01-sample" / "samples.csv";
  const fs::path box = dir / "out" / "02-box" / "box.json";
  const std::string full_samples = read_file(samples), full_box = read_file(box);
  // Cut samples.csv at a row boundary, as a crash of another tool might.
  write_file_atomically(samples, full_samples.substr(0, full_samples.find('\n', full_samples.size() / 2) + 1));
  auto r = run_cli({"run", p.string(), "-o", out, "--resume"});
  expect_clean_exit(r, 0, "resume after truncation");
  EXPECT_NE(r.err.find("sample: not reused: " + samples.string() + " changed since it was written"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(samples), full_samples);
  EXPECT_EQ(read_file(box), full_box);
  // A corrupt box.json: the box step reruns; reading it directly names the file.
  write_file_atomically(box, "{\"variables\": {\"F1\": ");
  const auto v = run_cli({"verify", kCrash, "--box", box.string(), "-n", "10"});
  expect_clean_exit(v, 2, "corrupt box");
  EXPECT_NE(v.err.find(box.string() + ": not valid JSON"), std::string::npos) << v.err;
  r = run_cli({"run", p.string(), "-o", out, "--resume"});
  expect_clean_exit(r, 0, "resume after corruption");
  EXPECT_NE(r.err.find("box: not reused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sample: reused"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(box), full_box);
}

// -------------------------------------------------------------- signals

// SIGTERM and SIGINT while simulators run: their process groups die, their
// folders go, the exit code is 128 + the signal, and --resume completes the run.
TEST(Hostile, SignalsKillTheSimulatorsAndLeaveAResumableRun) {
  for (const int sig : {SIGTERM, SIGINT}) {
    test::TempDir dir;
    const auto p = dir.write("p.toml", command_problem("slow", kWorkflow));
    { std::ofstream((dir / "SLOW").string()) << ""; }
    const std::string out = (dir / "out").string();
    {
      CliProcess run({"run", p.string(), "-o", out, "--threads", "2"});
      ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "pids") && !pids_in(dir / "pids").empty(); }, 20.0));
      ASSERT_GE(batch_folders(dir / "scratch"), 1U);
      run.signal(sig);
      EXPECT_EQ(run.wait(20.0), 128 + sig) << run.err();
      EXPECT_NE(run.err().find("interrupted by"), std::string::npos) << run.err();
    }
    for (const pid_t pid : pids_in(dir / "pids")) EXPECT_TRUE(wait_until([&] { return !alive(pid); }, 5.0)) << pid;
    EXPECT_EQ(batch_folders(dir / "scratch"), 0U);
    // Nothing half-written: every file of the folder is complete JSON or CSV, and the
    // interrupted step is marked so that --resume runs it again.
    EXPECT_NE(read_file(dir / "out" / "run.json").find("\"interrupted\""), std::string::npos);
    fs::remove(dir / "SLOW");
    const auto r = run_cli({"run", p.string(), "-o", out, "--resume"});
    expect_clean_exit(r, 0, "resume after a signal");
    EXPECT_TRUE(fs::exists(dir / "out" / "report.html"));
  }
}

// kill -9 at several points of a run, then --resume: the results are those
// of a run that was never interrupted.
TEST(Hostile, KillNineAtSeveralPointsThenResumeGivesIdenticalResults) {
  test::TempDir dir;
  const auto p = dir.write("p.toml", command_problem("sleepy", kWorkflow));
  const std::string reference = (dir / "reference").string();
  ASSERT_EQ(run_cli({"run", p.string(), "-o", reference}).exit_code, 0);
  const std::vector<std::string> files = {"02-sample/samples.csv", "03-sweep/sweep.csv", "04-validate/validation.csv",
                                          "01-evaluate/designs.csv"};
  for (const auto& f : files) ASSERT_TRUE(fs::exists(fs::path(reference) / f)) << f;
  for (const double at : {0.15, 0.5, 1.0, 1.6}) {
    const std::string out = (dir / fmt::format("killed-{}", at)).string();
    {
      CliProcess run({"run", p.string(), "-o", out});
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
      run.signal(SIGKILL);
      run.wait(10.0);
    }
    const auto r = run_cli({"run", p.string(), "-o", out, "--resume"});
    expect_clean_exit(r, 0, fmt::format("resume after kill -9 at {} s", at));
    for (const auto& f : files) EXPECT_EQ(read_file(fs::path(out) / f), read_file(fs::path(reference) / f)) << f << " at " << at;
  }
}

}  // namespace
}  // namespace solspace
