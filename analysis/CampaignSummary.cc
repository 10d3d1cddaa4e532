#include "CampaignSummary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <vector>

#include "DegradationFit.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {

namespace {
struct Cell {
  int liquefied = 0, censored = 0, failed = 0;
  std::vector<double> nu, csr, theta;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}
}  // namespace

std::string campaignSummary(const StoreReader& store) {
  const std::vector<RealizationResult> results = store.realizations();
  const std::vector<TaskStatus> status = store.statuses();
  const NuCriterion criterion = nuCriterionNamed(store.info().nuCriterion);
  std::map<std::pair<double, double>, Cell> cells;  // (COV, CSA)
  int failedTasks = 0;
  for (std::size_t t = 0; t < results.size(); ++t) {
    const RealizationResult& r = results[t];
    if (status[t] != TaskStatus::Done) {
      if (status[t] == TaskStatus::Failed) ++failedTasks;
      continue;
    }
    for (const TestRecord& test : r.tests) {
      Cell& c = cells[{r.cov, test.amplitude}];
      const CyclicTestResult& x = test.result;
      const TestNu n = testNu(test, criterion);
      if (n.outcome == TestOutcome::Failed) {
        ++c.failed;
        continue;
      }
      c.csr.push_back(x.csr);
      if (!n.liquefied()) {
        ++c.censored;
        continue;
      }
      ++c.liquefied;
      c.nu.push_back(n.cycles);
      const ThetaFit fit = fitTheta(x.delta, n.cycles);
      if (fit.identifiable) c.theta.push_back(fit.theta);
    }
  }
  std::ostringstream os;
  const auto pending = std::count(status.begin(), status.end(), TaskStatus::Pending);
  if (pending > 0) os << "  (" << pending << " of " << status.size() << " tasks still pending: a partial table)\n";
  char line[256];
  os << "  COV     CSA [%]  liquefied  censored  failed   N_U mean   N_U min–max     CSR mean   θ mean\n";
  for (const auto& [key, c] : cells) {
    const auto [lo, hi] = c.nu.empty() ? std::pair<double, double>{NAN, NAN}
                                       : std::pair<double, double>{*std::min_element(c.nu.begin(), c.nu.end()),
                                                                   *std::max_element(c.nu.begin(), c.nu.end())};
    std::snprintf(line, sizeof line, "  %-6.3g  %-7.3g  %-9d  %-8d  %-6d   %-9.3g  %6.3g–%-7.3g   %-9.3g  %.3g\n",
                  key.first, 100 * key.second, c.liquefied, c.censored, c.failed, mean(c.nu), lo, hi, mean(c.csr),
                  mean(c.theta));
    os << line;
  }
  if (failedTasks) os << "  " << failedTasks << " realization(s) failed before testing: `sgf-mc status` lists why\n";
  os << "  (N_U: cycles to " << (criterion == NuCriterion::PressureRatio ? "p ≤ ratio·p0" : "δ ≤ δ_f, interpolated")
     << ", over the liquefied tests only; censored tests reached the\n"
        "   cycle cap or stopped after the other criterion; θ over the tests whose fit is identifiable)\n";
  return os.str();
}

}  // namespace sgf
