#pragma once
// Wall-clock stamps for the records solspace writes (run.json, the store).
#include <string>

namespace solspace {

// The current time in UTC, ISO 8601: "2026-12-18T09:30:00Z".
std::string now_iso();

}  // namespace solspace
