#include "Log.h"

#include <mpi.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_sinks.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace sgf::log {

namespace {

std::atomic<Level> gThreshold{Level::info};
std::atomic<int> gRank{-1};

// Before MPI_Init, the rank the launcher gave the process (mpirun, a PMI launcher, srun); alone, 0.
int launcherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"})
    if (const char* value = std::getenv(name); value && *value) return std::atoi(value);
  return 0;
}

// Asked of MPI once it is up, then kept: the rank does not change, and a line printed after
// MPI_Finalize (main's last error) still knows whose it is.
int thisRank() {
  int rank = gRank.load(std::memory_order_relaxed);
  if (rank >= 0) return rank;
  int up = 0, down = 0;
  MPI_Initialized(&up);
  if (up) MPI_Finalized(&down);
  if (!up || down) return launcherRank();
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  gRank.store(rank, std::memory_order_relaxed);
  return rank;
}

spdlog::level::level_enum spdlogLevel(Level level) {
  switch (level) {
    case Level::debug: return spdlog::level::debug;
    case Level::info: return spdlog::level::info;
    case Level::warn: return spdlog::level::warn;
    case Level::error: return spdlog::level::err;
  }
  return spdlog::level::err;
}

// One spdlog logger per channel name, all on one stderr sink (it writes each line whole and flushes
// it, so lines of threads and of std::cerr never interleave). Filtering is ours: the logger passes all.
spdlog::logger& loggerNamed(std::string_view name) {
  static std::mutex mutex;
  static const auto sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  static std::map<std::string, std::shared_ptr<spdlog::logger>, std::less<>> loggers;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = loggers.find(name);
  if (it == loggers.end()) {
    auto logger = std::make_shared<spdlog::logger>(std::string(name), sink);
    logger->set_pattern("%n: %v");
    logger->set_level(spdlog::level::trace);
    it = loggers.emplace(std::string(name), std::move(logger)).first;
  }
  return *it->second;
}

}  // namespace

bool prints(Level level, Level threshold, int rank, From from) {
  if (level < threshold) return false;
  return rank == 0 || level >= Level::warn || from == From::ThisRank;
}

void setThreshold(Level threshold) { gThreshold.store(threshold, std::memory_order_relaxed); }

Level threshold() { return gThreshold.load(std::memory_order_relaxed); }

bool enabled(Level level, From from) { return prints(level, threshold(), thisRank(), from); }

void Channel::write(Level level, std::string_view text, From from) const {
  if (!enabled(level, from)) return;
  loggerNamed(name_).log(spdlogLevel(level), "{}", text);
}

}  // namespace sgf::log
