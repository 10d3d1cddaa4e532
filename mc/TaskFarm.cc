#include "TaskFarm.h"

#include <mpi.h>

#include <sstream>
#include <vector>

#include "BinaryStream.h"
#include "Interrupt.h"
#include "MpiSupport.h"

namespace sgf {

namespace {

// Reports go to rank 0 with kTagReport; rank 0 answers with ASSIGN, INTERRUPT or STOP.
constexpr int kTagReport = 71, kTagAssign = 72, kTagInterrupt = 73, kTagStop = 74;

enum class ReportKind : std::int32_t { Ready = 0, Done = 1, Failed = 2, Interrupted = 3 };

void sendReport(ReportKind kind, const TaskReport* r = nullptr) {
  std::ostringstream out(std::ios::binary);
  binary::put(out, kind);
  if (r) {
    binary::put(out, static_cast<std::uint64_t>(r->task));
    binary::put(out, r->wallSeconds);
    binary::putVector(out, std::vector<char>(r->reason.begin(), r->reason.end()));
    binary::putVector(out, std::vector<char>(r->payload.begin(), r->payload.end()));
  }
  const std::string bytes = out.str();
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD);
}

ReportKind decodeReport(const std::string& bytes, TaskReport& r) {
  std::istringstream in(bytes, std::ios::binary);
  ReportKind kind = ReportKind::Ready;
  binary::get(in, kind);
  if (kind != ReportKind::Done && kind != ReportKind::Failed) return kind;
  std::uint64_t task = 0;
  std::vector<char> reason, payload;
  binary::get(in, task);
  binary::get(in, r.wallSeconds);
  binary::getVector(in, reason);
  binary::getVector(in, payload);
  r.task = static_cast<std::size_t>(task);
  r.failed = kind == ReportKind::Failed;
  r.reason.assign(reason.begin(), reason.end());
  r.payload.assign(payload.begin(), payload.end());
  return kind;
}

void sendToWorker(int worker, int tag, std::int64_t task = -1) {
  MPI_Send(&task, 1, MPI_INT64_T, worker, tag, MPI_COMM_WORLD);
}

TaskFarmResult runMaster(TaskRunner& runner, std::deque<std::size_t> queue, FarmMaster& master, int ranks,
                         int prefetch) {
  TaskFarmResult out;
  std::vector<int> outstanding(static_cast<std::size_t>(ranks), 0);
  std::vector<bool> stopped(static_cast<std::size_t>(ranks), false), interruptSent(static_cast<std::size_t>(ranks), false);
  int active = ranks - 1;
  bool stopping = false;
  Backoff backoff;

  const auto record = [&](const TaskReport& r, int rank) {
    ++out.ran;
    master.finished(r, rank, queue);
  };
  const auto stop = [&](int w) {
    if (stopped[w]) return;
    sendToWorker(w, kTagStop);
    stopped[w] = true;
    outstanding[w] = 0;
    --active;
  };
  const auto topUp = [&](int w) {
    const int target = 1 + (queue.size() >= 2 * static_cast<std::size_t>(ranks) ? prefetch : 0);
    while (outstanding[w] < target && !queue.empty()) {
      sendToWorker(w, kTagAssign, static_cast<std::int64_t>(queue.front()));
      queue.pop_front();
      ++outstanding[w];
    }
    if (outstanding[w] == 0) stop(w);
  };
  const auto beginStop = [&] {
    if (stopping) return;
    stopping = true;
    out.interrupted = true;
    for (int w = 1; w < ranks; ++w) {
      if (stopped[w]) continue;
      if (outstanding[w] == 0) stop(w);
      else if (!interruptSent[w]) {
        sendToWorker(w, kTagInterrupt);
        interruptSent[w] = true;
      }
    }
  };
  const auto serve = [&] {
    bool any = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      any = true;
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, kTagReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const int w = st.MPI_SOURCE;
      TaskReport r;
      switch (decodeReport(bytes, r)) {
        case ReportKind::Ready:
          if (stopping) stop(w);
          else topUp(w);
          break;
        case ReportKind::Done:
        case ReportKind::Failed:
          record(r, w);
          if (outstanding[w] > 0) --outstanding[w];
          if (stopping) {
            if (outstanding[w] == 0) stop(w);
          } else {
            topUp(w);
          }
          break;
        case ReportKind::Interrupted:
          outstanding[w] = 0;
          beginStop();
          stop(w);
          break;
      }
    }
    return any;
  };

  for (;;) {
    const bool served = serve();
    if (!stopping && interruptRequested()) beginStop();
    if (stopping && runner.busy()) runner.abandon();
    master.tick();
    if (runner.busy()) {
      if (runner.slice()) record(runner.finish(), 0);
      backoff.reset();
      continue;
    }
    if (!stopping && !queue.empty()) {
      const std::size_t next = queue.front();
      queue.pop_front();
      runner.start(next);
      backoff.reset();
      continue;
    }
    if (active == 0) break;
    if (served) backoff.reset();
    else backoff.pause();
  }
  return out;
}

void runWorker(TaskRunner& runner) {
  // A long unsplittable stage on this rank serves no messages for tens of seconds: it looks for the
  // master's INTERRUPT itself (the loop below receives it).
  setInterruptProbe([] {
    int flag = 0;
    MPI_Iprobe(0, kTagInterrupt, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    return flag != 0;
  });
  struct ProbeOff {
    ~ProbeOff() { setInterruptProbe({}); }
  } probeOff;
  std::deque<std::size_t> mine;
  bool stop = false, interruptAsked = false, interrupted = false;
  Backoff backoff;
  sendReport(ReportKind::Ready);
  for (;;) {
    bool got = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      got = true;
      std::int64_t task = -1;
      MPI_Recv(&task, 1, MPI_INT64_T, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kTagAssign) {
        if (!interrupted) mine.push_back(static_cast<std::size_t>(task));
      } else if (st.MPI_TAG == kTagInterrupt) {
        interruptAsked = true;
      } else if (st.MPI_TAG == kTagStop) {
        stop = true;
      }
    }
    if (stop) break;
    if (!interrupted && (interruptAsked || interruptRequested()) && (runner.busy() || !mine.empty())) {
      // Keep and drop the running task, drop the ones held; the master answers with STOP.
      runner.abandon();
      mine.clear();
      sendReport(ReportKind::Interrupted);
      interrupted = true;
      continue;
    }
    if (!interrupted && runner.busy()) {
      if (runner.slice()) {
        const TaskReport r = runner.finish();
        sendReport(r.failed ? ReportKind::Failed : ReportKind::Done, &r);
      }
      backoff.reset();
      continue;
    }
    if (!interrupted && !mine.empty()) {
      runner.start(mine.front());
      mine.pop_front();
      backoff.reset();
      continue;
    }
    if (got) backoff.reset();
    else backoff.pause();
  }
}

}  // namespace

TaskFarmResult runTaskFarm(TaskRunner& runner, std::deque<std::size_t> queue, FarmMaster* master, int prefetch) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (rank == 0) return runMaster(runner, std::move(queue), *master, ranks, prefetch);
  runWorker(runner);
  return {};
}

}  // namespace sgf
