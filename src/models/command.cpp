#include "solspace/models/command.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/interrupt.hpp"
#include "solspace/core/toml_reader.hpp"

extern char** environ;

namespace solspace {
namespace fs = std::filesystem;

bool CommandSpec::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (command.find_first_not_of(" \t\r\n") == std::string::npos) return fail("command is empty");
  if (qois.empty()) return fail("no QoIs to read back");
  if (timeout.count() <= 0) return fail("timeout must be positive");
  if (batch_size == 0) return fail("batch_size must be at least 1");
  return true;
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}

std::string tail_of_file(const fs::path& p, std::size_t max_chars = 400) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

fs::path make_batch_dir(const fs::path& parent) {
  fs::create_directories(parent);
  // The process in the name too: ranks on several nodes may share one scratch folder.
  std::string templ = (parent / fmt::format("solspace-cmd-{}-XXXXXX", ::getpid())).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw RuntimeError(fmt::format("cannot create a folder in {}: {}", parent.string(), std::strerror(errno)));
  return fs::path(buf.data());
}

struct ProcessResult {
  bool started = false;
  bool timed_out = false;
  bool interrupted = false;
  int exit_status = -1;  // valid when exited normally
  int signal = 0;
  std::string spawn_error;
};

// Runs `sh -c command` in its own process group, with stdout and stderr
// redirected to files, and kills the whole group on timeout.
ProcessResult run_process(const std::string& command, const fs::path& cwd, const fs::path& log_out,
                          const fs::path& log_err, const std::vector<std::string>& env_extra,
                          std::chrono::milliseconds timeout) {
  ProcessResult r;
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log_out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log_err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);

  // The shell changes directory first, so the spawn itself needs no chdir.
  const std::string full = fmt::format("cd {} && {}", shell_quote(cwd.string()), command);
  std::vector<std::string> args = {"/bin/sh", "-c", full};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; e && *e; ++e) env_store.emplace_back(*e);
  for (const auto& e : env_extra) env_store.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/bin/sh", &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    r.spawn_error = std::strerror(rc);
    return r;
  }
  r.started = true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto sleep = std::chrono::microseconds(200);
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      r.spawn_error = std::strerror(errno);
      return r;
    }
    const bool interrupted = interrupt_signal() != 0;
    if (interrupted || std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      (interrupted ? r.interrupted : r.timed_out) = true;
      return r;
    }
    std::this_thread::sleep_for(sleep);
    sleep = std::min(sleep * 2, std::chrono::microseconds(20000));
  }
  // Children the command left behind in its group must not outlive it.
  ::kill(-pid, SIGKILL);
  if (WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

// The words of a command line as the shell splits them (quotes honoured;
// expansions and operators are not: only the first words matter here).
std::vector<std::string> shell_words(const std::string& line) {
  std::vector<std::string> words;
  std::string w;
  bool any = false;
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < line.size()) w += line[++i];
      else w += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      any = true;
    } else if (c == '\\' && i + 1 < line.size()) {
      w += line[++i];
      any = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (any || !w.empty()) words.push_back(w);
      w.clear();
      any = false;
    } else if (c == ';' || c == '|' || c == '&') {
      break;  // the rest is another command
    } else {
      w += c;
    }
  }
  if (any || !w.empty()) words.push_back(w);
  return words;
}

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// The simulator's input: rows [first, first+count) of `designs`, with ids from 0.
std::string input_csv(const std::vector<std::string>& variables, const Matrix& designs, Eigen::Index first,
                      Eigen::Index count) {
  std::vector<std::string> header = {"id"};
  header.insert(header.end(), variables.begin(), variables.end());
  CsvWriter w(header);
  for (Eigen::Index i = 0; i < count; ++i) {
    w.field(static_cast<long long>(i));
    for (Eigen::Index j = 0; j < designs.cols(); ++j) w.field(designs(first + i, j));
    w.end_row();
  }
  return w.str();
}

