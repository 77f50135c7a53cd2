#pragma once
// The surrogate file: JSON with a format name and a version. Doubles are
// written in their shortest round-trip form, so save -> load -> predict gives
// bit-identical results. A corrupt file, a different format or a newer
// version is rejected with an InputError naming the file and the problem.
#include <filesystem>
#include <string>
#include <string_view>

#include "solspace/surrogate/surrogate.hpp"

namespace solspace {

inline constexpr std::string_view kSurrogateFormat = "solspace-surrogate";
inline constexpr int kSurrogateFormatVersion = 1;

std::string surrogate_to_json(const Surrogate& surrogate, int indent = -1);
Surrogate surrogate_from_json(std::string_view text, const std::string& source);

// Writes atomically (write_file_atomically).
void save_surrogate(const Surrogate& surrogate, const std::filesystem::path& path);
Surrogate load_surrogate(const std::filesystem::path& path);

}  // namespace solspace
