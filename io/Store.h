#pragma once
// The campaign store: one HDF5 file per campaign (README.md, "Results and reports"). Layout, with T tasks
// (= samples, cov-major: the levels' realizations one after the other; a level may have its own count), C CSAs, K the cycle cap,
// S sieves of the material, L COV levels; every array is fixed-size, contiguous and allocated at
// creation (NaN for unwritten doubles, 0 for integers, empty strings):
//
//   /                      attributes campaign_yaml (verbatim), campaign_name, schema_version,
//                          sgf_version, git_revision, hdf5_version, created_utc, tasks, csa_count,
//                          cycle_cap, sieve_count, cov_levels, realizations, parameters, campaign_type, nu_criterion and the
//                          code tables status_codes, outcome_codes, stop_reason_codes, control_codes
//   /plan/cov [L], cov_per_sieve [L,S], csa [C], sieve_size [S], target_percent_finer [S]
//   /tasks/status [T] int8 (0 pending, 1 done, 2 failed), reason [T] char[256],
//          cov_index, realization [T] int64, cov, expected_cost [T] double,
//          seed_psd, seed_radii, seed_placement [T] uint64, wall_seconds [T], steps [T] uint64,
//          tests_run [T] int32, parameters [T,P] double (the task's parameter point; P = 0 for a sweep;
//          attribute parameter_names)
//   /sample/particles [T] int64, scale_factor, cloud_edge [T], target_percent_finer,
//          percent_finer_mass, percent_finer_number [T,S], d10|d30|d50|d60|cu|cc|fines _mass|_number [T],
//          repair_flags [T,S] uint8 (1 clamped below, 2 clamped above, 4 raised),
//          repairs_clamped_below, repairs_clamped_above, repairs_raised [T] int32
//   /consolidation/void_ratio, pressure, friction_at_target_deg, void_ratio_initial, unbalanced [T],
//          friction_steps [T] int32, re_servoed [T] int8, steps [T] uint64
//   /tests/ (all [T,C]) amplitude, frequency, density, nu, nu_p, nu_strain, csr, csa, p0, void_ratio,
//          inertial_number, inertial_number_max, volume_drift, wall_seconds (double);
//          nu_met, nu_p_met, nu_strain_met, outcome (0 pending, 1 liquefied, 2 censored, 3 failed),
//          control, stop_reason (int8); cycles_run, warnings (int32); steps (uint64);
//          failure, warning (char[256])
//   /cycles/ (all [T,C,K], NaN past cycles_run) q_max, q_min, p_at_qmax, p_at_qmin, p_end,
//          strain_max, strain_min, delta
//   /run/ranks [1] int32: ranks of the latest run (for status' ETA)
//   /tasks/checksum [T,D] uint32: CRC-32 (zlib's) of the task's row of each of the D datasets a task
//          writes (attribute `datasets`: their paths, in column order), written with the status, just
//          before it; the plan's datasets, written at creation, carry their whole CRC-32 as attribute `crc32`
// What a task writes besides its status, reason and checksums are the record's fields
// (core/RecordSchema.h), in the table's order. Every dataset has the attributes `units` and
// `description`. HDF5 checksums the metadata itself (superblock, object headers, attributes: the 1.8
// format bounds); the CRCs cover the raw data.
//
// Writing (StoreWriter): each rank writes only its own tasks' rows, independently; a task's rows are
// at a fixed slot, so writes are idempotent and a resume never duplicates a row. Each test's outcome
// and then the task's reason and status are written last, so a crash never leaves a "done" task
// without data. Reading (StoreReader): serial, default driver, no MPI needed.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "Campaign.h"
#include "RealizationResult.h"
#include "RecordSchema.h"

