// sgf-mc check CAMPAIGN.yaml: validate and print the expanded plan without running anything.
#include <CLI/CLI.hpp>

#include "Campaign.h"
#include "Verbs.h"

namespace sgf::cli {

Action addCheckVerb(CLI::App& app) {
  auto* check = app.add_subcommand("check", "Validate a campaign file and print its plan; runs nothing");
  auto file = std::make_shared<std::string>();
  check->add_option("campaign", *file, "campaign file")->required();
  return [file] {
    loadCampaign(*file);
    return 0;
  };
}

}  // namespace sgf::cli
