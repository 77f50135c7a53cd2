#pragma once
// The frugal box mode, for models too expensive for thousands of
// evaluations (a simulator that takes minutes per design).
//
//   start        the reference design, or a good design found by a search
//   initial      a space-filling sample of the design space and of the
//                neighbourhood of the start design (true model)
//   rounds       fit GPs of the requirement margins to every true evaluation
//                near the box; compute the certified box of the pessimistic
//                margins mean - kappa sd with the box optimiser (no true
//                evaluations); evaluate on the true model a batch chosen where
//                it decides something: the critical designs of the GPs' final
//                worst-case search (the box's critical corners and faces), and
//                the designs just inside and outside the box whose class the
//                GPs are least sure of (the U function of AK-MCS: Echard,
//                Gayton & Lemaire 2011, Structural Safety 33(2)); until the box
//                is stable and every true design in it good
//   certify      a worst-case search on the true model (seeded by every true
//                design known in the box); a violation sends it back to the rounds
//   statement    a fresh uniform sample of the box on the true model, the
//                Beta purity statement of certified mode; a bad design sends
//                it back to the rounds, and the next statement is stricter
//                (required_probability)
//
// The GPs never decide the verdict: both statements rest on true evaluations.
// docs/solution-boxes.md ("Frugal mode") describes it.
#include <optional>

#include "solspace/box/optimizer.hpp"

namespace solspace {

// A frugal box (options.mode is ignored: the run is frugal).
BoxResult frugal_box(const Problem& problem, Evaluator& evaluator, const BoxOptions& options,
                     const std::optional<Box>& start_box = std::nullopt);

// The box of options.mode: frugal_box() for BoxMode::frugal, else the box optimiser.
BoxResult compute_box(const Problem& problem, Evaluator& evaluator, const BoxOptions& options,
                      const std::optional<Box>& start_box = std::nullopt);

}  // namespace solspace
