#pragma once
// The campaign option sample.target_standard_error (analysis/README.md §9): stop adding realizations to a COV level
// once the relative standard error of its mean N_U is small enough at every CSA. The paper settled on
// 30 realizations (50 at COV = 0.1) by eye; this makes the choice a number.
//
// Deterministic by construction: the rule looks at realizations in index order only. A level stops at
// n* = the smallest n ≥ minimum such that realizations 0 … n−1 have all finished and, at every CSA, the
// liquefied ones among them (k ≥ 2) give sd/(√k·mean) ≤ target. The farm runs no realization ≥ n* that
// it has not started yet, and the analysis keeps only realizations < n*, so the result does not depend on
// the rank count or on which tasks happened to finish first. Censored tests are left out of the mean
// (as everywhere), but a level whose CSA has fewer than two liquefied tests never stops early.
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace sgf {

inline constexpr std::size_t kNoStop = std::numeric_limits<std::size_t>::max();

/// `nu[r]`: realization r's N_U per CSA (NaN: censored or failed), or nullopt while r has not finished
/// (a failed realization is an empty vector: finished, nothing liquefied). Returns n*, or kNoStop.
std::size_t realizationsNeeded(const std::vector<std::optional<std::vector<double>>>& nu, double target,
                               std::size_t minimum);

}  // namespace sgf
