#pragma once
// A Morris campaign (analysis/README.md §7, campaign.type: morris) between its spec and its store: the design
// its plan runs, and the elementary-effects analysis of its results.
//
// The plan: task = point·seeds + seed. Every point is tested on the same `seeds` samples (the same
// PSD, sizes and cloud: realization = seed of the campaign's one COV level), so the two points of an
// elementary effect differ only in the parameter that moved (common random numbers). Each point
// consolidates its own copy of the cloud with its own contact law to the same σ0 and e0: e0 is met
// by both (the friction-reduction path ends wherever each law needs it), so what differs between the
// two points is the law and the fabric it builds, which is what the effect should measure.
//
// Outputs per CSA: N_U, log10 N_U and CSR, each the mean over the point's seeds (log10 N_U the mean
// of the logs). A point whose test is censored or failed on any seed has no N_U output at that CSA:
// its elementary effects are lost and counted (MorrisEffects::lost), never filled in.
#include <string>
#include <vector>

#include "Campaign.h"
#include "MorrisAnalysis.h"
#include "MorrisDesign.h"
#include "ResultTable.h"

namespace sgf {

class StoreReader;

/// The design of campaign.type morris (seeded by the campaign seed).
MorrisDesign morrisDesignOf(const CampaignSpec& spec);

struct MorrisOutput {
  std::string name;                 // "N_U at 0.2 %", "log10 N_U at 0.2 %", "CSR at 0.2 %"
  std::string key;                  // "nu_csa0.2", "log10_nu_csa0.2", "csr_csa0.2"
  std::vector<double> values;       // per design point; NaN: missing
};

struct MorrisCampaignAnalysis {
  std::vector<std::string> parameters;
  std::vector<MorrisOutput> outputs;
  std::vector<std::vector<MorrisEffects>> effects;  // [output][parameter]
  std::vector<std::vector<int>> ranking;            // [output]: parameters by μ* decreasing
  int points = 0, pointsComplete = 0;               // points with every seed done
  int testsCensored = 0, testsFailed = 0;
};

/// Throws Error(BadInput) when the store is not a Morris campaign's.
MorrisCampaignAnalysis analyzeMorrisCampaign(const StoreReader& store, const CampaignSpec& spec);

/// morris_effects: one row per (output, parameter): μ, μ*, σ, the μ* interval, effects used and lost, rank.
ResultTable morrisTable(const MorrisCampaignAnalysis& a);
std::string morrisReportText(const MorrisCampaignAnalysis& a);
/// report.md, morris_effects.csv and one μ*–σ plot per output in DIR.
std::vector<std::string> writeMorrisReport(const MorrisCampaignAnalysis& a, const std::string& dir);

}  // namespace sgf
