#pragma once
// A test's outcome and its N_U (core/README.md §5): which criterion gives N_U, and whether it was met,
// decided here once for the whole program. Under strain control the campaign chooses between (a)
// δ ≤ δ_f and (b) p ≤ ratio·p0; under stress control δ stays near 1 until collapse, so N_U is (a′),
// the double-amplitude strain, whatever the campaign chose. The store's outcome codes, the farm's
// stopping rule, the campaign analysis, Morris, the calibration and the convergence study all read it
// here, so a stress-controlled test means the same N_U to every one of them.
#include <cmath>
#include <cstdint>
#include <vector>

namespace sgf {

struct TestRecord;
struct RealizationResult;

enum class NuCriterion { Degradation, PressureRatio };  // the campaign's choice under strain control

/// The criterion a test's N_U was read from: (a), (b) or (a′).
enum class LiquefactionCriterion { Degradation, PressureRatio, DoubleAmplitudeStrain };

/// The values are the store's /tests/outcome codes: old stores keep meaning what they said.
enum class TestOutcome : std::int8_t { Pending = 0, Liquefied = 1, Censored = 2, Failed = 3 };
const char* toString(TestOutcome o);

struct TestNu {
  TestOutcome outcome = TestOutcome::Pending;
  LiquefactionCriterion criterion = LiquefactionCriterion::Degradation;
  double cycles = NAN;  // N_U when liquefied; the cycles run (a lower bound) when censored; NaN when failed
  bool liquefied() const { return outcome == TestOutcome::Liquefied; }
};

/// Liquefied when the criterion that gives N_U is met, censored when not, failed when the test
/// carries a failure (its partial result then gives no N_U).
TestNu testNu(const TestRecord& test, NuCriterion criterion);

/// Per test of a realization, N_U when liquefied, else NaN: what the stopping rule averages.
std::vector<double> liquefiedNu(const RealizationResult& r, NuCriterion criterion);

}  // namespace sgf
