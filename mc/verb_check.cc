// sgf-mc check CAMPAIGN.yaml: validate and print the expanded plan without running anything.
// Reads the campaign, its material file and (when it exists) the store; writes nothing.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "Campaign.h"
#include "CostEstimate.h"
#include "CampaignStoreCheck.h"
#include "CampaignTypes.h"
#include "TaskList.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {
struct Layout {
  int ranks = 1, threads = 1;
};
Layout farmLayout(int cores, std::size_t tasks, int parts) {
  if (parts <= 1 || tasks >= static_cast<std::size_t>(cores)) return {cores, 1};
  const int perTask = cores / static_cast<int>(std::max<std::size_t>(tasks, 1));
  const int threads = std::max(1, std::min(parts, perTask));
  return {std::max(1, cores / threads), threads};
}
}  // namespace

Action addCheckVerb(CLI::App& app) {
  struct Options {
    std::string file, output, packing, packingFormat;
    bool json = false;
    int layoutCores = 0;
    double rate = 0;
  };
  auto* check =
      app.add_subcommand("check", "Validate a campaign file and print its plan; runs nothing, writes nothing");
  auto o = std::make_shared<Options>();
  check->add_option("campaign", o->file, "campaign file (YAML, schema 1; io/campaign-reference.md lists every key)")->required();
  check->add_option("--output", o->output, "store path overriding campaign.output (relative to the working directory)");
  check->add_option("--packing", o->packing, "describe the campaign with this packing file as sample.packing");
  check->add_option("--packing-format", o->packingFormat, "format of --packing: auto (by content), sgf, yade or lammps")
      ->check(CLI::IsMember({"auto", "sgf", "yade", "lammps"}));
  check->add_flag("--json", o->json, "print the plan, the resolved spec (SI units) and the cost as JSON");
  check->add_option("--rate", o->rate,
                    "price the cost at this machine's rate: particle-steps per CPU-second of one core at 3000 "
                    "particles, as `sgf-mc bench dem --particles 3000` prints it (particle_steps_per_cpu_s); "
                    "default the reference machine's 1e7")
      ->check(CLI::Range(1.0e3, 1.0e10));
  check->add_option("--layout", o->layoutCores,
                    "print only 'RANKS THREADS' for this many cores: how the job scripts split them between farm "
                    "ranks and threads per task")
      ->check(CLI::Range(1, 1 << 24));
  return [o] {
    LoadOptions load(o->output);
    load.packingOverride = o->packing;
    load.packingFormatOverride = o->packingFormat;
    const CampaignSpec spec = loadCampaign(o->file, load);
    CostEstimate plan = estimateCost(spec);
    if (o->rate > 0) priceAtRate(plan, o->rate);
    if (o->layoutCores > 0) {
      // The farm is perfectly parallel while there are tasks for every core; threads (less than
      // perfectly parallel) only take the cores that tasks cannot use.
      const std::size_t tasks = campaignTypeActions(spec.type).concurrentTasks(spec);
      const Layout l = farmLayout(o->layoutCores, tasks, plan.parts);
      std::cout << l.ranks << " " << l.threads << "\n";
      return 0;
    }
    const StoreState store = inspectStore(spec);
    std::cout << (o->json ? checkJson(spec, plan, store) : checkText(spec, plan, store));
    return 0;
  };
}

}  // namespace sgf::cli
