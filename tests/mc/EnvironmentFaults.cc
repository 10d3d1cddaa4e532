#include "EnvironmentFaults.h"

#include <signal.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "FaultInjection.h"

namespace sgf::test {

namespace {

std::uint64_t envCount(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  return end && *end == '\0' ? n : 0;
}

[[noreturn]] void killSelf() {
  std::fflush(nullptr);
  ::raise(SIGKILL);
  std::abort();
}

class EnvironmentFaults : public FaultInjection {
 public:
  void afterSlice(std::uint64_t steps, const std::function<void()>& checkpoint) override {
    if (killMidTask_ && steps >= killMidTask_) {
      checkpoint();
      killSelf();
    }
  }
  void duringTaskWrite() override {
    if (++writes_ == killDuringWrite_) killSelf();
  }
  void afterTaskWrite() override {
    ++written_;
    if (written_ == killAfterTasks_) killSelf();
    if (written_ == interruptAfterTasks_) ::raise(SIGUSR1);
  }
  void duringCheckpointWrite() override {
    if (++checkpoints_ == killDuringCheckpoint_) killSelf();
  }

 private:
  // 0: never (the counters start at 1).
  const std::uint64_t killAfterTasks_ = envCount("SGF_TEST_KILL_AFTER_TASKS");
  const std::uint64_t killDuringWrite_ = envCount("SGF_TEST_KILL_DURING_WRITE");
  const std::uint64_t killMidTask_ = envCount("SGF_TEST_KILL_MID_TASK");
  const std::uint64_t interruptAfterTasks_ = envCount("SGF_TEST_INTERRUPT_AFTER_TASKS");
  const std::uint64_t killDuringCheckpoint_ = envCount("SGF_TEST_KILL_DURING_CHECKPOINT");
  std::uint64_t checkpoints_ = 0;  // checkpoint writes begun
  std::uint64_t writes_ = 0;       // task writes begun
  std::uint64_t written_ = 0;      // tasks written completely
};

}  // namespace

void installEnvironmentFaults() {
  static EnvironmentFaults faults;
  installFaultInjection(&faults);
}

}  // namespace sgf::test
