// solspace: the command-line tool. Exit codes: 0 success, 2 usage or input
// error (the message names the file, line or field), 1 runtime failure,
// 128 + the signal when interrupted (130 for Ctrl-C, 143 for kill).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/interrupt.hpp"
#ifdef SOLSPACE_WITH_MPI
#include "solspace/cluster/mpi.hpp"
#endif

namespace solspace::cli {
std::vector<CommandInfo>& commands() {
  static std::vector<CommandInfo> list;
  return list;
}
bool register_command(CommandInfo info) {
  commands().push_back(std::move(info));
  return true;
}
}  // namespace solspace::cli

int main(int argc, char** argv) {
  using namespace solspace;
#ifdef SOLSPACE_WITH_MPI
  // Under mpirun: rank 0 runs the command below, the other ranks evaluate
  // for it; the session stops them and ends MPI on every way out of main.
  cluster::MpiSession mpi(argc, argv);
  if (mpi.rank() != 0) return mpi.serve();
  cli::set_evaluation_cluster(mpi.cluster());
#endif
  CLI::App app{"solspace: design vibrating systems top-down with solution spaces.\n"
               "Example: solspace check examples/crash2d/problem.toml"};
  app.set_version_flag("--version", std::string("solspace ") + SOLSPACE_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'solspace COMMAND --help' for a command's options and an example.\n"
             "Exit codes: 0 success, 1 runtime failure, 2 usage or input error, 3 (verify) a box holds a bad design,\n"
             "130 and 143 interrupted (Ctrl-C, kill): what was written is kept, and run --resume continues.");

  auto& list = cli::commands();
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  std::function<int()> action;
  for (auto& info : list) {
    CLI::App* sub = app.add_subcommand(info.name, info.description);
    auto run = info.setup(*sub);
    sub->callback([&action, run] { action = run; });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  install_interrupt_handlers();
  try {
    return action ? action() : 0;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "solspace: %s; the files written so far are complete and kept (run --resume continues a run)\n",
                 e.what());
    return e.exit_code();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
