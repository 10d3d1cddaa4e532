#pragma once
// The DEM task of the farm: one realization of one COV level (at one parameter point, for Morris and
// calibrate campaigns), from its seeds to every CSA's result.
//   sample:  perturbed PSD (stream "psd"), sizes ("radii"), gas-like cloud ("placement"); or the user's
//            own packing (sample.packing), kept as it is or reconsolidated (consolidation.mode)
//   consolidation to σ0 and e0 (one slice: it cannot be split)
//   tests:   each CSA on a copy of the consolidated sample, in slices, checkpointable mid-test
// Numerical or physical failures are recorded (the realization's, or one test's) and never thrown.
#include <memory>
#include <optional>

#include "CyclicTriaxialTest.h"
#include "Engine.h"
#include "Task.h"

namespace sgf {

class RealizationTask final : public Task {
public:
  RealizationTask(const CampaignSpec& spec, const TaskKey& key);
  /// Resumes from a checkpoint written by save().
  RealizationTask(const CampaignSpec& spec, const TaskKey& key, std::istream& checkpoint);

  bool advance(std::uint64_t maxSteps) override;
  void save(std::ostream& out) const override;
  const RealizationResult& result() const override { return result_; }
  double expectedCost() const override;

  /// The consolidated engine (after the first slice), e.g. to export the packing.
  const Engine* consolidated() const { return consolidated_ ? &*consolidated_ : nullptr; }

private:
  enum class Phase : int { Sample = 0, Testing = 1, Done = 2 };
  void prepareSample();
  void prepareImported();
  void startTest();
  void finishTest(const std::string& failure);
  void watchCycles();

  const CampaignSpec spec_;  // the campaign, with the task's parameter point set
  TaskKey key_;
  Phase phase_ = Phase::Sample;
  std::size_t testIndex_ = 0;
  std::optional<Engine> consolidated_;
  std::optional<Engine> engine_;                 // the copy under test
  std::unique_ptr<CyclicTriaxialTest> test_;
  RealizationResult result_;
  // The cyclic test's progress: cycles seen and the step count when the last one closed, against the
  // plan's steps per cycle (not in checkpoints: after a resume the watch starts again).
  std::size_t cyclesSeen_ = 0;
  std::uint64_t cycleMark_ = 0;
  double stepsPerCycle_ = 0;
};

/// The factory the farm uses for real campaigns.
TaskFactory demTaskFactory();

}  // namespace sgf
