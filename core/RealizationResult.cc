#include "RealizationResult.h"

#include <type_traits>

#include "BinaryStream.h"
#include "RecordSchema.h"

namespace sgf {

namespace {
using namespace binary;

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

struct Save {
  std::ostream& out;
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      putString(out, v);
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      put(out, static_cast<std::uint64_t>(v.size()));
      for (const std::string& s : v) putString(out, s);
    } else if constexpr (IsVector<T>::value) {
      putVector(out, v);
    } else {
      put(out, v);
    }
  }
  template <class T>
  void count(const std::vector<T>& v, std::uint64_t) { put(out, static_cast<std::uint64_t>(v.size())); }
  void field(const RecordField& f, const RealizationResult& r, std::size_t test, std::size_t cycle) {
    if (f.getRow) return putVector(out, f.getRow(r));
    const FieldValue v = f.get(r, test, cycle);
    if (f.type == FieldType::Text) putString(out, std::get<std::string>(v));
    else put(out, std::get<double>(v));
  }
};

struct Load {
  std::istream& in;
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      v = getString(in);
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      count(v, 1000);
      for (std::string& s : v) s = getString(in);
    } else if constexpr (IsVector<T>::value) {
      getVector(in, v);
    } else {
      get(in, v);
    }
  }
  template <class T>
  void count(std::vector<T>& v, std::uint64_t max) {
    std::uint64_t n = 0;
    get(in, n);
    if (n > max) throw Error(ErrorKind::Runtime, "checkpoint corrupt (a list of " + std::to_string(n) + ")");
    v.resize(n);
  }
  void field(const RecordField& f, RealizationResult& r, std::size_t test, std::size_t cycle) {
    if (f.setRow) {
      std::vector<double> row;
      getVector(in, row);
      return f.setRow(r, row);
    }
    if (f.type == FieldType::Text) return f.set(r, test, cycle, getString(in));
    double x = 0;
    get(in, x);
    f.set(r, test, cycle, x);
  }
};

bool realizationShape(FieldShape s) { return s == FieldShape::Task || s == FieldShape::Sieves || s == FieldShape::Parameters; }

// One listing for both directions (Save on a const record, Load on a mutable one): the table's exact
// fields, then what the store keeps outside the record (the plan's keys, the task's reason) or only in
// part (the repairs as flags, the stop reason as a code, the first warning) or not at all.
template <class Io, class Record>
void transfer(Io& io, Record& r) {
  io(r.covIndex); io(r.realization); io(r.cov); io(r.failure);
  io(r.repairs.clampedBelow); io(r.repairs.clampedAbove); io(r.repairs.raised);
  io(r.consolidation.settled);
  const std::vector<RecordField>& fields = recordFields();
  for (const RecordField& f : fields)
    if (f.exact && realizationShape(f.shape)) io.field(f, r, 0, 0);
  io.count(r.tests, 10000);
  for (std::size_t j = 0; j < r.tests.size(); ++j) {
    for (const RecordField& f : fields)
      if (f.exact && f.shape == FieldShape::Tests) io.field(f, r, j, 0);
    auto& t = r.tests[j].result;
    io(t.stopReason); io(t.warnings); io(t.history);
    io.count(t.cycles, 1ull << 24);
    for (std::size_t k = 0; k < t.cycles.size(); ++k)
      for (const RecordField& f : fields)
        if (f.exact && f.shape == FieldShape::Cycles) io.field(f, r, j, k);
  }
}
}  // namespace

void saveResult(std::ostream& out, const RealizationResult& r) {
  Save save{out};
  transfer(save, r);
}

RealizationResult loadResult(std::istream& in) {
  RealizationResult r;
  Load load{in};
  transfer(load, r);
  return r;
}

}  // namespace sgf
