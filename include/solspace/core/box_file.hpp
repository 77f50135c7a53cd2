#pragma once
// Box files (JSON): {"variables": {name: {"lower": x, "upper": x, "unit": s}}, ...}.
// `solspace box` writes them with more fields; anything that reads a box
// (sample --box, verify --box, cascade) reads the ranges through here.
#include <string>

#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"

namespace solspace {

// Variables missing from the file keep their design-space range. Throws
// InputError naming the file and field for an unknown variable, a range
// with lower > upper, or a malformed file.
Box read_box_file(const Problem& problem, const std::string& path);

}  // namespace solspace
