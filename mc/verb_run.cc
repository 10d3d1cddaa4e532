// sgf-mc CAMPAIGN.yaml: run or resume a campaign under MPI (mc/Farm.h): validates the campaign on every
// rank, prints the plan on rank 0, creates or resumes the store and farms the DEM tasks out.
#include <CLI/CLI.hpp>
#include <memory>

#include "Farm.h"
#include "Log.h"
#include "RealizationTask.h"
#include "Verbs.h"

namespace sgf::cli {

Action addRunVerb(CLI::App& app) {
  auto o = std::make_shared<RunRequest>();
  o->summary = true;
  app.add_option("campaign", o->campaignFile, "campaign file to run or resume");
  app.add_option("--output", o->output, "store path overriding campaign.output (relative to the working directory)");
  app.add_flag("--retry-failed", o->farm.retryFailed,
               "rerun the tasks the store records as failed (by default they stay failed on a resume)");
  app.add_option("--slice-steps", o->farm.sliceSteps,
                 "DEM steps a rank runs between two looks at the farm's messages (default 200)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  app.add_option("--progress-interval", o->farm.progressInterval,
                 "seconds between progress lines when stderr is not a terminal (default 30)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_flag("!--no-summary", o->summary, "do not end with the N_U table per COV level and CSA");
  return [o] {
    if (o->campaignFile.empty()) {
      log::error("no campaign file given (see sgf-mc --help)");
      return 2;
    }
    return runVerb(*o, [] { return demTaskFactory(); });
  };
}

}  // namespace sgf::cli
