#pragma once
// A stand-in for the DEM task in farm tests: a deterministic synthetic RealizationResult from the key
// and the campaign seed only (a SplitMix64 state seeded by streamSeed(seed, "fake", COV, realization)
// and advanced once per "step"), a configurable number of steps, checkpointable, and able to fail on
// request (an Error(Numerical) thrown from advance, or a failure recorded in the result).
#include <cstdint>
#include <set>

#include "Task.h"

namespace sgf::test {

struct FakeConfig {
  std::uint64_t steps = 1000;          // steps per task
  std::set<std::size_t> throwIn;       // tasks whose advance throws Error(Numerical) half-way
  std::set<std::size_t> failResultIn;  // tasks that finish with result().failure set
  std::uint64_t stepMicros = 0;        // busy wall time per step [µs]
  bool costSpread = false;             // expectedCost varies with the task (scheduling tests)
  // Stress-controlled tests: the N_U drawn goes to criterion (a′), and (a) is censored at the cycles run,
  // as δ stays near 1 under stress control; everything else is drawn as under strain control.
  bool stressControl = false;
};

TaskFactory fakeTaskFactory(const FakeConfig& config);
/// The plan's cost model matching FakeConfig::costSpread.
double fakeCost(const CampaignSpec& spec, const TaskKey& key, bool spread);

/// The result a fake task of `key` finishes with (run in-process, no farm).
RealizationResult fakeResult(const CampaignSpec& spec, const TaskKey& key, const FakeConfig& config);

}  // namespace sgf::test
