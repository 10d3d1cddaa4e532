// Consolidation to σ0 and e0 (core/README.md §4) on small clouds; the Ottawa F65 cases are in test_sample_*.
#include <gtest/gtest.h>

#include "Consolidation.h"
#include "Error.h"
#include "Scenes.h"

namespace sgf {
namespace {

ConsolidationResult consolidated(double sigma0, double e0, Engine* out = nullptr) {
  ContactParams calibrated = test::law(true, 15);
  calibrated.sigma0 = sigma0;
  Engine e = test::cloud(600, 0.3, Mat3::Identity(), calibrated, test::settings(), 11);
  ConsolidationOptions o;
  o.sigma0 = sigma0;
  o.targetVoidRatio = e0;
  const ConsolidationResult r = consolidate(e, calibrated, o);
  if (out) *out = std::move(e);
  return r;
}

TEST(Consolidation, ReachesSigma0AndE0AndEndsWithTheCalibratedLaw) {
  for (const double sigma0 : {1e5, 2e5}) {
    Engine e(PeriodicCell(), EngineSettings{}, ContactParams{});
    const ConsolidationResult r = consolidated(sigma0, 0.62, &e);
    EXPECT_NEAR(r.pressure, sigma0, 0.01 * sigma0);
    EXPECT_NEAR(r.voidRatio, 0.62, 0.002);
    EXPECT_NEAR(e.voidRatio(), r.voidRatio, 1e-12);
    EXPECT_LE(r.unbalanced, 1e-3);
    EXPECT_GT(r.voidRatioInitial, 0.62);
    EXPECT_LT(r.frictionAtTargetDeg, 30.0);
    EXPECT_GE(r.frictionSteps, 1);
    EXPECT_EQ(e.contactParams().frictionDeg, 15.0);
    EXPECT_TRUE(e.contactParams().rolling);
    const Mat3 s = e.stress();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s(a, a), sigma0, 0.03 * sigma0);
  }
}

// consolidation.damping: the same procedure to the same σ0 and e0 under another damping, which changes
// the path (how fast the grains rearrange, so the steps) but not the state reached; the engine's own
// damping (the test's) is back afterwards, also when a stage is interrupted. The stage counts add up.
TEST(Consolidation, ItsOwnDampingChangesOnlyThePathAndTheTestKeepsTheEngines) {
  ContactParams calibrated = test::law(true, 15);
  std::uint64_t steps[2] = {0, 0};
  for (const int light : {0, 1}) {
    Engine e = test::cloud(600, 0.3, Mat3::Identity(), calibrated, test::settings(1e13, 0.2), 11);
    ConsolidationOptions o;
    o.targetVoidRatio = 0.62;
    if (light) o.damping = 0.05;
    const ConsolidationResult r = consolidate(e, calibrated, o);
    EXPECT_EQ(e.settings().damping, 0.2);
    EXPECT_NEAR(r.pressure, o.sigma0, 0.01 * o.sigma0);
    EXPECT_NEAR(r.voidRatio, 0.62, 0.002);
    EXPECT_LE(r.unbalanced, 1e-3);
    EXPECT_GT(r.compressionSteps, 0u);
    EXPECT_GT(r.reductionSteps, 0u);
    EXPECT_GT(r.finalSteps, 0u);
    EXPECT_EQ(r.compressionSteps + r.reductionSteps + r.finalSteps, r.steps);
    steps[light] = r.steps;
  }
  EXPECT_NE(steps[1], steps[0]);
  Engine e = test::cloud(600, 0.3, Mat3::Identity(), calibrated, test::settings(1e13, 0.2), 11);
  ConsolidationOptions o;
  o.targetVoidRatio = 0.62;
  o.damping = 0.05;
  int polls = 0;
  o.stopRequested = [&] { return ++polls >= 5; };
  EXPECT_THROW(consolidate(e, calibrated, o), Error);
  EXPECT_EQ(e.settings().damping, 0.2);
}

// A signal must take effect within a slice of the farm, also inside consolidation (one unsplittable
// slice): the poll is asked every 100 steps of every stage, and a yes ends it at once.
TEST(Consolidation, AStopRequestEndsItWithinAHundredSteps) {
  for (const int after : {1, 7}) {
    ContactParams calibrated = test::law(true, 15);
    Engine e = test::cloud(600, 0.3, Mat3::Identity(), calibrated, test::settings(), 11);
    ConsolidationOptions o;
    o.targetVoidRatio = 0.62;
    int polls = 0;
    o.stopRequested = [&] { return ++polls >= after; };
    try {
      consolidate(e, calibrated, o);
      FAIL() << "consolidation ran to its end";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::Interrupted);
      EXPECT_EQ(error.exitCode(), 3);
    }
    EXPECT_EQ(polls, after);
    EXPECT_LE(e.stepCount(), static_cast<std::uint64_t>(100 * after)) << after;
  }
  // Re-stabilisation (an imported packing kept as it is) polls once per window.
  ContactParams law = test::law(true, 15);
  Engine e = test::cloud(300, 0.3, Mat3::Identity(), law, test::settings(), 12);
  RestabiliseOptions r;
  r.pressureChange = 0;  // never settles: only the stop ends it early
  int polls = 0;
  r.stopRequested = [&] { return ++polls >= 3; };
  EXPECT_THROW(restabilise(e, law, r), Error);
  EXPECT_LE(e.stepCount(), 2 * r.window);
}

// A consolidation slower than the plan says so at 2, 4, 8 and 16 times the plan's steps, then stops
// naming the state it reached and the settings to change, instead of running on silently.
TEST(Consolidation, ASlowerThanPlannedOneReportsItsStateThenStopsWithAReason) {
  ContactParams calibrated = test::law(true, 15);
  Engine e = test::cloud(600, 0.3, Mat3::Identity(), calibrated, test::settings(), 11);
  ConsolidationOptions o;
  o.targetVoidRatio = 0.62;
  o.expectedSteps = 200;
  std::vector<std::string> lines;
  o.onSlow = [&](const std::string& line) { lines.push_back(line); };
  try {
    consolidate(e, calibrated, o);
    FAIL() << "a 200-step plan did not stop a consolidation that takes tens of thousands";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::Numerical);
    const std::string m = error.what();
    EXPECT_NE(m.find("consolidation made no progress in 6400 steps (the plan expects 200; at friction "), std::string::npos) << m;
    EXPECT_NE(m.find("lower numerics.time_step_factor"), std::string::npos) << m;
  }
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("consolidation slower than planned: step 400, 2 times the plan's 200, at friction 30°, p = "),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[3].find("16 times the plan's 200"), std::string::npos) << lines[3];
}

TEST(Consolidation, TooDenseATargetFailsNamingE0AndTheEReached) {
  try {
    consolidated(1e5, 0.40);
    FAIL() << "expected failure";
  } catch (const Error& err) {
    EXPECT_EQ(err.kind(), ErrorKind::Physical);
    const std::string what = err.what();
    EXPECT_NE(what.find("e0 = 0.4 "), std::string::npos) << what;
    EXPECT_NE(what.find("zero friction"), std::string::npos) << what;
    EXPECT_NE(what.find("e = 0."), std::string::npos) << what;
  }
}

TEST(Consolidation, TooLooseATargetFailsNamingE0AndTheEReached) {
  try {
    consolidated(1e5, 1.2);
    FAIL() << "expected failure";
  } catch (const Error& err) {
    EXPECT_EQ(err.kind(), ErrorKind::Physical);
    const std::string what = err.what();
    EXPECT_NE(what.find("e0 = 1.2 "), std::string::npos) << what;
    EXPECT_NE(what.find("looser"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace sgf
