#pragma once
// Writing output files so that a failure never leaves a partial file: the
// content goes to a temporary name in the same directory, then it is renamed.
// Only regular files are written: a symbolic link is followed (the file it
// names is replaced, beside itself), and a device, a FIFO, a socket or a
// directory at the target is an InputError, never replaced by a file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace solspace {

// Writes `content` to `path` atomically; creates parent directories.
// Throws InputError for a target that is not a regular file, RuntimeError
// naming the path for a failure to write.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
std::string read_file(const std::filesystem::path& path);  // InputError when unreadable
// Where a write to `path` goes: the file a chain of symbolic links names, or
// `path` itself. InputError for a loop of links or a target that is not a
// regular file.
std::filesystem::path write_target(const std::filesystem::path& path);

// A fingerprint of a file's contents (FNV-1a, 64 bit) and its size, to
// notice a file changed or cut short after it was written.
struct FileCheck {
  std::uintmax_t size = 0;
  std::uint64_t hash = 0;
  bool operator==(const FileCheck&) const = default;
};
FileCheck check_file(const std::filesystem::path& path);  // InputError when unreadable
std::uint64_t fnv1a64(std::string_view text, std::uint64_t seed = 1469598103934665603ULL);

// An advisory lock (flock on `lock_file`), held as long as the object lives:
// two runs into one output folder, or two writers of one store, would mix
// their files. The second gets an InputError that names `subject` (what the
// lock protects), `what` it is, and the process that holds it.
class FileLock {
 public:
  FileLock(const std::filesystem::path& lock_file, const std::filesystem::path& subject, const std::string& what);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  FileLock(FileLock&& other) noexcept;

 private:
  int fd_ = -1;
};

// The lock of a folder: FOLDER/.solspace.lock (created with the folder).
class FolderLock {
 public:
  FolderLock(const std::filesystem::path& folder, const std::string& what);

 private:
  FileLock lock_;
};

}  // namespace solspace
