#pragma once
// Histograms of Monte Carlo samples (analysis/README.md §5: histograms of N_U and θ per COV level and CSA),
// counted with gsl_histogram.
//
// Bin rule (BinRule::Auto): Freedman–Diaconis, width h = 2·IQR·n^(−1/3) and ⌈(max − min)/h⌉ bins,
// robust to the long right tail N_U has; it falls back to Sturges, ⌈log2 n⌉ + 1 bins, when n < 30
// (FD's IQR is too noisy there and gives two or three bins) or when IQR = 0 (many equal values).
// The bins are equal-width and span [min, max] of the sample, the last one closed so the maximum is
// counted; the count is capped at 200 bins (an outlier cannot explode the FD count). A sample of equal
// values gets one bin of width 1 centred on the value. An explicit bin count and/or range can be
// given instead; values outside an explicit range are counted in `outside`, not in any bin.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sgf {

enum class BinRule { Auto, FreedmanDiaconis, Sturges, Explicit };

struct HistogramOptions {
  BinRule rule = BinRule::Auto;
  int bins = 0;                  // the bin count for BinRule::Explicit (≥ 1)
  std::optional<double> lo, hi;  // range; default the sample's [min, max]
  int maxBins = 200;
};

struct Histogram {
  std::vector<double> edges;    // bins + 1 increasing edges (unit of the data)
  std::vector<double> counts;   // values per bin: [edge_k, edge_k+1), the last bin closed
  std::vector<double> density;  // counts / (n_inside · width): integrates to 1 over the bins
  std::size_t n = 0;            // sample size
  std::size_t outside = 0;      // values outside an explicit range
  BinRule rule = BinRule::Auto; // the rule actually used (Auto resolves to FD or Sturges)
  std::size_t bins() const { return counts.size(); }
  std::vector<double> centers() const;
  double width(std::size_t k) const { return edges[k + 1] - edges[k]; }
};

/// An empty sample, non-finite values, an explicit rule without bins ≥ 1 or a range with hi ≤ lo
/// are BadInput.
Histogram histogram(const std::vector<double>& x, const HistogramOptions& options = {});

/// "Freedman-Diaconis", "Sturges", "explicit" (Auto never comes out of histogram()).
std::string binRuleName(BinRule rule);

}  // namespace sgf
