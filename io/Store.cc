#include "Store.h"

#include <fcntl.h>
#include <mpi.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>

#include "CampaignStoreCheck.h"
#include "Hdf5.h"
#include "TestOutcome.h"

namespace sgf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Kind = FieldType;
enum class Dim { T, TS, TC, TCK, TP, TD, L, LS, C, S, One };

// A row's checksum is taken over the bytes a task hands to HDF5, which are the file's bytes only
// when the file's little-endian types need no conversion.
static_assert(std::endian::native == std::endian::little, "the store's checksums assume a little-endian host");

struct Def {
  const char* path;
  Kind kind;
  Dim dim;
  const char* units;
  const char* description;
  const RecordField* field = nullptr;  // a field of the record (core/RecordSchema.h); null: the store's own
};

Dim dimOf(FieldShape shape) {
  switch (shape) {
    case FieldShape::Task: return Dim::T;
    case FieldShape::Sieves: return Dim::TS;
    case FieldShape::Parameters: return Dim::TP;
    case FieldShape::Tests: return Dim::TC;
    case FieldShape::Cycles: return Dim::TCK;
  }
  return Dim::T;
}

// The schema, version kStoreSchemaVersion: the store's own datasets around the record's fields.
// Order = creation order (and the order of the checksum columns).
const std::vector<Def>& schema() {
  static const std::vector<Def> defs = [] {
    std::vector<Def> v = {
        // The plan.
        {"/plan/cov", Kind::F64, Dim::L, "-", "COV level of the sweep (its seed key; the mean of per-sieve values)"},
        {"/plan/cov_per_sieve", Kind::F64, Dim::LS, "-", "COV of every sieve at each level"},
        {"/plan/csa", Kind::F64, Dim::C, "-", "single-amplitude axial strain of each test (0.002 = 0.2 %)"},
        {"/plan/sieve_size", Kind::F64, Dim::S, "m", "sieve sizes of the material, fine to coarse"},
        {"/plan/target_percent_finer", Kind::F64, Dim::S, "%", "the material's target percent finer by mass"},
        // The task table: its state, and the plan's columns.
        {"/tasks/status", Kind::I8, Dim::T, "-", "0 pending, 1 done, 2 failed (written last)"},
        {"/tasks/reason", Kind::Text, Dim::T, "-", "why the task failed (empty unless failed)"},
        {"/tasks/cov_index", Kind::I64, Dim::T, "-", "index of the COV level in /plan/cov"},
        {"/tasks/realization", Kind::I64, Dim::T, "-", "0-based realization within its COV level"},
        {"/tasks/cov", Kind::F64, Dim::T, "-", "the COV level's value"},
        {"/tasks/seed_psd", Kind::U64, Dim::T, "-", "seed of the stream 'psd' (core/README.md §6)"},
        {"/tasks/seed_radii", Kind::U64, Dim::T, "-", "seed of the stream 'radii'"},
        {"/tasks/seed_placement", Kind::U64, Dim::T, "-", "seed of the stream 'placement'"},
        {"/tasks/expected_cost", Kind::F64, Dim::T, "particle-steps", "the plan's rough cost, for scheduling"},
    };
    const Def checksum = {"/tasks/checksum", Kind::U32, Dim::TD, "-", "CRC-32 (zlib) of the task's row of each dataset named in attribute datasets; written just before the status"};
    // The record's fields; the checksum table closes the /tasks group, where every store has it.
    for (const RecordField& f : recordFields()) {
      if (std::string_view(f.path).rfind("/tasks/", 0) != 0 && std::string_view(v.back().path).rfind("/tasks/", 0) == 0)
        v.push_back(checksum);
      v.push_back({f.path, f.type, dimOf(f.shape), f.units, f.description, &f});
    }
    v.push_back({"/run/ranks", Kind::I32, Dim::One, "-", "MPI ranks of the latest run"});
    return v;
  }();
  return defs;
}

const Def& def(const std::string& path) {
  static const std::map<std::string, const Def*> index = [] {
    std::map<std::string, const Def*> m;
    for (const Def& d : schema()) m[d.path] = &d;
    return m;
  }();
  const auto it = index.find(path);
  if (it == index.end()) throw Error(ErrorKind::Runtime, "store: no dataset " + path + " in the schema");
  return *it->second;
}

bool perTask(Dim d) { return d == Dim::T || d == Dim::TS || d == Dim::TC || d == Dim::TCK || d == Dim::TP; }

// Written once at creation from the plan, never by a task: each carries its whole CRC-32 as an attribute.
bool planDataset(const Def& d) {
  static const std::set<std::string> planColumns = {"/tasks/cov_index",    "/tasks/realization", "/tasks/cov",
                                                    "/tasks/expected_cost", "/tasks/seed_psd",    "/tasks/seed_radii",
                                                    "/tasks/seed_placement"};
  return d.dim == Dim::L || d.dim == Dim::LS || d.dim == Dim::C || d.dim == Dim::S || planColumns.count(d.path) > 0;
}

// The datasets a task writes, in the column order of /tasks/checksum.
const std::vector<std::string>& taskColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> v;
    for (const Def& d : schema())
      if (perTask(d.dim) && !planDataset(d)) v.push_back(d.path);
    return v;
  }();
  return columns;
}

std::uint32_t crc32Of(const unsigned char* data, std::size_t bytes) {
  return static_cast<std::uint32_t>(::crc32_z(::crc32_z(0, nullptr, 0), data, bytes));
}

std::vector<hsize_t> dims(Dim d, const StoreLayout& l) {
  const auto T = static_cast<hsize_t>(l.tasks), C = static_cast<hsize_t>(l.csaCount),
             K = static_cast<hsize_t>(l.cycleCap), S = static_cast<hsize_t>(l.sieveCount),
             L = static_cast<hsize_t>(l.covLevels), P = static_cast<hsize_t>(l.parameters);
  switch (d) {
    case Dim::T: return {T};
    case Dim::TS: return {T, S};
    case Dim::TC: return {T, C};
    case Dim::TCK: return {T, C, K};
    case Dim::TP: return {T, P};
    case Dim::TD: return {T, static_cast<hsize_t>(taskColumns().size())};
    case Dim::L: return {L};
    case Dim::LS: return {L, S};
    case Dim::C: return {C};
    case Dim::S: return {S};
    case Dim::One: return {1};
  }
  return {};
}

h5::Id fileType(Kind k) {
  switch (k) {
    case Kind::F64: return h5::type(H5Tcopy(H5T_IEEE_F64LE));
    case Kind::I64: return h5::type(H5Tcopy(H5T_STD_I64LE));
    case Kind::U64: return h5::type(H5Tcopy(H5T_STD_U64LE));
    case Kind::I32: return h5::type(H5Tcopy(H5T_STD_I32LE));
    case Kind::U32: return h5::type(H5Tcopy(H5T_STD_U32LE));
    case Kind::I8: return h5::type(H5Tcopy(H5T_STD_I8LE));
    case Kind::U8: return h5::type(H5Tcopy(H5T_STD_U8LE));
    case Kind::Text: return h5::fixedString(kStoreReasonLength);
  }
  return {};
}

