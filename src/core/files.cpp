#include "solspace/core/files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "solspace/core/error.hpp"

namespace solspace {
namespace fs = std::filesystem;

namespace {
const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}
}  // namespace

fs::path write_target(const fs::path& path) {
  fs::path target = path;
  for (int hops = 0;; ++hops) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(target, ec);
    if (ec || st.type() == fs::file_type::not_found || st.type() == fs::file_type::regular) return target;
    if (st.type() != fs::file_type::symlink)
      throw InputError(fmt::format("{}: is {}; solspace writes regular files only (give the name of a file)",
                                   path.string(), kind_of(st.type())));
    if (hops >= 40) throw InputError(fmt::format("{}: too many levels of symbolic links", path.string()));
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) throw InputError(fmt::format("{}: cannot read the symbolic link: {}", path.string(), ec.message()));
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
}

void write_file_atomically(const fs::path& requested, std::string_view content) {
  const fs::path path = write_target(requested);
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw RuntimeError(fmt::format("{}: cannot create the directory: {}", path.parent_path().string(), ec.message()));
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const fs::path tmp = path.string() + fmt::format(".tmp.{}.{:x}", ::getpid(), rng());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw RuntimeError(fmt::format("{}: cannot write the file", requested.string()));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw RuntimeError(fmt::format("{}: writing failed (disk full?)", requested.string()));
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw RuntimeError(fmt::format("{}: cannot rename the temporary file: {}", requested.string(), ec.message()));
  }
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(fmt::format("{}: is a directory; a file was expected", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the file", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t fnv1a64(std::string_view text, std::uint64_t h) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

FileCheck check_file(const fs::path& path) {
  const std::string text = read_file(path);
  return {text.size(), fnv1a64(text)};
}

namespace {
fs::path folder_lock_file(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  return folder / ".solspace.lock";
}
}  // namespace

FileLock::FileLock(const fs::path& file, const fs::path& subject, const std::string& what) {
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RuntimeError(fmt::format("{}: cannot open the lock file: {}", file.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[64] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw RuntimeError(fmt::format("{}: cannot lock {}: {}", subject.string(), file.string(), std::strerror(err)));
    const std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("another process");
    throw InputError(fmt::format("{}: {} is in use by {} (a second writer would mix its files); wait for it to end or "
                                 "choose another one",
                                 subject.string(), what, holder));
  }
  const std::string me = fmt::format("process {}", ::getpid());
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The holder's name is only for the message of a second writer.
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FolderLock::FolderLock(const fs::path& folder, const std::string& what) : lock_(folder_lock_file(folder), folder, what) {}

}  // namespace solspace
