#include "cli.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <chrono>
#include <csignal>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

#include "temp_dir.hpp"

namespace solspace::test {

// SOLSPACE_TEST_BINARY runs the CLI tests against another build (an older
// one, to show that a test fails there).
std::string solspace_binary() {
  if (const char* other = std::getenv("SOLSPACE_TEST_BINARY"); other != nullptr && *other != '\0') return other;
  return std::string(SOLSPACE_BINARY_DIR) + "/bin/solspace";
}

namespace {
// Single-quoted for /bin/sh; a quote inside becomes '\''.
std::string quote(const std::string& s) {
  std::string q(1, '\'');
  for (char c : s) {
    if (c == '\'') {
      for (char e : {'\'', '\\', '\'', '\''}) q.push_back(e);
    } else {
      q.push_back(c);
    }
  }
  q.push_back('\'');
  return q;
}
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

CliResult run_cli(const std::vector<std::string>& args) { return run_program(solspace_binary(), args); }

CliResult run_program(const std::string& program, const std::vector<std::string>& args) {
  TempDir tmp;
  std::string cmd = quote(program);
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" >").append(quote((tmp / "out").string())).append(" 2>").append(quote((tmp / "err").string()));
  CliResult r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(tmp / "out");
  r.err = slurp(tmp / "err");
  return r;
}

long long stored_evaluations(const std::string& store) {
  // The table's row of model 1: "    1  NAME  EVALUATIONS  FAILED  ...".
  const auto r = run_cli({"store", "info", store});
  std::istringstream lines(r.out);
  for (std::string line; r.exit_code == 0 && std::getline(lines, line);) {
    std::istringstream words(line);
    std::string model, name;
    long long evaluations = -1;
    if (words >> model >> name >> evaluations && model == "1") return evaluations;
  }
  return -1;
}

std::size_t wait_until_steady(const std::function<std::size_t()>& count, int limit) {
  std::size_t last = count();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(limit);
  for (auto steady_since = std::chrono::steady_clock::now();
       std::chrono::steady_clock::now() - steady_since < std::chrono::seconds(1) && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (const std::size_t now = count(); now != last) last = now, steady_since = std::chrono::steady_clock::now();
  }
  return last;
}

CliProcess::CliProcess(const std::vector<std::string>& args) : CliProcess(solspace_binary(), args) {}

CliProcess::CliProcess(const std::string& program, const std::vector<std::string>& args) {
  char templ[] = "/tmp/solspace-cli-XXXXXX";
  dir_ = ::mkdtemp(templ);
  std::string cmd = "exec " + quote(program);
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" >").append(quote(dir_ + "/out")).append(" 2>").append(quote(dir_ + "/err"));
  std::vector<std::string> argv_store = {"/bin/sh", "-c", cmd};
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv.data(), environ) == 0) pid_ = pid;
}

CliProcess::~CliProcess() {
  if (pid_ > 0 && exit_code_ < 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void CliProcess::signal(int sig) const {
  if (pid_ > 0) ::kill(pid_, sig);
}

int CliProcess::wait(double seconds) {
  if (exit_code_ >= 0 || pid_ <= 0) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string CliProcess::out() const { return slurp(dir_ + "/out"); }
std::string CliProcess::err() const { return slurp(dir_ + "/err"); }

}  // namespace solspace::test
