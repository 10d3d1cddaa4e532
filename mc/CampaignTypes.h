#pragma once
// What each campaign type does once read: the points of its task list, how it runs, how many of its
// tasks run at once, and what `analyze` makes of its store. One row per type in mc/CampaignTypes.cc,
// in CampaignType order; the type's name, section, reader and counts are its row in io/Campaign.cc
// (campaignTypes()), one level down, because the campaign file is read without the farm or the
// analysis. A new type is those two rows and the functions they name.
#include <cstddef>
#include <string>
#include <vector>

#include "Campaign.h"
#include "Farm.h"
#include "Store.h"
#include "Task.h"

namespace sgf {

struct AnalyzeRequest {
  std::string store;         // the campaign's store
  std::string dir;           // the report's folder
  bool quiet = false;        // print only where the report went
  bool idriss = false;       // sweep: also fit the Idriss exponent per test
  bool noStore = false;      // sweep: leave the store untouched (no /analysis group, no side file)
};

struct CampaignTypeActions {
  CampaignType type;
  // The parameter point of each group of seeds, in task order (nullptr: a sweep, whose tasks are the
  // COV levels' realizations). A calibration's points are empty: its optimiser names them as it goes.
  std::vector<std::vector<double>> (*points)(const CampaignSpec& spec);
  // Tasks that run at once, which is what a rank layout can use (check --layout).
  std::size_t (*concurrentTasks)(const CampaignSpec& spec);
  // Collective over MPI_COMM_WORLD: runs it, rank 0 ends with its summary when `summary`; the exit code.
  int (*run)(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options, bool summary);
  // `analyze` on a store checked undamaged: writes the report into request.dir; the exit code.
  int (*analyze)(const AnalyzeRequest& request);
};

const CampaignTypeActions& campaignTypeActions(CampaignType type);

/// The campaign a store was written by, parsed from its stored text (relative paths beside the store).
CampaignSpec storedCampaign(const StoreReader& store, const std::string& storePath);

}  // namespace sgf
