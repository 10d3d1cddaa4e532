#pragma once
// Rank 0's progress on stderr: tasks done/total, failures, throughput, ETA. On a terminal one line is
// redrawn in place (\r, at most 5 times a second); otherwise plain lines, at most one per `interval`
// seconds, plus one at the end. Failures (and notes) are always printed at once on a line of their own.
// Progress lines are the logger's info (none with --quiet), failures its warnings.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace sgf {

class Progress {
 public:
  /// `done`/`failed`: tasks already finished in the store before this run.
  Progress(std::ostream& out, bool terminal, std::size_t total, std::size_t done, std::size_t failed,
           double interval = 30);
  void taskDone(double wallSeconds);
  void taskFailed(const std::string& what);
  /// A line of its own ("sgf-mc: " + what), printed at once like a failure, without counting a task.
  void note(const std::string& what);
  /// Redraws when due (call it often; cheap).
  void tick();
  /// The final line (and the newline that ends an in-place line).
  void finish(const std::string& closing = "");
  /// "12/40 done, 1 failed, 3.2 tasks/min, ETA 4m10s"
  std::string line() const;

  static std::string duration(double seconds);  // "4m10s", "2h05m", "3d04h"

 private:
  void draw(bool force);
  std::ostream& out_;
  bool terminal_;
  std::size_t total_, done_, failed_, doneThisRun_ = 0, failedThisRun_ = 0;
  double interval_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
  bool drawnInPlace_ = false;
};

}  // namespace sgf
