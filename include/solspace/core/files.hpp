#pragma once
// Writing output files so that a failure never leaves a partial file: the
// content goes to a temporary name in the same directory, then it is renamed.
#include <filesystem>
#include <string>
#include <string_view>

namespace solspace {

// Writes `content` to `path` atomically; creates parent directories.
// Throws RuntimeError naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
std::string read_file(const std::filesystem::path& path);  // InputError when unreadable

}  // namespace solspace
