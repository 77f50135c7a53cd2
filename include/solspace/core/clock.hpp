#pragma once
// Wall-clock stamps for the records solspace writes (run.json, the store),
// and elapsed times for the summaries.
#include <chrono>
#include <string>

namespace solspace {

// The current time in UTC, ISO 8601: "2026-12-18T09:30:00Z".
std::string now_iso();

// Seconds on the steady clock since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace solspace