namespace sgf {

// 2: /tasks/parameters (Morris and calibrate points); 3: /tasks/checksum and the plan's crc32. A store of
// version 2 still reads, unverified (plausibility checks only), and resumes as version 2.
inline constexpr int kStoreSchemaVersion = 3;
inline constexpr int kStoreOldestSchemaVersion = 2;
inline constexpr std::size_t kStoreReasonLength = 256;  // bytes of every fixed-length string cell

// A test's outcome, /tests/outcome, is core's TestOutcome (TestOutcome.h), written through testNu.
enum class TaskStatus : std::int8_t { Pending = 0, Done = 1, Failed = 2 };
const char* toString(TaskStatus s);

struct StoreLayout {
  std::size_t tasks = 0, csaCount = 0, cycleCap = 0, sieveCount = 0, covLevels = 0;
  std::size_t parameters = 0;          // P: values of a task's parameter point (0 for a sweep)
  std::int64_t realizations = 0;
  bool operator==(const StoreLayout&) const = default;
};

/// The task rows known from the plan, written at creation.
struct StorePlanRow {
  std::size_t covIndex = 0;
  std::int64_t realization = 0;
  double cov = 0;
  std::uint64_t seedPsd = 0, seedRadii = 0, seedPlacement = 0;
  double expectedCost = 0;
  std::vector<double> parameters;      // [P] the point's values, when known at creation (Morris); else NaN
};

struct StoreCreateInfo {
  StoreLayout layout;
  std::string campaignYaml, campaignName, version, gitRevision;
  std::string campaignType = "sweep";
  std::vector<std::string> parameterNames;       // [P]
  NuCriterion nuCriterion = NuCriterion::Degradation;
  std::vector<double> cov;                       // [L]
  std::vector<std::vector<double>> covPerSieve;  // [L][S]
  std::vector<double> csa, sieveSize, targetPercentFiner;
  std::vector<StorePlanRow> rows;                // [T]
  std::string packingFingerprints;               // sample.packing's files (packingFingerprints); "" = generated
  std::string settings;                          // the resolved settings (settingsRecord); "" = not recorded
};

/// The layout a campaign's store has.
StoreLayout storeLayout(const CampaignSpec& spec);

/// Creates the store serially (default driver; call it on one rank only) at `path` atomically: the
/// file is built as `<path>.creating`, closed and renamed, so a kill leaves no half-made store.
/// Throws Error(Runtime) naming the path when it cannot be created; removes the temporary then.
void createStore(const std::string& path, const StoreCreateInfo& info);

/// Summary of a store's root attributes.
struct StoreInfo {
  std::string campaignYaml, campaignName, version, gitRevision, createdUtc, nuCriterion;
  std::string campaignType;                      // sweep, morris or calibrate
  std::vector<std::string> parameterNames;       // [P]
  std::int64_t schemaVersion = 0;
  StoreLayout layout;
  bool checksummed() const { return schemaVersion >= 3; }
};

/// One damaged row: a task's row of a dataset whose bytes do not match their checksum or whose value
/// is implausible, or (task == kNoTask) a plan dataset written at creation.
struct StoreDamage {
  static constexpr std::size_t kNoTask = static_cast<std::size_t>(-1);
  std::size_t task = kNoTask;
  std::string dataset, what;
};

/// "dataset /tests/nu of task 3 (checksum mismatch)" and "dataset /plan/csa of the plan (...)".
std::string describe(const StoreDamage& d);
/// The one line that refuses a damaged store: its path, the first damaged dataset and task, how many
/// more, and what to do.
std::string damageLine(const std::string& storePath, const std::vector<StoreDamage>& damage);

/// What a reader does with a damaged store: refuse every read (Error(BadInput) naming the first damaged
/// dataset and task), or report it (damage()) and read damaged tasks as pending, so that a resume
/// recomputes them and `status` lists them.
enum class StoreDamagePolicy { Refuse, Report };

enum class StoreAccess { Serial, MpiWorld };

/// Writes a task's rows into an existing store. With MpiWorld every rank of MPI_COMM_WORLD opens
/// (and closes) it collectively with the MPI-IO driver; row writes are independent.
class StoreWriter {
 public:
  StoreWriter(const std::string& path, StoreAccess access);
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  const StoreInfo& info() const;
  /// Damaged tasks read as pending (a resume recomputes them); `damage` receives what was found.
  std::vector<TaskStatus> statuses(std::vector<StoreDamage>* damage = nullptr) const;

  /// Marks `task` pending, writes every result row of it, calls `afterResults` (a test hook), then the
  /// outcomes, the reason, the checksums and last the status. Throws Error(Runtime) on an I/O failure.
  void writeTask(std::size_t task, const RealizationResult& result, TaskStatus status, const std::string& reason,
                 NuCriterion criterion, const std::function<void()>& afterResults = {});
  void writeRanks(int ranks);
  /// Collective with MpiWorld: closes every handle and the file.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The advisory lock a run holds on `<store>.lock` while it has the store open: the MPI-IO driver takes
/// no file lock, so without it a second run, or `sgf-mc analyze` writing /analysis, could open the store
/// beside a running campaign. flock(2): released when the holder exits, also on kill -9.
class StoreRunLock {
 public:
  /// Waits up to `waitSeconds` for a holder to let go (the ranks of a run whose mpirun was just
  /// killed end within a second), then throws Error(BadInput) naming the store, the holder's pid and
  /// host, and when to retry. The holder writes "pid <pid> on <host>" into the lock file.
  explicit StoreRunLock(const std::string& storePath, double waitSeconds = kWaitSeconds);
  static constexpr double kWaitSeconds = 5;
  ~StoreRunLock();
  StoreRunLock(const StoreRunLock&) = delete;
  StoreRunLock& operator=(const StoreRunLock&) = delete;

 private:
  int fd_ = -1;
};

/// True when a run holds the store's lock right now.
bool storeHeldByRun(const std::string& storePath);

/// Reads a store serially (default driver; works with or without MPI, also while a run writes it).
class StoreReader {
 public:
  /// Throws Error(BadInput) naming the path when it is not a readable sgf-mc store. Every read checks
  /// the checksums and the plausibility of the rows it returns (see StoreDamagePolicy).
  explicit StoreReader(const std::string& path, StoreDamagePolicy policy = StoreDamagePolicy::Refuse);
  ~StoreReader();
  StoreReader(const StoreReader&) = delete;
  StoreReader& operator=(const StoreReader&) = delete;

  const StoreInfo& info() const;
  const StoreLayout& layout() const { return info().layout; }

  /// Every damaged row found (checksums of done and failed tasks, the plan's, plausibility), by task.
  const std::vector<StoreDamage>& damage() const;

  std::vector<TaskStatus> statuses() const;
  std::vector<std::string> reasons() const;
  std::vector<double> wallSeconds() const;
  int lastRanks() const;
  /// Every row of one task, as the task produced it (tests beyond tests_run and cycles beyond
  /// cycles_run are left out; only the first warning of a test is kept; no history). A damaged task
  /// (StoreDamagePolicy::Report) reads as a pending one: its COV level and realization, no results.
  RealizationResult realization(std::size_t task) const;
  std::vector<RealizationResult> realizations() const;

  /// Every dataset path ("/tests/nu", ...), sorted.
  std::vector<std::string> datasets() const;
  /// A whole numeric dataset converted to double, row-major, with its dimensions.
  std::vector<double> numeric(const std::string& dataset, std::vector<std::size_t>* dims = nullptr) const;
  /// A whole fixed-length string dataset, row-major.
  std::vector<std::string> strings(const std::string& dataset) const;
  /// The raw bytes of a dataset in its file type (for bit-for-bit comparisons).
  std::vector<unsigned char> raw(const std::string& dataset) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sgf