// Why a process failed as a whole; empty when it ran and exited with 0.
// `kept` names the kept batch folder, `err_note` adds the tail of stderr.
std::string process_failure(const ProcessResult& pr, std::chrono::milliseconds timeout, const std::string& kept,
                            const std::string& err_note) {
  if (!pr.started) return fmt::format("command could not be started: {}{}", pr.spawn_error, kept);
  if (pr.timed_out) return fmt::format("command timed out after {} s{}", static_cast<double>(timeout.count()) / 1000.0, kept);
  if (pr.signal) return fmt::format("command killed by signal {}{}", pr.signal, err_note);
  if (pr.exit_status != 0) return fmt::format("command exited with status {}{}", pr.exit_status, err_note);
  return "";
}

// The QoIs of rows [first, first+count) from the output table (by id, with
// `id_col` its id column) into `out`; a row missing, given twice, reporting
// an error or with a QoI that is not a finite number fails its design.
void take_results(const CsvTable& t, std::size_t id_col, const std::vector<std::string>& qois, Eigen::Index first,
                  Eigen::Index count, EvaluationBatch& out) {
  std::vector<std::optional<std::size_t>> qcol(qois.size());
  for (std::size_t q = 0; q < qois.size(); ++q) qcol[q] = t.column(qois[q]);
  const auto err_col = t.column("error");

  // Rows by id; an id given twice is not trusted (which row would be right?).
  constexpr long long kTwice = -2;
  std::vector<long long> row_of(static_cast<std::size_t>(count), -1);
  std::vector<int> rows_of(static_cast<std::size_t>(count), 0);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    auto id = parse_double(t.rows[r][id_col]);
    if (!id || *id < 0 || *id >= static_cast<double>(count) || *id != std::floor(*id)) continue;
    const auto k = static_cast<std::size_t>(*id);
    ++rows_of[k];
    row_of[k] = rows_of[k] == 1 ? static_cast<long long>(r) : kTwice;
  }
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto gi = static_cast<std::size_t>(first + i);
    const long long r = row_of[static_cast<std::size_t>(i)];
    if (r == kTwice) {
      out.fail(gi, fmt::format("the command's output has {} rows for id {}", rows_of[static_cast<std::size_t>(i)], i));
      continue;
    }
    if (r < 0) {
      out.fail(gi, fmt::format("no result row for id {} in the command's output", i));
      continue;
    }
    const auto& row = t.rows[static_cast<std::size_t>(r)];
    if (err_col && !row[*err_col].empty()) {
      out.fail(gi, fmt::format("command reported: {}", row[*err_col]));
      continue;
    }
    for (std::size_t q = 0; q < qois.size(); ++q) {
      if (!qcol[q]) {
        out.fail(gi, fmt::format("the command's output has no column '{}'", qois[q]));
        break;
      }
      const std::string& text = row[*qcol[q]];
      auto v = parse_double(text);
      if (!v) {
        out.fail(gi, fmt::format("QoI '{}' is not a number: '{}'", qois[q], text));
        break;
      }
      if (!std::isfinite(*v)) {
        out.fail(gi, fmt::format("QoI '{}' is {}", qois[q], std::isnan(*v) ? "NaN" : "infinite"));
        break;
      }
      out.values(first + i, static_cast<Eigen::Index>(q)) = *v;
    }
  }
}

}  // namespace

