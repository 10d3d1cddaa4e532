// sgf-mc check CAMPAIGN.yaml: validate and print the expanded plan without running anything.
// Reads the campaign, its material file and (when it exists) the store; writes nothing.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "Campaign.h"
#include "CampaignPlan.h"
#include "CampaignStoreCheck.h"
#include "Verbs.h"

namespace sgf::cli {

Action addCheckVerb(CLI::App& app) {
  struct Options {
    std::string file, output;
    bool json = false;
  };
  auto* check =
      app.add_subcommand("check", "Validate a campaign file and print its plan; runs nothing, writes nothing");
  auto o = std::make_shared<Options>();
  check->add_option("campaign", o->file, "campaign file (YAML, schema 1; README.md lists every key)")->required();
  check->add_option("--output", o->output, "store path overriding campaign.output (relative to the working directory)");
  check->add_flag("--json", o->json, "print the plan, the resolved spec (SI units) and the cost as JSON");
  return [o] {
    const CampaignSpec spec = loadCampaign(o->file, LoadOptions{o->output});
    const StoreState store = inspectStore(spec);
    const CampaignPlan plan = planCampaign(spec);
    std::cout << (o->json ? planJson(spec, plan, store) : planText(spec, plan, store));
    return 0;
  };
}

}  // namespace sgf::cli
