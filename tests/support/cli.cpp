#include "cli.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "temp_dir.hpp"

namespace solspace::test {

std::string solspace_binary() { return std::string(SOLSPACE_BINARY_DIR) + "/bin/solspace"; }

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

CliResult run_cli(const std::vector<std::string>& args) {
  TempDir tmp;
  std::string cmd = quote(solspace_binary());
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" >").append(quote((tmp / "out").string())).append(" 2>").append(quote((tmp / "err").string()));
  CliResult r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(tmp / "out");
  r.err = slurp(tmp / "err");
  return r;
}

}  // namespace solspace::test