std::string check_command_line(const std::string& command, const fs::path& working_directory) {
  const std::vector<std::string> words = shell_words(command);
  std::size_t i = 0;
  while (i < words.size() && words[i].find('=') != std::string::npos && words[i].find('=') > 0 &&
         words[i].find('/') > words[i].find('='))
    ++i;  // VAR=value before the program
  if (i >= words.size()) return "is empty: give the command line that runs the simulator";
  const std::string& program = words[i];
  if (program.find('{') != std::string::npos || program.find('$') != std::string::npos) return {};  // known only when it runs
  static const std::vector<std::string> builtins = {"cd", "exec", ".", "source", "eval", "set", "export", "test", "[",
                                                    "true", "false", "if", "for", "while", "case", "{", "(", "!",
                                                    "command", "time", "ulimit", "umask", "echo", "printf", "exit"};
  if (std::find(builtins.begin(), builtins.end(), program) != builtins.end()) return {};
  if (program.find('/') != std::string::npos) {
    const fs::path p = fs::path(program).is_absolute() ? fs::path(program) : working_directory / program;
    std::error_code ec;
    if (!fs::exists(p, ec))
      return fmt::format("the program '{}' does not exist (looked for {}, relative to the working directory)", program,
                         p.string());
    if (!is_executable_file(p))
      return fmt::format("'{}' ({}) is not an executable file: make it executable (chmod +x) or run it with its "
                         "interpreter (sh {}, python3 {})",
                         program, p.string(), program, program);
  } else {
    bool found = false;
    std::istringstream path(std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin");
    for (std::string dir; std::getline(path, dir, ':') && !found;)
      found = is_executable_file(fs::path(dir.empty() ? "." : dir) / program);
    if (!found)
      return fmt::format("the program '{}' is not on PATH (write ./{} for a script in the working directory {})", program,
                         program, working_directory.string());
  }
  // An interpreter: the script it runs must be there.
  static const std::vector<std::string> interpreters = {"sh", "bash", "dash", "zsh", "python", "python3", "perl",
                                                        "ruby", "Rscript", "node", "julia", "octave"};
  const std::string base = fs::path(program).filename().string();
  if (std::find(interpreters.begin(), interpreters.end(), base) != interpreters.end() && i + 1 < words.size()) {
    const std::string& script = words[i + 1];
    if (!script.empty() && script[0] != '-' && script.find('{') == std::string::npos &&
        script.find('$') == std::string::npos) {
      const fs::path p = fs::path(script).is_absolute() ? fs::path(script) : working_directory / script;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec))
        return fmt::format("the script '{}' of '{}' does not exist (looked for {})", script, program, p.string());
    }
  }
  return {};
}

CommandModel::CommandModel(CommandSpec spec) {
  std::string why;
  if (!spec.IsValid(&why)) throw InputError("command model: " + why);
  if (spec.scratch.empty()) spec.scratch = fs::temp_directory_path();
  spec_ = std::make_shared<const CommandSpec>(std::move(spec));
  watch_ = std::make_shared<FailureWatch>();
}

// The first processes' endings: while every one failed with the same
// reason, the simulator is probably not there at all.
struct CommandModel::FailureWatch {
  std::mutex m;
  int same = 0;          // failures with `reason` so far, none good
  bool disarmed = false;  // a process succeeded, or two failed differently
  std::string reason;
};

void CommandModel::watch(bool failed, const std::string& full_reason) const {
  // The same failure in different batches differs only in the folder it names, when folders are kept.
  const std::string reason = full_reason.substr(0, full_reason.find("; batch folder "));
  std::lock_guard lock(watch_->m);
  FailureWatch& w = *watch_;
  if (w.disarmed) return;
  if (!failed || (w.same > 0 && reason != w.reason)) {
    w.disarmed = true;
    return;
  }
  w.reason = reason;
  if (++w.same >= kSystematicFailures)
    throw EvaluationAborted(fmt::format(
        "the first {} runs of the command all failed the same way, so the rest would too: {} (docs/models.md, "
        "\"Failures\")",
        kSystematicFailures, reason));
}

bool CommandModel::run_batch(const Matrix& designs, Eigen::Index first, Eigen::Index count, EvaluationBatch& out,
                             std::string& reason) const {
  const auto& spec = *spec_;
  const fs::path dir = make_batch_dir(spec.scratch);
  struct Cleanup {
    const fs::path& dir;
    bool keep;
    ~Cleanup() {
      std::error_code ec;
      if (!keep) fs::remove_all(dir, ec);
    }
  } cleanup{dir, spec.keep_files};

  const fs::path input = dir / "input.csv";
  const fs::path output = dir / "output.csv";
  write_file_atomically(input, input_csv(spec.variables, designs, first, count));

  std::string cmd = replace_all(spec.command, "{input}", shell_quote(input.string()));
  cmd = replace_all(cmd, "{output}", shell_quote(output.string()));
  cmd = replace_all(cmd, "{dir}", shell_quote(dir.string()));
  const auto pr = run_process(cmd, spec.working_directory.empty() ? fs::current_path() : spec.working_directory,
                              dir / "stdout.log", dir / "stderr.log",
                              {"SOLSPACE_INPUT=" + input.string(), "SOLSPACE_OUTPUT=" + output.string(),
                               "SOLSPACE_DIR=" + dir.string()},
                              spec.timeout);
  if (pr.interrupted) throw Interrupted(interrupt_signal());
  const std::string err_tail = tail_of_file(dir / "stderr.log");
  // The batch folder is named only when it is kept: otherwise it is gone when the reason is read.
  const std::string kept = spec.keep_files ? fmt::format("; batch folder {}", dir.string()) : "";
  const std::string err_note = fmt::format("{}{}", err_tail.empty() ? "" : fmt::format(" (stderr: {})", err_tail), kept);
  reason = process_failure(pr, spec.timeout, kept, err_note);
  if (!reason.empty()) return false;

  CsvTable t;
  try {
    t = read_csv_file(output.string());
  } catch (const InputError& e) {
    // The message starts with the file's path, which the folder's removal is about to end.
    std::string what = e.what();
    if (what.rfind(output.string(), 0) == 0) what = "output.csv" + what.substr(output.string().size());
    reason = fmt::format("unreadable output: {}{}", what, kept);
    return false;
  }
  const auto id_col = t.column("id");
  if (!id_col) {
    reason = fmt::format("output.csv has no 'id' column{}", kept);
    return false;
  }
  take_results(t, *id_col, spec.qois, first, count, out);
  return true;
}

void CommandModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  const Eigen::Index n = designs.rows();
  const auto batch = static_cast<Eigen::Index>(spec_->batch_size);
  for (Eigen::Index first = 0; first < n; first += batch) {
    const Eigen::Index count = std::min(batch, n - first);
    std::string reason;
    const bool ran = run_batch(designs, first, count, out, reason);
    watch(!ran, reason);
    if (ran) continue;
    if (count == 1) {
      out.fail(static_cast<std::size_t>(first), reason);
      continue;
    }
    // The process failed as a whole: run each design alone so only the culprits fail.
    for (Eigen::Index i = first; i < first + count; ++i) {
      std::string single;
      const bool alone = run_batch(designs, i, 1, out, single);
      watch(!alone, single);
      if (!alone) out.fail(static_cast<std::size_t>(i), single);
    }
  }
}

Model make_command_model(const ModelContext& ctx) {
  TomlReader m(ctx.model_table, ctx.file, "[model]");
  m.reject_unknown_keys({"type", "description", "command", "working_directory", "timeout", "batch_size", "keep_files",
                         "scratch"});
  CommandSpec spec;
  spec.command = m.string("command");
  if (spec.command.find_first_not_of(" \t\r\n") == std::string::npos)
    m.fail("command", "is empty: give the command line that runs the simulator");
  const auto wd = m.string_or("working_directory", "");
  spec.working_directory = wd.empty() ? ctx.base_dir : (fs::path(wd).is_absolute() ? fs::path(wd) : ctx.base_dir / wd);
  spec.working_directory = fs::absolute(spec.working_directory);
  std::error_code ec;
  if (!fs::is_directory(spec.working_directory, ec))
    m.fail(wd.empty() ? "command" : "working_directory",
           fmt::format("the working directory {} does not exist", spec.working_directory.string()));
  if (const std::string why = check_command_line(spec.command, spec.working_directory); !why.empty())
    m.fail("command", why);
  const double timeout_s = m.number_or("timeout", 60.0);
  if (!(timeout_s > 0 && timeout_s <= 1e6)) m.fail("timeout", "must be a number of seconds from 0 to 1e6 (11 days)");
  spec.timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0));
  spec.batch_size = m.count("batch_size", 1, 1, kMaxDesignCount);
  spec.keep_files = m.boolean_or("keep_files", false);
  if (auto s = m.optional_string("scratch")) spec.scratch = fs::absolute(ctx.base_dir / *s);
  for (const auto& v : ctx.problem.variables) spec.variables.push_back(v.name);
  if (!ctx.qoi_tables || ctx.qoi_tables->empty())
    throw InputError(fmt::format("{}: the command model needs [[qoi]] entries naming the output columns", ctx.file));
  std::size_t index = 0;
  for (const auto& node : *ctx.qoi_tables) {
    TomlReader q(*node.as_table(), ctx.file, fmt::format("[[qoi]] #{}", ++index));
    spec.qois.push_back(q.string("name"));
  }
  return Model(CommandModel(std::move(spec)));
}

}  // namespace solspace
