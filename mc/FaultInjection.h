#pragma once
// The farm's seam for test-only faults: kills and signals at the points where a run can be cut (a
// task's write between its results and its status, a checkpoint's temporary file, a task's middle).
// The farm calls the installed FaultInjection at those points; nothing in the production binary
// installs one, so it runs on the default, which does nothing. The test farm binary (tests/mc,
// sgf-mc-fake) installs one driven by its environment, so the kill and resume tests exercise the
// farm's real code paths.
#include <cstdint>
#include <functional>

namespace sgf {

class FaultInjection {
 public:
  virtual ~FaultInjection() = default;
  /// After a slice of a task that is not finished yet; `steps` the task has run on this rank (slices ×
  /// slice size); `checkpoint` writes the task's checkpoint now.
  virtual void afterSlice(std::uint64_t steps, const std::function<void()>& checkpoint) {
    (void)steps, (void)checkpoint;
  }
  /// Inside a task's write into the store: its results are written, its outcome and status not yet.
  virtual void duringTaskWrite() {}
  /// After a task is completely written (and its checkpoint removed).
  virtual void afterTaskWrite() {}
  /// Half-way through a checkpoint's temporary file.
  virtual void duringCheckpointWrite() {}
};

/// The process's fault injection (the no-op default until one is installed).
FaultInjection& faultInjection();
/// Installs `f` for the rest of the process (nullptr: the default again); `f` must outlive its use.
void installFaultInjection(FaultInjection* f);

}  // namespace sgf