hid_t memType(Kind k) {
  switch (k) {
    case Kind::F64: return H5T_NATIVE_DOUBLE;
    case Kind::I64: return H5T_NATIVE_INT64;
    case Kind::U64: return H5T_NATIVE_UINT64;
    case Kind::I32: return H5T_NATIVE_INT32;
    case Kind::U32: return H5T_NATIVE_UINT32;
    case Kind::I8: return H5T_NATIVE_INT8;
    case Kind::U8: return H5T_NATIVE_UINT8;
    case Kind::Text: return H5I_INVALID_HID;  // the file type itself
  }
  return H5I_INVALID_HID;
}

std::size_t elementSize(Kind k) {
  switch (k) {
    case Kind::F64: case Kind::I64: case Kind::U64: return 8;
    case Kind::I32: case Kind::U32: return 4;
    case Kind::I8: case Kind::U8: return 1;
    case Kind::Text: return kStoreReasonLength;
  }
  return 1;
}

// A whole dataset's bytes in its file type: what the checksums cover.
std::vector<unsigned char> readBytes(hid_t ds, const std::string& name, hid_t dxpl) {
  const h5::Id t = h5::type(h5::check(H5Dget_type(ds), "get the type of " + name));
  hsize_t n = 1;
  for (hsize_t d : h5::extent(ds)) n *= d;
  std::vector<unsigned char> v(n * H5Tget_size(t.get()));
  if (n) h5::checkStatus(H5Dread(ds, t.get(), H5S_ALL, H5S_ALL, dxpl, v.data()), "read " + name);
  return v;
}

std::vector<double> readDoubles(hid_t ds, const std::string& name, hid_t dxpl) {
  hsize_t n = 1;
  for (hsize_t d : h5::extent(ds)) n *= d;
  std::vector<double> v(n);
  if (n) h5::checkStatus(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, dxpl, v.data()), "read " + name);
  return v;
}

// The format bounds of every store: [1.8, 1.8]. HDF5 1.10 with the latest bounds (1.10) writes
// superblock version 3, whose file-status flags mark a file open for writing: after a kill -9 the file
// then refuses every reopen until `h5clear -s` (SWMR's consistency flags). Version 1.8 bounds give
// superblock version 2 without those flags, so a killed campaign resumes as it is, and still allow
// dense attribute storage (the campaign text may exceed the 64 KiB of a compact attribute).
void setFormatBounds(hid_t fapl) {
  h5::checkStatus(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), "set the format bounds");
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Truncates to at most max bytes without splitting a UTF-8 sequence.
std::string truncateUtf8(const std::string& s, std::size_t max) {
  if (s.size() <= max) return s;
  std::size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

std::vector<char> packStrings(const std::vector<std::string>& v) {
  std::vector<char> buf(v.size() * kStoreReasonLength, '\0');
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string t = truncateUtf8(v[i], kStoreReasonLength);
    std::memcpy(buf.data() + i * kStoreReasonLength, t.data(), t.size());
  }
  return buf;
}

// One row of a dataset in memory, in its file type, every cell at its unwritten value (NaN, 0, "").
class Cells {
 public:
  Cells(Kind kind, std::size_t n) : kind_(kind), bytes_(n * elementSize(kind), 0) {
    if (kind == Kind::F64)
      for (std::size_t i = 0; i < n; ++i) set(i, kNaN);
  }
  void set(std::size_t i, const FieldValue& v) {
    unsigned char* at = bytes_.data() + i * elementSize(kind_);
    if (kind_ == Kind::Text) {
      const std::string text = truncateUtf8(std::get<std::string>(v), kStoreReasonLength);
      std::memset(at, 0, kStoreReasonLength);
      std::memcpy(at, text.data(), text.size());
      return;
    }
    const double x = std::get<double>(v);
    switch (kind_) {
      case Kind::F64: return store(at, x);
      case Kind::I64: return store(at, static_cast<std::int64_t>(x));
      case Kind::U64: return store(at, static_cast<std::uint64_t>(x));
      case Kind::I32: return store(at, static_cast<std::int32_t>(x));
      case Kind::U32: return store(at, static_cast<std::uint32_t>(x));
      case Kind::I8: return store(at, static_cast<std::int8_t>(x));
      case Kind::U8: return store(at, static_cast<std::uint8_t>(x));
      case Kind::Text: return;
    }
  }
  const void* data() const { return bytes_.data(); }

 private:
  template <class T>
  static void store(unsigned char* at, T v) {
    std::memcpy(at, &v, sizeof v);
  }
  Kind kind_;
  std::vector<unsigned char> bytes_;
};

h5::Id openGroupOrCreate(hid_t file, const std::string& name) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0)
    return h5::group(h5::check(H5Gopen2(file, name.c_str(), H5P_DEFAULT), "open group " + name));
  return h5::group(h5::check(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             "create group " + name));
}

void createDataset(hid_t file, const Def& d, const StoreLayout& layout) {
  const std::string path = d.path;
  const std::string groupName = path.substr(0, path.find('/', 1));
  const h5::Id g = openGroupOrCreate(file, groupName);
  const std::vector<hsize_t> shape = dims(d.dim, layout);
  const h5::Id space = h5::space(h5::check(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                                           "create the dataspace of " + path));
  const h5::Id dcpl = h5::plist(h5::check(H5Pcreate(H5P_DATASET_CREATE), "create a dataset property list"));
  // Contiguous and allocated (and filled) now: later independent writes change no metadata.
  h5::checkStatus(H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS), "set a contiguous layout");
  h5::checkStatus(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY), "set early allocation");
  h5::checkStatus(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC), "set the fill time");
  h5::checkStatus(H5Pset_obj_track_times(dcpl.get(), 0), "turn off time tracking");
  const h5::Id ftype = fileType(d.kind);
  if (d.kind == Kind::F64) {
    const double nan = kNaN;
    h5::checkStatus(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &nan), "set the fill value");
  }
  const h5::Id ds = h5::dataset(h5::check(
      H5Dcreate2(file, path.c_str(), ftype.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      "create dataset " + path));
  h5::writeStringAttribute(ds.get(), "units", d.units);
  h5::writeStringAttribute(ds.get(), "description", d.description);
}

