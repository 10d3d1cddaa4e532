#include "TestOutcome.h"

#include "RealizationResult.h"

namespace sgf {

const char* toString(TestOutcome o) {
  switch (o) {
    case TestOutcome::Pending: return "pending";
    case TestOutcome::Liquefied: return "liquefied";
    case TestOutcome::Censored: return "censored";
    case TestOutcome::Failed: return "failed";
  }
  return "?";
}

TestNu testNu(const TestRecord& test, NuCriterion criterion) {
  const CyclicTestResult& r = test.result;
  TestNu n;
  if (r.control == CyclicControl::Stress)
    n.criterion = LiquefactionCriterion::DoubleAmplitudeStrain;
  else if (criterion == NuCriterion::PressureRatio)
    n.criterion = LiquefactionCriterion::PressureRatio;
  if (!test.failure.empty()) {
    n.outcome = TestOutcome::Failed;
    return n;
  }
  const Criterion& k = n.criterion == LiquefactionCriterion::DoubleAmplitudeStrain ? r.byStrain
                       : n.criterion == LiquefactionCriterion::PressureRatio      ? r.byPressure
                                                                                  : r.byDegradation;
  n.outcome = k.met ? TestOutcome::Liquefied : TestOutcome::Censored;
  n.cycles = k.cycles;
  return n;
}

std::vector<double> liquefiedNu(const RealizationResult& r, NuCriterion criterion) {
  std::vector<double> nu;
  for (const TestRecord& t : r.tests) {
    const TestNu n = testNu(t, criterion);
    nu.push_back(n.liquefied() ? n.cycles : NAN);
  }
  return nu;
}

}  // namespace sgf
