// The space2d step: the two-dimensional solution space (space2d/optimizer.hpp)
// from the latest box step's box, polygons for the problem's [[space.group]]
// pairs and intervals for the rest, then its independent verification on the
// model (fresh sample, worst-case search) in the same step, so that the report
// shows the space with its statement.
#include <fmt/format.h>

#include "solspace/box/options_file.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/compensation/compensation.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"
#include "solspace/space2d/optimizer.hpp"
#include "solspace/space2d/verify.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {
namespace {

constexpr std::uint64_t kVerifyStream = 1;

std::vector<std::string> space2d_step_keys() {
  std::vector<std::string> keys = box_option_keys();
  keys.insert(keys.end(), {"verify_samples", "refine_only", "convex"});
  return keys;
}

StepResult run_space2d(StepContext& ctx) {
  const Problem& p = ctx.problem;
  Space2dOptions o;
  o.box = read_box_options(ctx.settings, p);
  o.box.seed = ctx.seed;  // the step's seed, from the workflow's
  const SpaceGroupSettings groups = read_space_groups(p);
  o.max_vertices = groups.max_vertices;
  o.convex = ctx.settings.boolean_or("convex", groups.convex);  // the step's key over [space] convex
  o.explore = !ctx.settings.boolean_or("refine_only", false);
  const Box start = read_box_file(p, (ctx.latest("box").dir / "box.json").string());
  if (const auto late = late_variable(p))  // as the box step: every variable gets a range here
    ctx.log(fmt::format("  note: {} is marked late; the 2-D space gives it an interval (compensation is the compensation step)",
                        p.variables[*late].name));
  const Space2dResult r = optimize_space2d(p, ctx.evaluator, groups, o, start);
  Json space = space2d_json(p, r, o);
  space.erase("seconds");  // a timing: run.json has the step's wall time

  VerifyOptions vo;
  vo.samples = ctx.settings.count("verify_samples", kStepVerifySamples, 1, kMaxDesignCount);
  vo.seed = derive_seed(ctx.seed, kVerifyStream);
  vo.worst_case.max_corners = o.box.worst_case.max_corners;  // the step's `max_corners`, as in certification
  const Verification v = verify_space(p, ctx.evaluator, r.space, vo);
  Json verification = verification_json(p, v);
  verification.erase("seconds");
  space["verification"] = verification;
  write_json_file(ctx.path("space.json"), space);

  ctx.log(fmt::format("  2-D space: volume fraction {:.4g} against the box's {:.4g} (x {:.3f}); {} evaluations{}",
                      r.volume_fraction, r.start_volume_fraction, r.volume_fraction / r.start_volume_fraction, r.evaluations,
                      certifies(r.mode) ? (r.certified ? "; certified" : "; NOT certified: " + r.message) : ""));
  ctx.log(fmt::format("  verification: {} of {} good, worst margin {:.4g}{}", v.good, v.samples, v.worst_case.worst_margin,
                      v.violates ? "  VIOLATES" : ""));
  StepResult result;
  result.files = {"space.json"};
  result.summary = {{"certified", r.certified},
                    {"volume_fraction", r.volume_fraction},
                    {"box_volume_fraction", r.start_volume_fraction},
                    {"evaluations", r.evaluations},
                    {"verified_good", v.good},
                    {"verified_samples", v.samples},
                    {"violates", v.violates},
                    {"worst_margin", v.worst_case.found() ? Json(v.worst_case.worst_margin) : Json(nullptr)}};
  return result;
}

}  // namespace

StepKind space2d_step() {
  return {"space2d",
          "compute the 2-D solution space (polygons for the [[space.group]] pairs) from the box, and verify it",
          space2d_step_keys(),
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            read_box_options(s, lp.problem);
            s.count("verify_samples", kStepVerifySamples, 1, kMaxDesignCount);
            s.boolean_or("refine_only", false);
            s.boolean_or("convex", true);
            require_earlier(s, earlier, "box", "the 2-D space starts from the box of an earlier box step");
            if (read_space_groups(lp.problem).pairs.empty())
              s.fail("kind", "the problem has no [[space.group]]: list the pairs of variables that form polygons");
          },
          run_space2d};
}

}  // namespace solspace::workflow