// Writes a whole dataset from a serial creator.
void writeWhole(hid_t file, const std::string& path, const void* data) {
  const Def& d = def(path);
  const h5::Id ds = h5::dataset(h5::check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "open " + path));
  if (d.kind == Kind::Text) {
    const h5::Id t = h5::fixedString(kStoreReasonLength);
    h5::checkStatus(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
  } else {
    h5::checkStatus(H5Dwrite(ds.get(), memType(d.kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
  }
}

std::vector<double> padded(const std::vector<double>& v, std::size_t n) {
  std::vector<double> out(n, kNaN);
  std::copy_n(v.begin(), std::min(n, v.size()), out.begin());
  return out;
}

StoreInfo readInfo(hid_t file, const std::string& path) {
  StoreInfo info;
  auto need = [&](const char* name, std::string& out) {
    if (!h5::readStringAttribute(file, name, out))
      badInput(path + ": not an sgf-mc store (no root attribute '" + name + "')");
  };
  auto needInt = [&](const char* name) {
    std::int64_t v = 0;
    if (!h5::readIntAttribute(file, name, v) || v < 0)
      badInput(path + ": not an sgf-mc store (no integer root attribute '" + name + "')");
    return v;
  };
  need("campaign_yaml", info.campaignYaml);
  info.schemaVersion = needInt("schema_version");
  if (info.schemaVersion < kStoreOldestSchemaVersion || info.schemaVersion > kStoreSchemaVersion)
    badInput(path + ": a store of schema version " + std::to_string(info.schemaVersion) + "; this sgf-mc reads " +
             std::to_string(kStoreOldestSchemaVersion) + " to " + std::to_string(kStoreSchemaVersion));
  need("campaign_name", info.campaignName);
  need("sgf_version", info.version);
  need("git_revision", info.gitRevision);
  h5::readStringAttribute(file, "created_utc", info.createdUtc);
  h5::readStringAttribute(file, "nu_criterion", info.nuCriterion);
  info.layout.tasks = static_cast<std::size_t>(needInt("tasks"));
  info.layout.csaCount = static_cast<std::size_t>(needInt("csa_count"));
  info.layout.cycleCap = static_cast<std::size_t>(needInt("cycle_cap"));
  info.layout.sieveCount = static_cast<std::size_t>(needInt("sieve_count"));
  info.layout.covLevels = static_cast<std::size_t>(needInt("cov_levels"));
  info.layout.realizations = needInt("realizations");
  info.layout.parameters = static_cast<std::size_t>(needInt("parameters"));
  need("campaign_type", info.campaignType);
  std::string names;
  h5::readStringAttribute(file, "parameter_names", names);
  for (std::size_t start = 0; !names.empty();) {
    const std::size_t comma = names.find(',', start);
    info.parameterNames.push_back(names.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return info;
}

// Datasets added to schema version 1 after stores were made with it (with imported packings: the sample before and
// after consolidation): a store without them opens, resumes without writing them and reads them as NaN.
bool addedLater(const std::string& path) {
  static const std::set<std::string> later = {"/consolidation/coordination", "/consolidation/void_ratio_before",
                                              "/consolidation/pressure_before", "/consolidation/coordination_before",
                                              "/consolidation/as_is"};
  return later.count(path) > 0;
}

// Opens every dataset of the schema and checks its shape against the layout.
std::map<std::string, h5::Id> openDatasets(hid_t file, const StoreInfo& info, const std::string& path) {
  std::map<std::string, h5::Id> out;
  for (const Def& d : schema()) {
    const htri_t link = H5Lexists(file, d.path, H5P_DEFAULT);
    const htri_t object = link > 0 ? H5Oexists_by_name(file, d.path, H5P_DEFAULT) : 0;
    h5::check(link < 0 || object < 0 ? -1 : 0, std::string("look up dataset ") + d.path);  // damaged metadata
    const bool missing = link == 0 || object == 0;
    if (missing && addedLater(d.path)) continue;
    if (missing && d.dim == Dim::TD && !info.checksummed()) continue;
    if (missing) badInput(path + ": not a complete sgf-mc store (no dataset " + d.path + ")");
    h5::Id ds = h5::dataset(h5::check(H5Dopen2(file, d.path, H5P_DEFAULT), std::string("open ") + d.path));
    if (h5::extent(ds.get()) != dims(d.dim, info.layout))
      badInput(path + ": dataset " + d.path + " does not have the shape its root attributes promise");
    out.emplace(d.path, std::move(ds));
  }
  return out;
}

// The columns of /tasks/checksum, as the store names them.
std::vector<std::string> checksumColumns(hid_t table) {
  std::string list;
  std::vector<std::string> columns;
  if (h5::readStringAttribute(table, "datasets", list))
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      columns.push_back(list.substr(start, comma - start));
      start = comma + 1;
    }
  return columns;
}

// Finds the damaged rows of a store: the checksums of every done or failed task's rows (a pending task's
// rows are rewritten by its run) and of the plan, and values no task can produce. The status is read
// first: a task is marked done only after all its rows and checksums are written, so a run writing
// the store at the same time cannot make an intact task look damaged. `status` gets that snapshot.
std::vector<StoreDamage> findDamage(const std::map<std::string, h5::Id>& ds, const StoreInfo& info, hid_t dxpl,
                                    std::vector<std::int8_t>& status) {
  const StoreLayout& L = info.layout;
  const std::size_t T = L.tasks, C = L.csaCount, K = L.cycleCap;
  std::vector<StoreDamage> out;
  std::set<std::pair<std::size_t, std::string>> seen;
  const auto damaged = [&](std::size_t task, const std::string& dataset, const std::string& what) {
    if (seen.emplace(task, dataset).second) out.push_back({task, dataset, what});
  };
  const auto id = [&](const std::string& name) { return ds.at(name).get(); };
  const auto number = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };

  status.assign(T, 0);
  if (T) h5::checkStatus(H5Dread(id("/tasks/status"), H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, dxpl, status.data()),
                         "read /tasks/status");
  std::vector<bool> written(T, false);
  for (std::size_t t = 0; t < T; ++t) {
    written[t] = status[t] != 0;
    if (status[t] < 0 || status[t] > 2)
      damaged(t, "/tasks/status", "status code " + std::to_string(status[t]) + "; accepted: 0 pending, 1 done, 2 failed");
  }

  if (info.checksummed()) {
    const hid_t table = id("/tasks/checksum");
    const std::vector<std::string> columns = checksumColumns(table);
    const std::vector<hsize_t> shape = h5::extent(table);
    if (shape.size() != 2 || columns.size() != shape[1]) {
      damaged(StoreDamage::kNoTask, "/tasks/checksum", "its attribute 'datasets' does not name its columns");
    } else {
      std::vector<std::uint32_t> sums(T * columns.size());
      if (!sums.empty())
        h5::checkStatus(H5Dread(table, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, dxpl, sums.data()), "read /tasks/checksum");
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (!ds.count(columns[c])) {
          if (!addedLater(columns[c]))
            damaged(StoreDamage::kNoTask, "/tasks/checksum", "it names " + columns[c] + ", which the store lacks");
          continue;
        }
        const std::vector<unsigned char> bytes = readBytes(id(columns[c]), columns[c], dxpl);
        const std::size_t row = T ? bytes.size() / T : 0;
        for (std::size_t t = 0; t < T; ++t)
          if (written[t] && crc32Of(bytes.data() + t * row, row) != sums[t * columns.size() + c])
            damaged(t, columns[c], "checksum mismatch");
      }
    }
    for (const Def& d : schema()) {
      if (!planDataset(d)) continue;
      std::int64_t expected = 0;
      if (!h5::readIntAttribute(id(d.path), "crc32", expected)) {
        damaged(StoreDamage::kNoTask, d.path, "no crc32 attribute");
        continue;
      }
      const std::vector<unsigned char> bytes = readBytes(id(d.path), d.path, dxpl);
      if (crc32Of(bytes.data(), bytes.size()) != static_cast<std::uint32_t>(expected))
        damaged(StoreDamage::kNoTask, d.path, "checksum mismatch");
    }
  }

  // Plausibility, also for stores written before the checksums: values outside what a task writes.
  const auto read = [&](const char* name) { return readDoubles(id(name), name, dxpl); };
  const std::vector<double> testsRun = read("/tasks/tests_run"), outcome = read("/tests/outcome"),
                            control = read("/tests/control"), stop = read("/tests/stop_reason"),
                            cyclesRun = read("/tests/cycles_run"), csr = read("/tests/csr");
  const auto within = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  const auto code = [&](std::size_t t, const char* name, double v, int hi, const char* accepted) {
    if (!(within(v, 0, hi) && v == std::floor(v)))
      damaged(t, name, "code " + number(v) + "; accepted: " + accepted);
  };
  const char* nuNames[] = {"/tests/nu", "/tests/nu_p", "/tests/nu_strain"};
  const char* metNames[] = {"/tests/nu_met", "/tests/nu_p_met", "/tests/nu_strain_met"};
  std::vector<double> nu[3], met[3];
  for (int i = 0; i < 3; ++i) nu[i] = read(nuNames[i]), met[i] = read(metNames[i]);
  const double nuMax = static_cast<double>(K) + 1;
  for (std::size_t t = 0; t < T; ++t) {
    if (!written[t]) continue;
    if (!within(testsRun[t], 0, static_cast<double>(C)))
      damaged(t, "/tasks/tests_run", number(testsRun[t]) + " tests; accepted: 0 to " + std::to_string(C));
    for (std::size_t j = 0; j < C; ++j) {
      const std::size_t i = t * C + j;
      code(t, "/tests/outcome", outcome[i], 3, "0 pending, 1 liquefied, 2 censored, 3 failed");
      code(t, "/tests/control", control[i], 1, "0 strain, 1 stress");
      code(t, "/tests/stop_reason", stop[i], 4, "0 to 4");
      if (!within(cyclesRun[i], 0, static_cast<double>(K)))
        damaged(t, "/tests/cycles_run", number(cyclesRun[i]) + " cycles; accepted: 0 to the cycle cap " + std::to_string(K));
      for (int c = 0; c < 3; ++c) {
        code(t, metNames[c], met[c][i], 1, "0 or 1");
        if (!std::isnan(nu[c][i]) && !within(nu[c][i], 0, nuMax))
          damaged(t, nuNames[c], "N_U = " + number(nu[c][i]) + " cycles; accepted: 0 to " + number(nuMax) + ", or NaN");
      }
      const bool tested = (outcome[i] == 1 || outcome[i] == 2) && cyclesRun[i] >= 1;
      if (std::isinf(csr[i]) || (tested && !std::isfinite(csr[i])))
        damaged(t, "/tests/csr", "CSR = " + number(csr[i]) + "; accepted: a finite number");
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const StoreDamage& a, const StoreDamage& b) { return a.task < b.task; });
  return out;
}

std::vector<TaskStatus> statusesOf(const std::vector<std::int8_t>& raw, const std::vector<StoreDamage>& damage) {
  std::vector<TaskStatus> out;
  for (std::int8_t v : raw) out.push_back(v == 1 ? TaskStatus::Done : v == 2 ? TaskStatus::Failed : TaskStatus::Pending);
  for (const StoreDamage& d : damage)
    if (d.task < out.size()) out[d.task] = TaskStatus::Pending;
  return out;
}

}  // namespace

std::string describe(const StoreDamage& d) {
  return "dataset " + d.dataset + (d.task == StoreDamage::kNoTask ? " of the plan" : " of task " + std::to_string(d.task)) +
         " (" + d.what + ")";
}

std::string damageLine(const std::string& storePath, const std::vector<StoreDamage>& damage) {
  if (damage.empty()) return storePath + ": intact";
  std::set<std::size_t> tasks;
  bool plan = false;
  for (const StoreDamage& d : damage) {
    if (d.task == StoreDamage::kNoTask) plan = true;
    else tasks.insert(d.task);
  }
  const std::size_t more = damage.size() - 1;
  std::string line = storePath + ": damaged: " + describe(damage.front());
  if (more) {
    line += ", and " + std::to_string(more) + " more (" + std::to_string(tasks.size()) +
            (tasks.size() == 1 ? " task" : " tasks") + (plan ? " and the plan)" : ")");
  }
  line += "; accepted: an intact store (`sgf-mc status --verify " + storePath + "` lists the damage; ";
  line += plan ? "a damaged plan cannot be recomputed: run the campaign into a new store)"
               : "rerunning the campaign recomputes the damaged tasks)";
  return line;
}

const char* toString(TaskStatus s) {
  switch (s) {
    case TaskStatus::Pending: return "pending";
    case TaskStatus::Done: return "done";
    case TaskStatus::Failed: return "failed";
  }
  return "?";
}

StoreRunLock::StoreRunLock(const std::string& storePath, double waitSeconds) {
  const std::string path = storePath + ".lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) return;  // an unwritable folder: the store's own creation reports it
  const auto start = std::chrono::steady_clock::now();
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < waitSeconds) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    char holder[128] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    std::string who(holder, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!who.empty() && (who.back() == '\n' || who.back() == '\0')) who.pop_back();
    ::close(fd_);
    fd_ = -1;
    std::ostringstream wait;
    wait << waitSeconds;
    throw Error(ErrorKind::BadInput, storePath + ": another run holds this store (" + path +
                                         (who.empty() ? "" : ", " + who) + ", still after " + wait.str() +
                                         " s); accepted: one run per store at a time; if that run is "
                                         "stopping, retry in a minute");
  }
  char host[64] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string me = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
  // The holder's name only serves a waiting run's message: a failure to write it is of no consequence.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t written = ::pwrite(fd_, me.data(), me.size(), 0);
    (void)written;
  }
}

