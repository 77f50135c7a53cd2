#pragma once
// Box and verify options as a problem file's table gives them (the `box`,
// `verify` and `verify-boxes` workflow steps). Each reader checks the types
// as it reads, then validates with BoxOptions::Validate(problem) or
// VerifyOptions::Validate(), and reports every error at its key (file, line,
// key). What a key leaves out keeps the struct's default.
//
//   mode = "certified"          # or "probabilistic", "frugal"
//   budget = 0                  # evaluations; 0: 3000 + 1000 d (frugal: 1000 + 100 d)
//   samples_per_iteration = 0   # 0: max(100, 10 d)
//   target_purity = 0.99
//   confidence = 0.95
//   trim = "best"               # greedy | centre-first | classic
//   fix = ["F2"]                # at the reference; or { F2 = 600e3 }
//   min_width = { F1 = 1e4 }    # in the variable's unit
//   weight = { F1 = 2 }
//   frugal = { batch = 16 }     # the frugal mode's settings (FrugalOptions)
//
// Verify: samples, method, target_purity, confidence, search (the
// worst-case search, true), space_samples (0: no retained space).
#include <string>
#include <vector>

#include "solspace/box/options.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace {

// The keys read_box_options() reads; a step adds its own.
const std::vector<std::string>& box_option_keys();
BoxOptions read_box_options(const TomlReader& table, const Problem& problem);

const std::vector<std::string>& verify_option_keys();
VerifyOptions read_verify_options(const TomlReader& table);

}  // namespace solspace
