#include "Interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace sgf {

namespace {

volatile sig_atomic_t gInterrupt = 0;  // the signal number, 0: none

extern "C" void onInterruptSignal(int signal) {
  if (gInterrupt == 0) gInterrupt = signal;
}

std::function<bool()>& probe() {
  static std::function<bool()> p;
  return p;
}

std::vector<std::string> commandLineOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::vector<std::string> args;
  std::string arg;
  while (std::getline(in, arg, '\0')) args.push_back(arg);
  return args;
}

std::string shellQuoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=,+@%-") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + shellQuoted(a);
  return s;
}

// Read before main(): a singleton's MPI_Init sets the same variables in its own environment.
const bool gUnderLauncher = [] {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}();

bool underLauncher() { return gUnderLauncher; }

std::string signalName(int s) {
  switch (s) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    default: return "signal " + std::to_string(s);
  }
}

}  // namespace

void installInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onInterruptSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int s : {SIGTERM, SIGINT, SIGUSR1}) sigaction(s, &sa, nullptr);
}

bool interruptRequested() { return gInterrupt != 0; }
void clearInterrupt() { gInterrupt = 0; }

void setInterruptProbe(std::function<bool()> p) { probe() = std::move(p); }

bool interruptPending() {
  if (gInterrupt != 0) return true;
  if (probe() && probe()()) {
    gInterrupt = -1;  // asked by the master: no signal of this process
    return true;
  }
  return false;
}

std::string resumeCommand(int ranks) {
  const std::vector<std::string> self = commandLineOf(::getpid());
  if (!underLauncher()) return joined(self);
  const std::vector<std::string> parent = commandLineOf(::getppid());
  if (!parent.empty()) {
    std::string name = parent[0].substr(parent[0].find_last_of('/') + 1);
    if (name.starts_with("mpirun") || name.starts_with("mpiexec") || name.starts_with("orterun") ||
        name.starts_with("prterun"))
      return joined(parent);
  }
  return "mpirun -n " + std::to_string(ranks) + " " + joined(self);
}

std::string interruptedLine(int ranks, const std::string& details) {
  const int s = gInterrupt;
  const std::string by = s > 0 ? "by " + signalName(s) : "by a signal to another rank";
  return "interrupted " + by + ", resume with `" + resumeCommand(ranks) + "`" + (details.empty() ? "" : " " + details);
}

void watchLauncher() {
  static bool started = false;
  if (started || !underLauncher()) return;
  started = true;
  const pid_t parent = ::getppid();
  // A rank orphaned by its launcher cannot finish (MPI_Finalize needs it) and nothing reads its output;
  // the store is safe against a kill at any point, so the quickest end is the right one.
  std::thread([parent] {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (::getppid() != parent) ::raise(SIGKILL);
    }
  }).detach();
}

}  // namespace sgf
