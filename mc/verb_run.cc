// sgf-mc CAMPAIGN.yaml: run or resume a campaign. Placeholder until the farm lands (issue 7).
#include <CLI/CLI.hpp>
#include <iostream>

#include "Campaign.h"
#include "Verbs.h"

namespace sgf::cli {

Action addRunVerb(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  app.add_option("campaign", *file, "campaign file to run or resume");
  return [file] {
    if (file->empty()) {
      std::cerr << "sgf-mc: no campaign file given (see sgf-mc --help)\n";
      return 2;
    }
    loadCampaign(*file);
    return 0;
  };
}

}  // namespace sgf::cli
