// Known answers for the Nelder–Mead calibration (analysis/README.md §8): recovery of the parameters of a cheap
// synthetic N_U model, bounds, the objective's terms by hand, failures and censoring kept finite, and
// resume by replay: an interrupted run followed by a resumed one gives exactly the uninterrupted history.
#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "Error.h"
#include "GaussNewtonCalibration.h"
#include "SimplexCalibration.h"

namespace sgf {
namespace {

// Synthetic cycles to liquefaction at strain amplitude csa [%]:
//   ln N_U = ln C + a·ln(k/k0) − b·(μ/μ0)·ln(csa/c0),
// k sets the level and μ the slope of the curve; with csa = 0.05, 0.1, 0.2 % (the LEAP amplitudes) the
// slope and the level are separate (Σ ln(csa/c0) = 0), so (k, μ) is identifiable from three targets.
constexpr double kC = 14, kK0 = 2e7, kA = 1.5, kB = 2.0, kMu0 = 20, kC0 = 0.1;
const double kCsa[3] = {0.2, 0.1, 0.05};

double cycles(double k, double mu, double csa) {
  return kC * std::pow(k / kK0, kA) * std::pow(csa / kC0, -kB * mu / kMu0);
}

std::vector<CalibrationTarget> targetsFor(double k, double mu) {
  std::vector<CalibrationTarget> t;
  for (double csa : kCsa) t.push_back({"csa " + std::to_string(csa), cycles(k, mu, csa)});
  return t;
}

std::vector<CalibrationParameter> parameters(double k0 = 1.3e7, double mu0 = 30) {
  return {{"k", 1e7, 5e7, k0, true}, {"mu_deg", 10, 35, mu0}};
}

// The model as a batch evaluator, with a log of every point it was asked for.
struct Model {
  std::vector<std::vector<double>> asked;
  std::vector<std::size_t> batchSizes;
  double failAbove = INFINITY;  // μ beyond which the "test" fails
  double cap = INFINITY;        // cycle cap: longer tests are censored
  std::vector<PointResult> operator()(const std::vector<std::vector<double>>& points) {
    batchSizes.push_back(points.size());
    std::vector<PointResult> out;
    for (const auto& x : points) {
      asked.push_back(x);
      PointResult r;
      for (double csa : kCsa) {
        TargetResult t;
        const double n = cycles(x[0], x[1], csa);
        if (x[1] > failAbove) {
          t.outcome = TestOutcome::Failed;
          t.cycles = std::numeric_limits<double>::quiet_NaN();
        } else if (n > cap) {
          t.outcome = TestOutcome::Censored;
          t.cycles = cap;
        } else {
          t.outcome = TestOutcome::Liquefied;
          t.cycles = n;
        }
        r.targets.push_back(t);
      }
      out.push_back(r);
    }
    return out;
  }
};

SimplexCalibration::Evaluator evaluator(Model& m) {
  return [&m](const std::vector<std::vector<double>>& p) { return m(p); };
}

void expectInside(const CalibrationResult& r) {
  for (const CalibrationEvaluation& e : r.history) {
    EXPECT_GE(e.parameters[0], 1e7);
    EXPECT_LE(e.parameters[0], 5e7);
    EXPECT_GE(e.parameters[1], 10);
    EXPECT_LE(e.parameters[1], 35);
    EXPECT_TRUE(std::isfinite(e.objective));
  }
}

TEST(SimplexCalibration, RecoversKnownParameters) {
  const double kTrue = 2.7e7, muTrue = 17;
  SimplexSettings s;
  s.maxEvaluations = 400;
  s.sizeTolerance = 1e-8;
  const SimplexCalibration cal(parameters(), targetsFor(kTrue, muTrue), s);
  Model model;
  EvaluationCache cache;
  const CalibrationResult r = cal.run(evaluator(model), cache);
  EXPECT_EQ(r.status, CalibrationStatus::Converged);
  EXPECT_NEAR(r.bestParameters[0], kTrue, 1e-3 * kTrue);
  EXPECT_NEAR(r.bestParameters[1], muTrue, 1e-3 * muTrue);
  EXPECT_LT(r.bestObjective, 1e-10);
  EXPECT_LE(static_cast<int>(r.history.size()), 400);
  expectInside(r);
  // The initial simplex came as one batch of n + 1 = 3 points, then one point per call.
  ASSERT_GE(model.batchSizes.size(), 2u);
  EXPECT_EQ(model.batchSizes[0], 3u);
  for (std::size_t b = 1; b < model.batchSizes.size(); ++b) EXPECT_EQ(model.batchSizes[b], 1u);
  EXPECT_EQ(r.evaluatorPoints, static_cast<int>(model.asked.size()));
  EXPECT_EQ(cache.size(), model.asked.size());
  // History bookkeeping: indices in order, the best is the minimum.
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    EXPECT_EQ(r.history[i].index, static_cast<int>(i));
    EXPECT_LE(r.history[i].firstIndex, r.history[i].index);
    EXPECT_GE(r.history[i].objective, r.bestObjective);
  }
  std::printf("recovery: %zu evaluations, %d iterations, k %.6g, mu %.6g, F %.3g\n", r.history.size(), r.iterations,
              r.bestParameters[0], r.bestParameters[1], r.bestObjective);
}

TEST(SimplexCalibration, StaysInsideBounds) {
  // The targets need k = 8e7, beyond hi = 5e7: the best lies on the bound, μ still fits the slope.
  SimplexSettings s;
  s.maxEvaluations = 200;
  s.sizeTolerance = 1e-8;
  const SimplexCalibration cal(parameters(), targetsFor(8e7, 17), s);
  Model model;
  EvaluationCache cache;
  const CalibrationResult r = cal.run(evaluator(model), cache);
  expectInside(r);
  EXPECT_GT(r.bestParameters[0], 0.999 * 5e7);
  EXPECT_NEAR(r.bestParameters[1], 17, 1e-3 * 17);
  // Residual level error: a·ln(8/5) at each of the three targets.
  EXPECT_NEAR(r.bestObjective, 3 * std::pow(kA * std::log(8.0 / 5.0), 2), 1e-4);
  // The transform: far out in u stays on the bounds, and inverts inside.
  const std::vector<double> lo = cal.toPhysical({-1e3, -1e3}), hi = cal.toPhysical({1e3, 1e3});
  EXPECT_EQ(lo, (std::vector<double>{1e7, 10}));
  EXPECT_EQ(hi, (std::vector<double>{5e7, 35}));
  const std::vector<double> back = cal.toPhysical(cal.toTransformed({2.2e7, 31}));
  EXPECT_NEAR(back[0], 2.2e7, 1e-6);
  EXPECT_NEAR(back[1], 31, 1e-12);
}

TEST(SimplexCalibration, ObjectiveByHand) {
  std::vector<CalibrationTarget> t{{"a", 10, 1}, {"b", 100, 2}, {"c", 50, 0.5, 0.3, 4}};
  SimplexSettings s;
  s.failurePenalty = 100;
  const SimplexCalibration asCap({{"x", 0, 1, 0.5}}, t, s);
  s.censored = CensoredPolicy::Penalty;
  const SimplexCalibration penalised({{"x", 0, 1, 0.5}}, t, s);
  const double e = std::exp(1.0);
  // a: N = 10e → (ln e)² = 1; b: N = 100/e² → 2·(−2)² = 8; c: censored at 50e³ → 0.5·3² = 4.5 as the cap,
  // and CSR 0.33 against 0.3 → 4·0.1² = 0.04.
  PointResult r{{{TestOutcome::Liquefied, 10 * e, 0}, {TestOutcome::Liquefied, 100 / (e * e), 0},
                 {TestOutcome::Censored, 50 * e * e * e, 0.33}}};
  std::vector<double> terms;
  EXPECT_NEAR(asCap.objective(r, &terms), 1 + 8 + 4.54, 1e-12);
  EXPECT_NEAR(terms[0], 1, 1e-12);
  EXPECT_NEAR(terms[1], 8, 1e-12);
  EXPECT_NEAR(terms[2], 4.54, 1e-12);
  EXPECT_NEAR(penalised.objective(r), 1 + 8 + 0.5 * 100 + 0.04, 1e-12);
  // A failed test costs its weights × the penalty (its CSR unknown too); NaN cycles count as failed.
  r.targets[0] = {TestOutcome::Failed, 0, 0};
  r.targets[2] = {TestOutcome::Failed, 0, 0};
  EXPECT_NEAR(asCap.objective(r), 100 + 8 + (0.5 + 4) * 100, 1e-12);
  r.targets[0] = {TestOutcome::Liquefied, std::numeric_limits<double>::quiet_NaN(), 0};
  EXPECT_NEAR(asCap.objective(r), 100 + 8 + 450, 1e-12);
}

TEST(SimplexCalibration, FailuresAndCensoringStayFinite) {
  // μ > 26° "fails" every test and N_U > 80 is censored at 80: the initial simplex (μ = 25 and 30) touches
  // the failures, and overshooting the 0.05 % target (N_U = 6.8, 22 and 71 at k = 2.7e7, μ = 17) is censored;
  // the optimum is still found.
  SimplexSettings s;
  s.maxEvaluations = 400;
  s.sizeTolerance = 1e-8;
  const SimplexCalibration cal(parameters(1.3e7, 25), targetsFor(2.7e7, 17), s);
  Model model;
  model.failAbove = 26;
  model.cap = 80;
  EvaluationCache cache;
  const CalibrationResult r = cal.run(evaluator(model), cache);
  expectInside(r);
  int failed = 0, censored = 0;
  for (const CalibrationEvaluation& e : r.history) {
    failed += e.result.targets[0].outcome == TestOutcome::Failed;
    censored += e.result.targets[2].outcome == TestOutcome::Censored;
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(censored, 0);
  EXPECT_NEAR(r.bestParameters[0], 2.7e7, 1e-3 * 2.7e7);
  EXPECT_NEAR(r.bestParameters[1], 17, 1e-3 * 17);
  std::printf("with failures: %zu evaluations (%d failed, %d censored)\n", r.history.size(), failed, censored);
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool sameEvaluation(const CalibrationEvaluation& a, const CalibrationEvaluation& b) {
  if (a.index != b.index || a.firstIndex != b.firstIndex || !sameBits(a.parameters, b.parameters) ||
      !sameBits(a.transformed, b.transformed) || !sameBits(a.terms, b.terms) ||
      std::memcmp(&a.objective, &b.objective, sizeof(double)) != 0 || a.result.targets.size() != b.result.targets.size())
    return false;
  for (std::size_t j = 0; j < a.result.targets.size(); ++j) {
    const TargetResult &x = a.result.targets[j], &y = b.result.targets[j];
    if (x.outcome != y.outcome || std::memcmp(&x.cycles, &y.cycles, sizeof(double)) != 0 ||
        std::memcmp(&x.csr, &y.csr, sizeof(double)) != 0)
      return false;
  }
  return true;
}

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> k(v.size());
  std::memcpy(k.data(), v.data(), v.size() * sizeof(double));
  return k;
}

TEST(SimplexCalibration, ResumeByReplayIsBitIdentical) {
  const int total = 60;
  SimplexSettings s;
  s.sizeTolerance = 1e-12;  // never converges within the budget: the budget ends both runs
  s.maxEvaluations = total;
  Model whole;
  EvaluationCache wholeCache;
  const CalibrationResult uninterrupted =
      SimplexCalibration(parameters(), targetsFor(2.7e7, 17), s).run(evaluator(whole), wholeCache);
  ASSERT_EQ(uninterrupted.history.size(), static_cast<std::size_t>(total));
  EXPECT_EQ(uninterrupted.status, CalibrationStatus::BudgetExhausted);

  // Interrupt after B1 evaluations (at the initial simplex, mid-iteration, anywhere), then resume with a fresh
  // optimiser whose cache holds only the first run's history, as the store would give it back.
  for (int b1 : {3, 4, 5, 9, 23, 37, 59}) {
    s.maxEvaluations = b1;
    Model first;
    EvaluationCache firstCache;
    const CalibrationResult part =
        SimplexCalibration(parameters(), targetsFor(2.7e7, 17), s).run(evaluator(first), firstCache);
    ASSERT_EQ(part.history.size(), static_cast<std::size_t>(b1));
    EXPECT_EQ(part.status, CalibrationStatus::BudgetExhausted);
    for (int i = 0; i < b1; ++i) EXPECT_TRUE(sameEvaluation(part.history[i], uninterrupted.history[i])) << b1 << " " << i;

    EvaluationCache restored;
    restored.insert(part.history);
    std::set<std::vector<std::uint64_t>> known;
    for (const auto& e : part.history) known.insert(bits(e.parameters));
    s.maxEvaluations = total;
    Model second;
    const CalibrationResult resumed =
        SimplexCalibration(parameters(), targetsFor(2.7e7, 17), s).run(evaluator(second), restored);
    ASSERT_EQ(resumed.history.size(), uninterrupted.history.size());
    for (int i = 0; i < total; ++i)
      EXPECT_TRUE(sameEvaluation(resumed.history[i], uninterrupted.history[i])) << b1 << " " << i;
    EXPECT_EQ(resumed.best, uninterrupted.best);
    // The evaluator saw only points the first run had not evaluated, each once.
    std::set<std::vector<std::uint64_t>> all, asked;
    for (const auto& e : uninterrupted.history) all.insert(bits(e.parameters));
    for (const auto& x : second.asked) {
      EXPECT_EQ(known.count(bits(x)), 0u);
      EXPECT_TRUE(asked.insert(bits(x)).second);
    }
    EXPECT_EQ(asked.size(), all.size() - known.size());
    EXPECT_EQ(resumed.evaluatorPoints, static_cast<int>(second.asked.size()));
  }
}

TEST(SimplexCalibration, EvaluatorErrorsLeaveThroughRun) {
  SimplexSettings s;
  s.maxEvaluations = 50;
  const SimplexCalibration cal(parameters(), targetsFor(2.7e7, 17), s);
  int calls = 0;
  auto failing = [&](const std::vector<std::vector<double>>& p) -> std::vector<PointResult> {
    if (++calls == 4) throw Error(ErrorKind::Runtime, "farm lost");
    Model m;
    return m(p);
  };
  gsl_error_handler_t* mine = [](const char*, const char*, int, int) {};
  gsl_error_handler_t* before = gsl_set_error_handler(mine);
  EvaluationCache cache;
  EXPECT_THROW(cal.run(failing, cache), Error);
  EXPECT_EQ(gsl_set_error_handler(before), mine);  // GSL's handler restored after the unwinding
  // A wrong number of results is the caller's bug, reported as such.
  auto shortchanged = [](const std::vector<std::vector<double>>&) { return std::vector<PointResult>{}; };
  EXPECT_THROW(cal.run(shortchanged, cache), Error);
}

TEST(SimplexCalibration, RejectsBadSettings) {
  SimplexSettings s;
  s.maxEvaluations = 2;  // cannot hold the initial simplex of 3
  EXPECT_THROW(SimplexCalibration(parameters(), targetsFor(2e7, 20), s), Error);
  EXPECT_THROW(SimplexCalibration(parameters(5e7, 20), targetsFor(2e7, 20)), Error);  // start on the bound
  EXPECT_THROW(SimplexCalibration(parameters(), {{"zero", 0}}), Error);
  EXPECT_THROW(SimplexCalibration({{"k", 0, 1, 0.5, true}}, targetsFor(2e7, 20)), Error);
}

TEST(EvaluationCache, KeysAreBitwise) {
  EvaluationCache c;
  c.insert({0.1 + 0.2}, PointResult{{{TestOutcome::Liquefied, 7, 0}}});
  EXPECT_EQ(c.find({0.3}), nullptr);  // 0.1 + 0.2 is not the double 0.3
  ASSERT_NE(c.find({0.1 + 0.2}), nullptr);
  EXPECT_EQ(c.find({0.1 + 0.2})->targets[0].cycles, 7);
  c.insert({0.1 + 0.2}, PointResult{{{TestOutcome::Liquefied, 9, 0}}});  // an existing entry is kept
  EXPECT_EQ(c.find({0.1 + 0.2})->targets[0].cycles, 7);
  EXPECT_EQ(c.size(), 1u);
}

// The Gauss–Newton method on the same synthetic model: it recovers the parameters in far fewer
// evaluations than Nelder–Mead needs, with the CSR residuals in the objective too.
TEST(GaussNewtonCalibration, RecoversKnownParametersInFewEvaluations) {
  const double kTrue = 2.7e7, muTrue = 17;
  GaussNewtonSettings g;
  g.maxEvaluations = 40;
  g.minRadius = 1e-4;
  const GaussNewtonCalibration gn(parameters(), targetsFor(kTrue, muTrue), g);
  Model model;
  EvaluationCache cache;
  const CalibrationResult r = gn.run(evaluator(model), cache);
  EXPECT_NEAR(r.bestParameters[0], kTrue, 1e-3 * kTrue);
  EXPECT_NEAR(r.bestParameters[1], muTrue, 1e-3 * muTrue);
  EXPECT_LT(r.bestObjective, 1e-8);
  expectInside(r);
  // The first model is one batch of n + 1 points.
  ASSERT_FALSE(model.batchSizes.empty());
  EXPECT_EQ(model.batchSizes[0], 3u);
  // Nelder–Mead to the same objective needs several times the evaluations.
  SimplexSettings s;
  s.maxEvaluations = 400;
  s.sizeTolerance = 1e-8;
  Model nmModel;
  EvaluationCache nmCache;
  const CalibrationResult nm = SimplexCalibration(parameters(), targetsFor(kTrue, muTrue), s).run(evaluator(nmModel), nmCache);
  int nmToSame = -1;
  for (const CalibrationEvaluation& e : nm.history)
    if (e.objective <= std::max(r.bestObjective, 1e-8)) { nmToSame = e.index + 1; break; }
  const int gnToBest = r.best + 1;
  std::printf("to F <= %.2g: Gauss-Newton %d evaluations, Nelder-Mead %d\n", r.bestObjective, gnToBest, nmToSame);
  EXPECT_TRUE(nmToSame < 0 || gnToBest * 3 <= nmToSame);
  EXPECT_LE(gnToBest, 20);
}

TEST(GaussNewtonCalibration, ResidualsSquareToTheObjective) {
  std::vector<CalibrationTarget> t = targetsFor(2.7e7, 17);
  t[0].csr = 0.85;
  t[0].csrWeight = 4;
  t[2].weight = 0;
  t[2].csr = 0.48;
  t[2].csrWeight = 2;
  const GaussNewtonCalibration gn(parameters(), t);
  Model model;
  model.cap = 30;
  PointResult p = model({{2e7, 25}}).front();
  p.targets[0].csr = 0.7;
  p.targets[1].csr = 0.6;
  p.targets[2].csr = 0.5;
  const std::vector<double> r = gn.residuals(p);
  ASSERT_EQ(r.size(), 4u);  // log + CSR, log, CSR
  double sum = 0;
  for (double x : r) sum += x * x;
  EXPECT_NEAR(sum, gn.objective(p), 1e-12 * sum);
  EXPECT_NEAR(r[1], 2 * (0.7 - 0.85) / 0.85, 1e-15);
}

TEST(GaussNewtonCalibration, ResumeByReplayIsBitIdentical) {
  const auto targets = targetsFor(3.3e7, 22);
  GaussNewtonSettings g;
  g.maxEvaluations = 25;
  Model full;
  EvaluationCache fullCache;
  const CalibrationResult whole = GaussNewtonCalibration(parameters(), targets, g).run(evaluator(full), fullCache);
  // Interrupted after 7 evaluations, then resumed with the cache of what was done.
  GaussNewtonSettings first = g;
  first.maxEvaluations = 7;
  Model part;
  EvaluationCache cache;
  GaussNewtonCalibration(parameters(), targets, first).run(evaluator(part), cache);
  Model rest;
  const CalibrationResult resumed = GaussNewtonCalibration(parameters(), targets, g).run(evaluator(rest), cache);
  ASSERT_EQ(resumed.history.size(), whole.history.size());
  for (std::size_t i = 0; i < whole.history.size(); ++i) {
    EXPECT_EQ(std::memcmp(resumed.history[i].parameters.data(), whole.history[i].parameters.data(),
                          whole.history[i].parameters.size() * sizeof(double)),
              0);
    EXPECT_EQ(resumed.history[i].objective, whole.history[i].objective);
  }
  EXPECT_EQ(part.asked.size() + rest.asked.size(), full.asked.size());
}

}  // namespace
}  // namespace sgf
