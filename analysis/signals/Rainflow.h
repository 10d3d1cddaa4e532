#pragma once
// Rainflow cycle counting per ASTM E1049-85 §5.4.4 (the three-point method; analysis/seismic/README.md):
//   1. read the next peak or valley (reversal); the first and last points of the series count as reversals;
//   2. with X the most recent range and Y the one before it (three most recent kept reversals):
//   3. if X < Y read on; otherwise
//   4. if Y does not contain the starting point S, count Y as one full cycle and discard both its points,
//   5. if it does, count Y as one half cycle, discard its first point and move S to its second; go to 2;
//   6. at the end every range left (the residue) counts as a half cycle.
// Step 5 yields half cycles *during* the series, so the online counter reports both full and half
// cycles as they become countable. Online (RainflowCounter::push over all samples, then residue())
// equals offline (rainflow()) bit for bit, cycle for cycle and in the same order, on any series:
// the pending last point only moves away from the previous reversal, so a range that closes
// against it would close against its final value too.
#include <cstddef>
#include <span>
#include <vector>

namespace sgf {

/// One counted rainflow range. Units are those of the series (e.g. N·m for a bending moment).
struct RainflowCycle {
  double range = 0;  // |from − to| ≥ 0, the S_i of Miner's rule and of the DEL
  double mean = 0;   // (from + to)/2
  double count = 0;  // 1 for a full cycle, 0.5 for a half cycle
};

/// The peaks and valleys of a series: its first point, every point where the direction of travel
/// reverses (a plateau counts once), its last point. No hysteresis gate: every strict reversal is kept.
/// Empty input gives an empty result; a constant series gives its single value.
/// Throws sgf::Error(Numerical) on a non-finite sample.
std::vector<double> extractReversals(std::span<const double> series);

/// Offline ASTM E1049-85 rainflow count of a series (reversals are extracted first). Cycles come in
/// the order they are counted: steps 4–5 as the series runs, then the residue from oldest to newest.
/// Throws sgf::Error(Numerical) on a non-finite sample.
std::vector<RainflowCycle> rainflow(std::span<const double> series);

/// Sums the counts of cycles with equal range (exact comparison), sorted by increasing range; the
/// mean of each merged entry is the count-weighted mean. For tables such as the ASTM example.
std::vector<RainflowCycle> aggregateByRange(std::span<const RainflowCycle> cycles);

/// Online ASTM E1049-85 rainflow counter: push one sample at a time (e.g. one p-y spring's reaction
/// per time step); each push returns the cycles that became countable with it (full cycles, count 1,
/// and step-5 half cycles, count 0.5). At the end of the record, residue() gives the half cycles still
/// open. Cheap per sample: no allocation once the stack has grown to its working size.
class RainflowCounter {
public:
  /// Adds a sample. The returned view holds the cycles closed by this sample (usually none) and
  /// stays valid until the next push() or reset(). Throws sgf::Error(Numerical) on a non-finite sample.
  std::span<const RainflowCycle> push(double sample);

  /// The half cycles (count 0.5) of the ranges still open, oldest first, as if the series ended now
  /// (the latest point taken as the last reversal). Does not change the counter; pushing may go on.
  std::vector<RainflowCycle> residue() const;

  /// Sum of the counts reported by push() so far (full + step-5 half cycles; residue excluded).
  double countedCycles() const { return counted_; }
  std::size_t samples() const { return samples_; }
  void reset();

private:
  std::vector<double> stack_;  // kept reversals, stack_[0] is the starting point S
  double pending_ = 0;         // the latest extreme, a reversal-to-be (the series' last point so far)
  int direction_ = 0;          // +1 rising, −1 falling, 0 before the first change of value
  bool hasPending_ = false;
  std::vector<RainflowCycle> closed_;
  double counted_ = 0;
  std::size_t samples_ = 0;
};

}  // namespace sgf
