#pragma once
// MPI pieces the farm (mc/TaskFarm.h) and the verbs share: the session around a command, waiting
// without spinning a core, and one agreed outcome when a step can fail on some ranks.
#include <mpi.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <string>
#include <thread>

#include "Error.h"
#include "Interrupt.h"

namespace sgf {

/// MPI_Init … MPI_Finalize around a command, on every path out of it, so that mpirun sees clean exits
/// and their codes. Leaves MPI alone when something else initialised it (tests).
class MpiSession {
 public:
  MpiSession() {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) {
      // Funneled: a task of a partitioned sample runs OpenMP threads (core/README.md §3), and only the
      // thread that called MPI_Init ever calls MPI.
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owner_ = true;
      watchLauncher();
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() {
    if (owner_) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool owner_ = false;
  int rank_ = 0, size_ = 1;
};

/// Sleeps between polls: a short yield phase (fast replies cost no sleep), then 1 ms doubling to 20 ms.
/// Open MPI's blocking calls busy-poll; a rank that waits with this does not spin a core.
class Backoff {
 public:
  void reset() { polls_ = 0, sleep_ = std::chrono::microseconds(1000); }
  void pause() {
    if (++polls_ <= 64) {
      sched_yield();
      return;
    }
    std::this_thread::sleep_for(sleep_);
    sleep_ = std::min(sleep_ * 2, std::chrono::microseconds(20000));
  }

 private:
  int polls_ = 0;
  std::chrono::microseconds sleep_{1000};
};

/// Runs f on every rank (collective): when it throws on some, every rank throws the same Error, with
/// the worst exit code (2: BadInput, else Runtime) and the first failing rank's message.
template <class F>
void collectively(F&& f) {
  int code = 0;
  std::string message;
  try {
    f();
  } catch (const Error& e) {
    code = e.exitCode();
    message = e.what();
  } catch (const std::exception& e) {
    code = 1;
    message = std::string("internal error: ") + e.what();
  }
  int rank = 0, size = 1, worst = 0, first = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int mine = code ? rank : size;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (worst == 0) return;
  int length = rank == first ? static_cast<int>(message.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::string agreed = rank == first ? message : std::string(static_cast<std::size_t>(length), '\0');
  if (length > 0) MPI_Bcast(agreed.data(), length, MPI_CHAR, first, MPI_COMM_WORLD);
  throw Error(worst == 2 ? ErrorKind::BadInput : ErrorKind::Runtime, agreed);
}

}  // namespace sgf
