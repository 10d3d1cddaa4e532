#pragma once
// The short table a campaign run ends with: per (COV level, CSA) the tests liquefied, censored and
// failed, N_U of the liquefied ones (mean, min, max), CSR and the fitted θ. Censored tests are counted,
// never averaged in as if they had liquefied. The full analysis stage (`sgf-mc analyze`) builds on it.
#include <string>

namespace sgf {

class StoreReader;

std::string campaignSummary(const StoreReader& store);

}  // namespace sgf