StoreRunLock::~StoreRunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock; the file stays (removing it would race)
}

bool storeHeldByRun(const std::string& storePath) {
  const int fd = ::open((storePath + ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

StoreLayout storeLayout(const CampaignSpec& spec) {
  StoreLayout l;
  l.tasks = spec.samples();
  l.csaCount = spec.test.csa.size();
  l.cycleCap = static_cast<std::size_t>(spec.test.maxCycles);
  l.sieveCount = spec.material.sieveSize.size();
  l.covLevels = spec.sample.cov.size();
  l.realizations = spec.sample.realizations;
  l.parameters = spec.pointParameters().size();
  return l;
}

// ---------------------------------------------------------------------------------------------------
// Creation

namespace {
std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

std::string megabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, bytes < (1u << 20) ? "%.0f kB" : "%.1f MB",
                bytes < (1u << 20) ? static_cast<double>(bytes) / 1024 : static_cast<double>(bytes) / (1 << 20));
  return text;
}

// The store's bytes: every dataset is allocated and filled at creation, so the whole file is written
// then. A file system without room for it is refused before HDF5 writes a byte, because HDF5 1.10
// keeps a store whose first flush failed half-open and dereferences it at its shutdown (a segfault at
// MPI_Finalize), and because a campaign is better refused than stopped by the disk hours later.
std::uint64_t storeBytes(const StoreLayout& layout) {
  std::uint64_t bytes = 1 << 20;  // superblock, object headers, attributes: well under this
  for (const Def& d : schema()) {
    std::uint64_t n = H5Tget_size(fileType(d.kind).get());
    for (hsize_t e : dims(d.dim, layout)) n *= e;
    bytes += n;
  }
  return bytes;
}

void requireRoomFor(const std::string& path, const StoreLayout& layout) {
  struct statvfs v {};
  if (::statvfs(folderOf(path).c_str(), &v) != 0) return;  // unknown: HDF5's own errors then
  const std::uint64_t need = storeBytes(layout), free = static_cast<std::uint64_t>(v.f_bavail) * v.f_frsize;
  if (free < need)
    throw Error(ErrorKind::Runtime, "cannot create the store " + path + ": it needs " + megabytes(need) +
                                        " and its file system has " + megabytes(free) + " free (No space left on device)");
}
}  // namespace

void createStore(const std::string& path, const StoreCreateInfo& info) {
  const StoreLayout& L = info.layout;
  if (info.rows.size() != L.tasks) throw Error(ErrorKind::Runtime, "store: plan rows do not match the layout");
  requireRoomFor(path, L);
  const std::string temp = path + ".creating";
  const h5::Quiet quiet;
  try {
    const h5::Id fapl = h5::plist(h5::check(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"));
    setFormatBounds(fapl.get());
    h5::Id file = h5::file(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()));
    if (!file.ok()) {
      const int err = errno;
      throw Error(ErrorKind::Runtime, "cannot create the store " + path + " (as " + temp + ")" +
                                          (err ? std::string(": ") + std::strerror(err) : std::string()));
    }
    const hid_t f = file.get();
    h5::writeStringAttribute(f, "campaign_yaml", info.campaignYaml);
    h5::writeStringAttribute(f, "campaign_name", info.campaignName);
    const std::int64_t schemaVersion = kStoreSchemaVersion;
    h5::writeScalarAttribute(f, "schema_version", H5T_STD_I64LE, H5T_NATIVE_INT64, schemaVersion);
    h5::writeStringAttribute(f, "sgf_version", info.version);
    h5::writeStringAttribute(f, "git_revision", info.gitRevision);
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    h5::writeStringAttribute(f, "hdf5_version",
                             std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel));
    h5::writeStringAttribute(f, "created_utc", utcNow());
    auto putInt = [&](const char* name, std::int64_t v) {
      h5::writeScalarAttribute(f, name, H5T_STD_I64LE, H5T_NATIVE_INT64, v);
    };
    putInt("tasks", static_cast<std::int64_t>(L.tasks));
    putInt("csa_count", static_cast<std::int64_t>(L.csaCount));
    putInt("cycle_cap", static_cast<std::int64_t>(L.cycleCap));
    putInt("sieve_count", static_cast<std::int64_t>(L.sieveCount));
    putInt("cov_levels", static_cast<std::int64_t>(L.covLevels));
    putInt("realizations", L.realizations);
    putInt("parameters", static_cast<std::int64_t>(L.parameters));
    h5::writeStringAttribute(f, "campaign_type", info.campaignType);
    if (!info.packingFingerprints.empty())
      h5::writeStringAttribute(f, kPackingFingerprintsAttribute, info.packingFingerprints);
    if (!info.settings.empty()) h5::writeStringAttribute(f, kCampaignSettingsAttribute, info.settings);
    std::string names;
    for (std::size_t i = 0; i < info.parameterNames.size(); ++i) {
      if (i) names += ',';
      names += info.parameterNames[i];
    }
    h5::writeStringAttribute(f, "parameter_names", names);
    h5::writeStringAttribute(f, "nu_criterion", info.nuCriterion == NuCriterion::PressureRatio ? "p_ratio" : "delta");
    h5::writeStringAttribute(f, "task_order", "cov-major: task = (tasks of the cov levels before cov_index) + realization; realizations is the largest count of a level");
    h5::writeStringAttribute(f, "status_codes", "0 pending, 1 done, 2 failed");
    h5::writeStringAttribute(f, "outcome_codes", "0 pending, 1 liquefied, 2 censored, 3 failed");
    h5::writeStringAttribute(f, "stop_reason_codes",
                             "0 none, 1 both criteria, 2 after first criterion, 3 cycle cap, 4 other");
    h5::writeStringAttribute(f, "control_codes", "0 strain, 1 stress");

    for (const Def& d : schema()) createDataset(f, d, L);

    // The plan's rows.
    writeWhole(f, "/plan/cov", padded(info.cov, L.covLevels).data());
    std::vector<double> perSieve(L.covLevels * L.sieveCount, kNaN);
    for (std::size_t i = 0; i < L.covLevels && i < info.covPerSieve.size(); ++i)
      for (std::size_t s = 0; s < L.sieveCount && s < info.covPerSieve[i].size(); ++s)
        perSieve[i * L.sieveCount + s] = info.covPerSieve[i][s];
    writeWhole(f, "/plan/cov_per_sieve", perSieve.data());
    writeWhole(f, "/plan/csa", padded(info.csa, L.csaCount).data());
    writeWhole(f, "/plan/sieve_size", padded(info.sieveSize, L.sieveCount).data());
    writeWhole(f, "/plan/target_percent_finer", padded(info.targetPercentFiner, L.sieveCount).data());
    std::vector<std::int64_t> covIndex, realization;
    std::vector<double> cov, cost;
    std::vector<std::uint64_t> sPsd, sRadii, sPlacement;
    for (const StorePlanRow& r : info.rows) {
      covIndex.push_back(static_cast<std::int64_t>(r.covIndex));
      realization.push_back(r.realization);
      cov.push_back(r.cov);
      cost.push_back(r.expectedCost);
      sPsd.push_back(r.seedPsd);
      sRadii.push_back(r.seedRadii);
      sPlacement.push_back(r.seedPlacement);
    }
    if (L.tasks > 0) {
      writeWhole(f, "/tasks/cov_index", covIndex.data());
      writeWhole(f, "/tasks/realization", realization.data());
      writeWhole(f, "/tasks/cov", cov.data());
      writeWhole(f, "/tasks/expected_cost", cost.data());
      writeWhole(f, "/tasks/seed_psd", sPsd.data());
      writeWhole(f, "/tasks/seed_radii", sRadii.data());
      writeWhole(f, "/tasks/seed_placement", sPlacement.data());
      if (L.parameters > 0) {
        std::vector<double> points(L.tasks * L.parameters, kNaN);
        for (std::size_t t = 0; t < info.rows.size(); ++t)
          for (std::size_t j = 0; j < L.parameters && j < info.rows[t].parameters.size(); ++j)
            points[t * L.parameters + j] = info.rows[t].parameters[j];
        writeWhole(f, "/tasks/parameters", points.data());
      }
    }
    // The checksums: the plan's now, whole (creation is serial, so attributes may still be written);
    // the tasks' by the tasks, under the column list named here.
    for (const Def& d : schema()) {
      if (!planDataset(d)) continue;
      const h5::Id ds = h5::dataset(h5::check(H5Dopen2(f, d.path, H5P_DEFAULT), std::string("open ") + d.path));
      const std::vector<unsigned char> bytes = readBytes(ds.get(), d.path, H5P_DEFAULT);
      h5::writeScalarAttribute(ds.get(), "crc32", H5T_STD_U32LE, H5T_NATIVE_UINT32, crc32Of(bytes.data(), bytes.size()));
    }
    {
      std::string columns;
      for (const std::string& c : taskColumns()) columns += (columns.empty() ? "" : ",") + c;
      const h5::Id ds = h5::dataset(h5::check(H5Dopen2(f, "/tasks/checksum", H5P_DEFAULT), "open /tasks/checksum"));
      h5::writeStringAttribute(ds.get(), "datasets", columns);
    }
    h5::checkStatus(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush the new store");
    if (!file.reset()) throw Error(ErrorKind::Runtime, "HDF5: close the new store");
    // Make the bytes durable before the name appears.
    if (FILE* fp = std::fopen(temp.c_str(), "rb+")) {
      ::fsync(fileno(fp));
      std::fclose(fp);
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0)
      throw Error(ErrorKind::Runtime, "cannot create the store " + path + ": " + std::strerror(errno));
  } catch (const Error& e) {
    std::remove(temp.c_str());
    if (std::string(e.what()).find(path) != std::string::npos) throw;
    throw Error(ErrorKind::Runtime, "cannot create the store " + path + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------------------------------
// Writer

struct StoreWriter::Impl {
  std::string path;
  StoreAccess access = StoreAccess::Serial;
  h5::Id file, dxpl;
  StoreInfo info;
  std::map<std::string, h5::Id> datasets;
  // The running task's row of /tasks/checksum: one CRC per column, set as its row is written.
  std::map<std::string, std::size_t> column;
  std::vector<std::uint32_t> sums;
  std::vector<bool> summed;

  hid_t ds(const std::string& name) const {
    const auto it = datasets.find(name);
    if (it == datasets.end()) throw Error(ErrorKind::Runtime, "store: no dataset " + name);
    return it->second.get();
  }

  void sum(const std::string& name, const void* data, std::size_t bytes) {
    const auto it = column.find(name);
    if (it == column.end()) return;
    sums[it->second] = crc32Of(static_cast<const unsigned char*>(data), bytes);
    summed[it->second] = true;
  }
  // A column the task did not write keeps what the file holds (a Morris point's parameters).
  void sumFromFile(const std::string& name, std::size_t row) {
    const std::vector<unsigned char> bytes = readBytes(ds(name), name, dxpl.get());
    const std::size_t n = info.layout.tasks ? bytes.size() / info.layout.tasks : 0;
    sum(name, bytes.data() + row * n, n);
  }

  // Writes `count` consecutive elements of the dataset starting at the row `row` of its first dimension.
  void writeRow(const std::string& name, std::size_t row, const void* data) {
    if (addedLater(name) && !datasets.count(name)) return;  // an older store, resumed
    const Def& d = def(name);
    const hid_t id = ds(name);
    std::vector<hsize_t> shape = dims(d.dim, info.layout);
    std::vector<hsize_t> start(shape.size(), 0), count = shape;
    start[0] = row;
    count[0] = 1;
    hsize_t n = 1;
    for (hsize_t c : count) n *= c;
    if (n == 0) return;
    const h5::Id fspace = h5::space(h5::check(H5Dget_space(id), "get the dataspace of " + name));
    h5::checkStatus(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                    "select a row of " + name);
    const h5::Id mspace = h5::space(h5::check(H5Screate_simple(1, &n, nullptr), "create a memory dataspace"));
    h5::Id strType;
    hid_t mtype = memType(d.kind);
    if (d.kind == Kind::Text) {
      strType = h5::fixedString(kStoreReasonLength);
      mtype = strType.get();
    }
    h5::checkStatus(H5Dwrite(id, mtype, mspace.get(), fspace.get(), dxpl.get(), data),
                    "write row " + std::to_string(row) + " of " + name + " in " + path);
    sum(name, data, n * elementSize(d.kind));
  }
  template <class T>
  void put(const std::string& name, std::size_t row, const std::vector<T>& v) {
    writeRow(name, row, v.data());
  }
  template <class T>
  void put1(const std::string& name, std::size_t row, T v) {
    writeRow(name, row, &v);
  }
};

StoreWriter::StoreWriter(const std::string& path, StoreAccess access) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.access = access;
  const h5::Quiet quiet;
  const h5::Id fapl = h5::plist(h5::check(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"));
  setFormatBounds(fapl.get());
  // No raw-data sieve buffer: every row write goes to the file at once (a kill -9 right after a task's
  // status loses nothing). The MPI-IO driver has none anyway.
  h5::checkStatus(H5Pset_sieve_buf_size(fapl.get(), 0), "turn off the sieve buffer");
  m.dxpl = h5::plist(h5::check(H5Pcreate(H5P_DATASET_XFER), "create a transfer list"));
  if (access == StoreAccess::MpiWorld) {
    h5::checkStatus(H5Pset_fapl_mpio(fapl.get(), MPI_COMM_WORLD, MPI_INFO_NULL), "set the MPI-IO driver");
    // Row writes are independent: no rank waits for another per task.
    h5::checkStatus(H5Pset_dxpl_mpio(m.dxpl.get(), H5FD_MPIO_INDEPENDENT), "set independent transfers");
  }
  m.file = h5::file(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()));
  if (!m.file.ok()) throw Error(ErrorKind::Runtime, "cannot open the store " + path + " for writing");
  m.info = readInfo(m.file.get(), path);
  m.datasets = openDatasets(m.file.get(), m.info, path);
  if (m.info.checksummed()) {
    const std::vector<std::string> columns = checksumColumns(m.ds("/tasks/checksum"));
    if (columns.size() != h5::extent(m.ds("/tasks/checksum")).at(1))
      badInput(path + ": damaged: /tasks/checksum does not name its columns; accepted: an intact store");
    // A column of a dataset the store lacks (added to its schema later) keeps 0 and is never checked.
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (m.datasets.count(columns[c])) m.column.emplace(columns[c], c);
    m.sums.assign(columns.size(), 0);
    m.summed.assign(columns.size(), false);
  }
}

StoreWriter::~StoreWriter() {
  if (impl_ && impl_->file.ok()) {
    try {
      close();
    } catch (...) {
    }
  }
}

const StoreInfo& StoreWriter::info() const { return impl_->info; }

std::vector<TaskStatus> StoreWriter::statuses(std::vector<StoreDamage>* damage) const {
  const Impl& m = *impl_;
  const h5::Quiet quiet;
  std::vector<std::int8_t> raw;
  const std::vector<StoreDamage> found = findDamage(m.datasets, m.info, m.dxpl.get(), raw);
  if (damage) *damage = found;
  return statusesOf(raw, found);
}

void StoreWriter::writeRanks(int ranks) {
  const std::int32_t r = ranks;
  impl_->writeRow("/run/ranks", 0, &r);
}

void StoreWriter::writeTask(std::size_t t, const RealizationResult& r, TaskStatus status, const std::string& reason,
                            NuCriterion criterion, const std::function<void()>& afterResults) {
  Impl& m = *impl_;
  const StoreLayout& L = m.info.layout;
  if (t >= L.tasks) throw Error(ErrorKind::Runtime, "store: task " + std::to_string(t) + " out of range");
  const std::size_t C = L.csaCount, K = L.cycleCap, S = L.sieveCount;
  const h5::Quiet quiet;
  // Pending while its rows change: a crash or a reader in between never sees old checksums over new rows.
  m.put1("/tasks/status", t, static_cast<std::int8_t>(TaskStatus::Pending));
  std::fill(m.summed.begin(), m.summed.end(), false);

  // The record's rows, field by field (core/RecordSchema.h). Tests not run keep their unwritten cells
  // (NaN, 0), and fail with the task.
  const std::size_t testsRun = std::min(r.tests.size(), C);
  std::vector<std::size_t> cyclesRun(testsRun);
  for (std::size_t j = 0; j < testsRun; ++j) cyclesRun[j] = std::min(r.tests[j].result.cycles.size(), K);
  const std::string notRun = r.failure.empty() ? "not run" : "not run: the realization failed";
  // The cells the store derives: the counts that size the record, and (written last) the outcome.
  const auto derivedCell = [&](const std::string& path, std::size_t j) {
    if (path == "/tasks/tests_run") return static_cast<double>(testsRun);
    if (path == "/tests/cycles_run") return static_cast<double>(cyclesRun[j]);
    throw Error(ErrorKind::Runtime, "store: nothing derives " + path);
  };
  const auto value = [&](const RecordField& f, std::size_t j, std::size_t k) {
    return f.get ? f.get(r, j, k) : FieldValue(derivedCell(f.path, j));
  };
  for (const RecordField& f : recordFields()) {
    if (f.path == std::string_view("/tests/outcome")) continue;
    switch (f.shape) {
      case FieldShape::Task: {
        Cells cells(f.type, 1);
        cells.set(0, value(f, 0, 0));
        m.writeRow(f.path, t, cells.data());
        break;
      }
      case FieldShape::Sieves: {
        const std::vector<double> row = f.getRow(r);
        Cells cells(f.type, S);
        for (std::size_t s = 0; s < std::min(row.size(), S); ++s) cells.set(s, row[s]);
        m.writeRow(f.path, t, cells.data());
        break;
      }
      case FieldShape::Parameters: {
        // A point of another length is not this task's: the cells keep what the plan wrote.
        const std::vector<double> row = f.getRow(r);
        if (L.parameters == 0 || row.size() != L.parameters) break;
        Cells cells(f.type, row.size());
        for (std::size_t i = 0; i < row.size(); ++i) cells.set(i, row[i]);
        m.writeRow(f.path, t, cells.data());
        break;
      }
      case FieldShape::Tests: {
        Cells cells(f.type, C);
        for (std::size_t j = 0; j < testsRun; ++j) cells.set(j, value(f, j, 0));
        if (f.path == std::string_view("/tests/failure") && status != TaskStatus::Pending)
          for (std::size_t j = testsRun; j < C; ++j) cells.set(j, notRun);
        m.writeRow(f.path, t, cells.data());
        break;
      }
      case FieldShape::Cycles: {
        Cells cells(f.type, C * K);
        for (std::size_t j = 0; j < testsRun; ++j)
          for (std::size_t k = 0; k < cyclesRun[j]; ++k) cells.set(j * K + k, value(f, j, k));
        m.writeRow(f.path, t, cells.data());
        break;
      }
    }
  }
  std::vector<std::int8_t> outcome(C, 0);
  for (std::size_t j = 0; j < C; ++j)
    outcome[j] = static_cast<std::int8_t>(j < testsRun ? testNu(r.tests[j], criterion).outcome
                                          : status == TaskStatus::Pending ? TestOutcome::Pending
                                                                          : TestOutcome::Failed);

  if (afterResults) afterResults();

  // Last: the outcomes, the reason, the status.
  m.put("/tests/outcome", t, outcome);
  m.put("/tasks/reason", t, packStrings({status == TaskStatus::Failed ? reason : std::string()}));
  if (!m.column.empty()) {
    const auto code = static_cast<std::int8_t>(status);
    m.sum("/tasks/status", &code, 1);
    for (const auto& [name, c] : m.column)
      if (!m.summed[c]) m.sumFromFile(name, t);
    m.put("/tasks/checksum", t, m.sums);
  }
  m.put1("/tasks/status", t, static_cast<std::int8_t>(status));
}

void StoreWriter::close() {
  Impl& m = *impl_;
  if (!m.file.ok()) return;
  m.datasets.clear();
  // H5Fclose is collective under MPI-IO; every rank calls it once.
  const bool fine = m.file.reset();
  m.dxpl.reset();
  if (!fine) throw Error(ErrorKind::Runtime, "HDF5: closing the store " + m.path + " failed");
}

// ---------------------------------------------------------------------------------------------------
// Reader

struct StoreReader::Impl {
  std::string path;
  StoreDamagePolicy policy = StoreDamagePolicy::Refuse;
  h5::Id file;
  StoreInfo info;
  std::map<std::string, h5::Id> datasets;
  mutable std::map<std::string, std::vector<double>> numbers;
  mutable std::map<std::string, std::vector<std::string>> texts;
  mutable std::optional<std::vector<StoreDamage>> damage;
  mutable std::vector<std::int8_t> status;  // the snapshot the damage was found with

  // An HDF5 failure while reading is a damaged file (or not a store): bad input, in one line.
  template <class F>
  auto guarded(F f) const {
    try {
      return f();
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::Runtime) throw;
      badInput(path + ": a damaged store (" + e.what() + "); accepted: an intact sgf-mc store");
    }
  }
  const std::vector<StoreDamage>& found() const {
    if (damage) return *damage;
    guarded([&] {
      const h5::Quiet quiet;
      damage = findDamage(datasets, info, H5P_DEFAULT, status);
      // A task rewritten by a run right now (a retry, a recompute) can look damaged for a moment.
      for (int retry = 0; retry < 3 && !damage->empty() && storeHeldByRun(path); ++retry) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        damage = findDamage(datasets, info, H5P_DEFAULT, status);
      }
      return 0;
    });
    return *damage;
  }
  // Every read of data passes here first.
  void verified() const {
    const std::vector<StoreDamage>& d = found();
    if (d.empty() || policy == StoreDamagePolicy::Report) return;
    badInput(damageLine(path, d));
  }

  hid_t ds(const std::string& name) const {
    const auto it = datasets.find(name);
    if (it == datasets.end()) throw Error(ErrorKind::Runtime, path + ": no dataset " + name);
    return it->second.get();
  }
  const std::vector<double>& num(const std::string& name) const {
    verified();
    auto it = numbers.find(name);
    if (it != numbers.end()) return it->second;
    const h5::Quiet quiet;
    std::vector<double> v = guarded([&] { return readDoubles(ds(name), name, H5P_DEFAULT); });
    return numbers.emplace(name, std::move(v)).first->second;
  }
  const std::vector<std::string>& str(const std::string& name) const {
    verified();
    auto it = texts.find(name);
    if (it != texts.end()) return it->second;
    const h5::Quiet quiet;
    const std::vector<unsigned char> buf = guarded([&] { return readBytes(ds(name), name, H5P_DEFAULT); });
    const std::size_t n = buf.size() / kStoreReasonLength;
    std::vector<std::string> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = reinterpret_cast<const char*>(buf.data()) + i * kStoreReasonLength;
      v[i].assign(p, ::strnlen(p, kStoreReasonLength));
    }
    return texts.emplace(name, std::move(v)).first->second;
  }
};

StoreReader::StoreReader(const std::string& path, StoreDamagePolicy policy) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.policy = policy;
  const h5::Quiet quiet;
  if (::access(path.c_str(), R_OK) != 0) badInput(path + ": cannot read the store: " + std::strerror(errno));
  if (H5Fis_hdf5(path.c_str()) <= 0) badInput(path + ": not an HDF5 file, so no sgf-mc store");
  m.guarded([&] {
    const h5::Id fapl = h5::plist(h5::check(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"));
    setFormatBounds(fapl.get());
    // No sieve buffer: a second look at a store a run writes (found()'s retry) reads the file again.
    h5::checkStatus(H5Pset_sieve_buf_size(fapl.get(), 0), "turn off the sieve buffer");
    m.file = h5::file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
    if (!m.file.ok()) {
      const std::string cause = h5::errorCause();
      badInput(path + ": an HDF5 file that cannot be opened for reading" + (cause.empty() ? "" : " (" + cause + ")") +
               "; accepted: an intact sgf-mc store");
    }
    m.info = readInfo(m.file.get(), path);
    m.datasets = openDatasets(m.file.get(), m.info, path);
    return 0;
  });
}

StoreReader::~StoreReader() = default;

const StoreInfo& StoreReader::info() const { return impl_->info; }

const std::vector<StoreDamage>& StoreReader::damage() const { return impl_->found(); }

std::vector<TaskStatus> StoreReader::statuses() const {
  impl_->verified();
  return statusesOf(impl_->status, impl_->found());
}

std::vector<std::string> StoreReader::reasons() const { return impl_->str("/tasks/reason"); }
std::vector<double> StoreReader::wallSeconds() const { return impl_->num("/tasks/wall_seconds"); }
int StoreReader::lastRanks() const { return static_cast<int>(impl_->num("/run/ranks").at(0)); }

RealizationResult StoreReader::realization(std::size_t t) const {
  const Impl& m = *impl_;
  const StoreLayout& L = m.info.layout;
  if (t >= L.tasks) throw Error(ErrorKind::Runtime, m.path + ": task " + std::to_string(t) + " out of range");
  m.verified();
  const std::size_t C = L.csaCount, K = L.cycleCap, S = L.sieveCount;
  for (const StoreDamage& d : m.found())
    if (d.task == t) {
      // Read as pending (StoreDamagePolicy::Report): the plan's part only, none of its results.
      RealizationResult pending;
      pending.covIndex = static_cast<std::size_t>(m.num("/tasks/cov_index").at(t));
      pending.realization = static_cast<std::int64_t>(m.num("/tasks/realization").at(t));
      pending.cov = m.num("/tasks/cov").at(t);
      return pending;
    }
  const auto at = [&](const char* name, std::size_t i = 0) {
    return addedLater(name) && !m.datasets.count(name) ? std::nan("") : m.num(name).at(i);
  };
  const auto row = [&](const char* name, std::size_t from, std::size_t n) {
    const std::vector<double>& v = m.num(name);
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(from),
                               v.begin() + static_cast<std::ptrdiff_t>(from + n));
  };
  RealizationResult r;
  r.covIndex = static_cast<std::size_t>(at("/tasks/cov_index", t));
  r.realization = static_cast<std::int64_t>(at("/tasks/realization", t));
  r.cov = at("/tasks/cov", t);
  r.failure = static_cast<TaskStatus>(static_cast<int>(at("/tasks/status", t))) == TaskStatus::Failed
                  ? m.str("/tasks/reason").at(t)
                  : std::string();
  // The record, field by field (core/RecordSchema.h), once the counts have sized it.
  r.tests.resize(std::min(C, static_cast<std::size_t>(at("/tasks/tests_run", t))));
  for (std::size_t j = 0; j < r.tests.size(); ++j)
    r.tests[j].result.cycles.resize(std::min(K, static_cast<std::size_t>(at("/tests/cycles_run", t * C + j))));
  const auto cell = [&](const RecordField& f, std::size_t i) -> FieldValue {
    if (f.type == FieldType::Text) return m.str(f.path).at(i);
    return at(f.path, i);
  };
  for (const RecordField& f : recordFields()) {
    if (f.setRow) {
      const std::size_t width = f.shape == FieldShape::Parameters ? L.parameters : S;
      if (width == 0) continue;
      const std::vector<double> v = row(f.path, t * width, width);
      const auto nan = [](double x) { return std::isnan(x); };
      // Unwritten: a point that only its task's run knows (one NaN: not the whole point), a curve of a
      // task not run (all NaN: a curve may be shorter than the sieves).
      const bool none = f.shape == FieldShape::Parameters ? std::any_of(v.begin(), v.end(), nan)
                                                          : std::all_of(v.begin(), v.end(), nan);
      if (!none) f.setRow(r, v);
      continue;
    }
    if (!f.set) continue;
    if (f.shape == FieldShape::Task) f.set(r, 0, 0, cell(f, t));
    for (std::size_t j = 0; j < r.tests.size(); ++j) {
      const std::size_t i = t * C + j;
      if (f.shape == FieldShape::Tests) f.set(r, j, 0, cell(f, i));
      if (f.shape == FieldShape::Cycles)
        for (std::size_t k = 0; k < r.tests[j].result.cycles.size(); ++k) f.set(r, j, k, cell(f, i * K + k));
    }
  }
  return r;
}

std::vector<RealizationResult> StoreReader::realizations() const {
  std::vector<RealizationResult> out;
  for (std::size_t t = 0; t < layout().tasks; ++t) out.push_back(realization(t));
  return out;
}

std::vector<std::string> StoreReader::datasets() const {
  std::vector<std::string> out;
  for (const auto& [name, id] : impl_->datasets) out.push_back(name);
  return out;
}

std::vector<double> StoreReader::numeric(const std::string& dataset, std::vector<std::size_t>* dimsOut) const {
  if (dimsOut) {
    dimsOut->clear();
    for (hsize_t d : h5::extent(impl_->ds(dataset))) dimsOut->push_back(static_cast<std::size_t>(d));
  }
  return impl_->num(dataset);
}

std::vector<std::string> StoreReader::strings(const std::string& dataset) const { return impl_->str(dataset); }

std::vector<unsigned char> StoreReader::raw(const std::string& dataset) const {
  impl_->verified();
  const h5::Quiet quiet;
  return impl_->guarded([&] { return readBytes(impl_->ds(dataset), dataset, H5P_DEFAULT); });
}

}  // namespace sgf
