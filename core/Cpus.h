#pragma once
// How many CPUs this process may run on: its affinity mask (what mpirun's binding, srun's
// --cpus-per-task or taskset gave it), not the machine's core count.
#include <sched.h>

#include <thread>

namespace sgf {

inline int cpusAvailable() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace sgf
