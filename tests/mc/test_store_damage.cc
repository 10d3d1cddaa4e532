// A damaged store is detected, never read as data: bytes overwritten inside a finished store's result
// dataset are named by `sgf-mc status --verify` (exit 2), refused by `sgf-mc analyze` (exit 2, one line
// naming the dataset and the task, nothing written), and recomputed by a resume, after which the store
// equals an undamaged run's. Damaged metadata (superblock, object header) exits 2 with one line, without
// HDF5's own lines. A store written before the checksums reads as unverified, with plausibility checks.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "Error.h"
#include "FarmTestSupport.h"

namespace sgf {
namespace {

const std::string kArgs = "fake.yaml --output fake.h5 --fake-steps 200 --slice-steps 100";

// The undamaged run, made once; each test damages a copy of it.
const std::string& reference() { return test::referenceStore(kArgs); }

struct Copy {
  test::TempDir dir;
  Copy() {
    dir.write("fake.yaml", test::fakeCampaign());
    test::fs::copy_file(reference(), store());
  }
  std::string store() const { return dir.file("fake.h5"); }
  test::RunResult mc(const std::string& args) const { return test::runFake(dir.path(), 0, args, "", SGF_MC_BINARY); }
  test::RunResult resume() const { return test::runFake(dir.path(), 0, kArgs); }
};

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void overwrite(const std::string& path, haddr_t offset, const void* bytes, std::size_t n) {
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(n));
  ASSERT_TRUE(f.good()) << path;
}

// Where a contiguous dataset's data start in the file, and where its object header is.
haddr_t dataOffset(const std::string& store, const char* dataset) {
  const hid_t f = H5Fopen(store.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const haddr_t at = H5Dget_offset(d);
  H5Dclose(d);
  H5Fclose(f);
  return at;
}
haddr_t headerOffset(const std::string& store, const char* dataset) {
  const hid_t f = H5Fopen(store.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5O_info_t info{};
  H5Oget_info_by_name2(f, dataset, &info, H5O_INFO_BASIC, H5P_DEFAULT);
  H5Fclose(f);
  return info.addr;
}

// Writes `value` over element `index` of a double dataset, as a stray write into the file would.
void overwriteDouble(const std::string& store, const char* dataset, std::size_t index, double value) {
  const haddr_t at = dataOffset(store, dataset);
  ASSERT_NE(at, HADDR_UNDEF) << dataset;
  overwrite(store, at + index * sizeof(double), &value, sizeof value);
}

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// Exactly one line, ours, and none of HDF5's (its error stack, "infinite loop closing library").
void expectOneLine(const test::RunResult& r, const std::string& must) {
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("sgf-mc: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(must), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("HDF5-DIAG"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("infinite loop"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("#0"), std::string::npos) << r.err;
}

constexpr std::size_t kTask = 5, kCsas = 2;

TEST(StoreDamage, ACheckedStoreVerifiesClean) {
  Copy c;
  const test::RunResult st = c.mc("status fake.h5 --verify");
  EXPECT_EQ(st.code, 0) << st.err;
  EXPECT_NE(st.out.find("verified: every done and failed task and the plan match their checksums"), std::string::npos)
      << st.out;
  EXPECT_NE(st.out.find("complete"), std::string::npos) << st.out;
  EXPECT_EQ(StoreReader(c.store()).info().schemaVersion, kStoreSchemaVersion);
}

// A plausible N_U (the value plus one cycle): only the checksum can tell.
TEST(StoreDamage, OverwrittenResultIsNamedRefusedAndRecomputed) {
  Copy c;
  const std::size_t index = kTask * kCsas + 1;
  const double was = StoreReader(c.store()).numeric("/tests/nu").at(index);
  ASSERT_TRUE(std::isfinite(was));
  overwriteDouble(c.store(), "/tests/nu", index, was + 1);

  const test::RunResult verify = c.mc("status fake.h5 --verify");
  EXPECT_EQ(verify.code, 2) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("task 5 (cov 0.05, realization 1): /tests/nu: checksum mismatch"), std::string::npos)
      << verify.out;
  EXPECT_EQ(verify.out.find("complete"), std::string::npos) << verify.out;
  expectOneLine(verify, "dataset /tests/nu of task 5 (checksum mismatch)");

  const test::RunResult status = c.mc("status fake.h5");
  EXPECT_EQ(status.code, 2);
  EXPECT_NE(status.out.find("1 damaged"), std::string::npos) << status.out;
  EXPECT_EQ(status.out.find("complete"), std::string::npos) << status.out;

  const std::string before = fileBytes(c.store());
  const test::RunResult analyze = c.mc("analyze fake.h5");
  EXPECT_EQ(analyze.code, 2) << analyze.out;
  expectOneLine(analyze, "fake.h5: damaged: dataset /tests/nu of task 5 (checksum mismatch)");
  EXPECT_EQ(analyze.out, "");
  EXPECT_FALSE(test::fs::exists(c.dir.file("fake-analysis")));
  EXPECT_EQ(fileBytes(c.store()), before) << "analyze changed a damaged store";
  EXPECT_THROW(StoreReader(c.store()).realizations(), Error);

  const test::RunResult resumed = c.resume();
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("1 damaged task to recompute, the first: dataset /tests/nu of task 5"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(test::storeDifferences(reference(), c.store()), "");
  EXPECT_EQ(StoreReader(c.store()).numeric("/tests/nu").at(index), was);
  const test::RunResult after = c.mc("status fake.h5 --verify");
  EXPECT_EQ(after.code, 0) << after.out << after.err;
  EXPECT_EQ(c.mc("analyze fake.h5 --quiet").code, 0);
}

// The case: two doubles of /tests/nu overwritten, in two tasks; and a cycle's q_max.
TEST(StoreDamage, EveryDamagedTaskIsListedAndRecomputed) {
  Copy c;
  overwriteDouble(c.store(), "/tests/nu", 2 * kCsas, -5);
  overwriteDouble(c.store(), "/tests/nu", 9 * kCsas + 1, 11.3);
  overwriteDouble(c.store(), "/cycles/q_max", (9 * kCsas) * 12 + 3, 1e5);
  const test::RunResult verify = c.mc("status fake.h5 --verify --json");
  EXPECT_EQ(verify.code, 2);
  const auto j = nlohmann::json::parse(verify.out);
  std::set<std::pair<std::size_t, std::string>> found;
  for (const auto& d : j["damaged"]) found.emplace(d["task"].get<std::size_t>(), d["dataset"].get<std::string>());
  const std::set<std::pair<std::size_t, std::string>> expected = {
      {2, "/tests/nu"}, {9, "/tests/nu"}, {9, "/cycles/q_max"}};
  EXPECT_EQ(found, expected) << verify.out;
  EXPECT_FALSE(j["complete"].get<bool>());
  EXPECT_EQ(j["tasks"]["damaged"].get<std::size_t>(), 2u);
  EXPECT_EQ(j["tasks"]["done"].get<std::size_t>(), 10u);
  const test::RunResult resumed = c.resume();
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 damaged tasks to recompute"), std::string::npos) << resumed.err;
  EXPECT_EQ(test::storeDifferences(reference(), c.store()), "");
}

TEST(StoreDamage, AStatusCodeOutsideItsCodesIsDamage) {
  Copy c;
  const std::int8_t seven = 7;
  overwrite(c.store(), dataOffset(c.store(), "/tasks/status") + 4, &seven, 1);
  const test::RunResult verify = c.mc("status fake.h5 --verify");
  EXPECT_EQ(verify.code, 2);
  EXPECT_NE(verify.out.find("task 4 (cov 0.05, realization 0): /tasks/status: status code 7; accepted: 0 pending, 1 "
                            "done, 2 failed"),
            std::string::npos)
      << verify.out;
  ASSERT_EQ(c.resume().code, 0);
  EXPECT_EQ(test::storeDifferences(reference(), c.store()), "");
}

TEST(StoreDamage, DamagedMetadataExitsTwoInOneLine) {
  // The superblock (its checksum covers bytes 0 to 43 of version 2), and the object header of
  // /tests/nu (version 2 headers carry a checksum).
  const auto header = [](const std::string& store) { return headerOffset(store, "/tests/nu") + 12; };
  const auto superblock = [](const std::string&) { return haddr_t{20}; };
  for (const auto& [where, must] : {std::pair<std::function<haddr_t(const std::string&)>, std::string>{
                                        superblock, "fake.h5: an HDF5 file that cannot be opened for reading ("},
                                    {header, "fake.h5: a damaged store (HDF5: open /tests/nu: incorrect metadata checksum"}}) {
    Copy c;
    const unsigned char flip = 0x5a;
    overwrite(c.store(), where(c.store()), &flip, 1);
    for (const char* verb : {"status fake.h5 --verify", "analyze fake.h5"}) {
      const test::RunResult r = c.mc(verb);
      EXPECT_EQ(r.code, 2) << verb << ": " << r.err;
      expectOneLine(r, must);
    }
    const test::RunResult resumed = c.resume();
    EXPECT_EQ(resumed.code, 2) << resumed.err;
    expectOneLine(resumed, must);
  }
}

// A store of schema version 2: what sgf-mc wrote before the checksums.
void makeOld(const std::string& store) {
  const hid_t f = H5Fopen(store.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Ldelete(f, "/tasks/checksum", H5P_DEFAULT), 0);
  for (const char* d : {"/plan/cov", "/plan/cov_per_sieve", "/plan/csa", "/plan/sieve_size", "/plan/target_percent_finer",
                        "/tasks/cov_index", "/tasks/realization", "/tasks/cov", "/tasks/expected_cost",
                        "/tasks/seed_psd", "/tasks/seed_radii", "/tasks/seed_placement"})
    ASSERT_GE(H5Adelete_by_name(f, d, "crc32", H5P_DEFAULT), 0) << d;
  const std::int64_t two = 2;
  const hid_t a = H5Aopen(f, "schema_version", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &two);
  H5Aclose(a);
  H5Fclose(f);
}

TEST(StoreDamage, AnOldStoreReadsUnverifiedWithPlausibilityChecks) {
  Copy c;
  makeOld(c.store());
  const test::RunResult st = c.mc("status fake.h5 --verify");
  EXPECT_EQ(st.code, 0) << st.err;
  EXPECT_NE(st.out.find("unverified: schema 2 was written before checksums"), std::string::npos) << st.out;
  const test::RunResult an = c.mc("analyze fake.h5 --quiet --no-store");
  EXPECT_EQ(an.code, 0) << an.err;
  EXPECT_NE(an.err.find("unverified: schema 2"), std::string::npos) << an.err;

  // A plausible change goes unseen here (no checksums); an impossible one does not.
  overwriteDouble(c.store(), "/tests/nu", kTask * kCsas, -5);
  const test::RunResult bad = c.mc("status fake.h5 --verify");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("task 5 (cov 0.05, realization 1): /tests/nu: N_U = -5 cycles; accepted: 0 to 13, or NaN"),
            std::string::npos)
      << bad.out;
  const test::RunResult refused = c.mc("analyze fake.h5");
  EXPECT_EQ(refused.code, 2);
  expectOneLine(refused, "dataset /tests/nu of task 5 (N_U = -5 cycles");
  // A resume of an old store recomputes the task and keeps the store's version.
  ASSERT_EQ(c.resume().code, 0);
  EXPECT_EQ(c.mc("status fake.h5 --verify").code, 0);
  EXPECT_EQ(StoreReader(c.store()).info().schemaVersion, 2);
  EXPECT_EQ(StoreReader(c.store()).raw("/tests/nu"), StoreReader(reference()).raw("/tests/nu"));
}

}  // namespace
}  // namespace sgf
