// sgf-mc analyze STORE [--out DIR]: the analysis stage (analysis/README.md). Reads a store (serially; also a
// partial one while a run writes it), prints the paper's tables, writes CSV tables, ensemble.csv, plots
// and report.md into DIR, and the tables into the store's /analysis group (or a side file when the
// store cannot be written). No MPI.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include "BuildInfo.h"
#include "Campaign.h"
#include "CampaignTypes.h"
#include "Error.h"
#include "Log.h"
#include "Store.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

constexpr log::Channel analyzeLog{"sgf-mc analyze"};

struct Options {
  std::string store, out;
  bool idriss = false, noStore = false, quiet = false;
};

std::string defaultOutput(const std::string& store) {
  std::filesystem::path p(store);
  std::string stem = p.filename().string();
  if (stem.size() > 3 && stem.ends_with(".h5")) stem.resize(stem.size() - 3);
  return (p.parent_path() / (stem + "-analysis")).string();
}

int analyze(const Options& o) {
  if (!std::filesystem::exists(o.store)) throw Error(ErrorKind::BadInput, o.store + ": no such store");
  std::string type;
  {
    const StoreReader reader(o.store);
    // Refused before anything is written: a damaged store gives no table at all (a table without its
    // damaged tasks would look complete).
    if (!reader.damage().empty()) badInput(damageLine(o.store, reader.damage()));
    if (!reader.info().checksummed())
      analyzeLog.warn("{}: unverified: schema {} was written before checksums; only the plausibility of its values is "
                      "checked", o.store, reader.info().schemaVersion);
    type = reader.info().campaignType;
  }
  // Stores from before campaign types were recorded are sweeps.
  const CampaignTypeInfo* t = campaignTypeNamed(type.empty() ? "sweep" : type);
  if (!t) badInput(o.store + ": campaign type '" + type + "' is not one this build knows (" + SGF_VERSION + ")");
  const AnalyzeRequest request{o.store, o.out.empty() ? defaultOutput(o.store) : o.out, o.quiet, o.idriss, o.noStore};
  return campaignTypeActions(t->type).analyze(request);
}

// What a failing analyze made in its output folder is removed again: the folders it created (and
// everything in them), else the entries of the folder and of its plots/ that were not there before
// (what analyze writes; nothing deeper is looked at). Files it overwrote stay overwritten.
class OutputGuard {
 public:
  explicit OutputGuard(const std::filesystem::path& dir) : dir_(dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (fs::path p = fs::absolute(dir, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      created_ = p;
      if (p == p.parent_path()) break;
    }
    if (created_.empty()) before_ = entries();
  }
  void failed() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!created_.empty()) {
      fs::remove_all(created_, ec);
      return;
    }
    for (const fs::path& p : entries())
      if (!before_.count(p)) fs::remove_all(p, ec);
  }

 private:
  std::set<std::filesystem::path> entries() const {
    namespace fs = std::filesystem;
    std::set<fs::path> out;
    std::error_code ec;
    for (const fs::path& d : {dir_ / "plots", dir_})
      for (auto it = fs::directory_iterator(d, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
        out.insert(it->path());
    return out;
  }
  std::filesystem::path dir_, created_;
  std::set<std::filesystem::path> before_;
};

int analyzeLeavingNothingOnFailure(const Options& o) {
  const OutputGuard guard(o.out.empty() ? defaultOutput(o.store) : o.out);
  try {
    return analyze(o);
  } catch (...) {
    guard.failed();
    throw;
  }
}

}  // namespace

Action addAnalyzeVerb(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "analyze", "Reduce a campaign's store to the paper's tables, fatigue lines, ensembles, plots and a report");
  auto o = std::make_shared<Options>();
  sub->add_option("store", o->store, "the campaign's HDF5 store")->required();
  sub->add_option("--out", o->out, "folder for report.md, the CSV tables, ensemble.csv and plots/ (default: "
                                   "STORE without .h5, plus -analysis)");
  sub->add_flag("--idriss", o->idriss, "also fit the Idriss exponent t of δ = N^(−t) per test");
  sub->add_flag("--no-store", o->noStore, "leave the store untouched (no /analysis group, no side file)");
  sub->add_flag("--quiet", o->quiet, "print only where the report went, and only warnings and errors on stderr");
  return [o] { return analyzeLeavingNothingOnFailure(*o); };
}

}  // namespace sgf::cli
