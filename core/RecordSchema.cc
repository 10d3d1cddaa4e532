#include "RecordSchema.h"

#include <cmath>
#include <limits>
#include <map>
#include <type_traits>

namespace sgf {

namespace {

using Type = FieldType;
using Record = RealizationResult;

template <class M>
FieldValue valueOf(const M& member) {
  if constexpr (std::is_same_v<M, std::string>) return member;
  else return static_cast<double>(member);
}

// A missing column of an older store reads as NaN: a flag then reads as false.
template <class M>
void assign(M& member, const FieldValue& v) {
  if constexpr (std::is_same_v<M, std::string>) {
    member = std::get<std::string>(v);
  } else {
    const double x = std::get<double>(v);
    if constexpr (std::is_same_v<M, bool>) member = !std::isnan(x) && x != 0;
    else member = static_cast<M>(x);
  }
}

// The table's lines. `M` maps a realization, a test or a cycle to the field's member (any constness):
// a captureless lambda, so that its get and set are plain functions.
template <class M>
RecordField ofRealization(const char* path, Type type, const char* units, const char* description, M) {
  RecordField f{path, type, FieldShape::Task, units, description};
  f.get = [](const Record& r, std::size_t, std::size_t) { return valueOf(M{}(r)); };
  f.set = [](Record& r, std::size_t, std::size_t, const FieldValue& v) { assign(M{}(r), v); };
  return f;
}

template <class M>
RecordField ofRow(const char* path, FieldShape shape, const char* units, const char* description, M) {
  RecordField f{path, Type::F64, shape, units, description};
  f.getRow = [](const Record& r) -> std::vector<double> { return M{}(r); };
  f.setRow = [](Record& r, const std::vector<double>& v) { M{}(r) = v; };
  return f;
}

template <class M>
RecordField ofTest(const char* path, Type type, const char* units, const char* description, M) {
  RecordField f{path, type, FieldShape::Tests, units, description};
  f.get = [](const Record& r, std::size_t j, std::size_t) { return valueOf(M{}(r.tests[j])); };
  f.set = [](Record& r, std::size_t j, std::size_t, const FieldValue& v) { assign(M{}(r.tests[j]), v); };
  return f;
}

template <class M>
RecordField ofCycle(const char* path, const char* units, const char* description, M) {
  RecordField f{path, Type::F64, FieldShape::Cycles, units, description};
  f.get = [](const Record& r, std::size_t j, std::size_t k) { return valueOf(M{}(r.tests[j].result.cycles[k])); };
  f.set = [](Record& r, std::size_t j, std::size_t k, const FieldValue& v) {
    std::vector<CycleRecord>& c = r.tests[j].result.cycles;
    if (c.size() <= k) c.resize(k + 1);
    assign(M{}(c[k]), v);
  };
  return f;
}

// A field the store derives itself (no get) and never reads back (no set).
RecordField derived(const char* path, Type type, FieldShape shape, const char* units, const char* description) {
  RecordField f{path, type, shape, units, description};
  f.exact = false;
  return f;
}

// A count of a list the record holds, written for readers of the file and not read back.
template <class N>
RecordField countOf(const char* path, FieldShape shape, const char* units, const char* description, N) {
  RecordField f{path, Type::I32, shape, units, description};
  f.get = [](const Record& r, std::size_t j, std::size_t) { return FieldValue(static_cast<double>(N{}(r, j))); };
  f.exact = false;
  return f;
}

std::vector<double> repairFlags(const Record& r) {
  std::vector<double> flags;
  const auto mark = [&](const std::vector<std::size_t>& sieves, int bit) {
    for (std::size_t s : sieves) {
      if (flags.size() <= s) flags.resize(s + 1, 0);
      flags[s] = static_cast<double>(static_cast<int>(flags[s]) | bit);
    }
  };
  mark(r.repairs.clampedBelow, 1);
  mark(r.repairs.clampedAbove, 2);
  mark(r.repairs.raised, 4);
  return flags;
}

void setRepairFlags(Record& r, const std::vector<double>& flags) {
  for (std::size_t s = 0; s < flags.size(); ++s) {
    const auto f = static_cast<unsigned>(flags[s]);
    if (f & 1) r.repairs.clampedBelow.push_back(s);
    if (f & 2) r.repairs.clampedAbove.push_back(s);
    if (f & 4) r.repairs.raised.push_back(s);
  }
}

std::vector<RecordField> table() {
  using enum FieldType;
  using enum FieldShape;
  std::vector<RecordField> v = {
      // The task's own cells.
      ofRealization("/tasks/wall_seconds", F64, "s", "wall time of the task (all its attempts)", [](auto& r) -> auto& { return r.wallSeconds; }),
      ofRealization("/tasks/steps", U64, "steps", "DEM steps of the task", [](auto& r) -> auto& { return r.steps; }),
      derived("/tasks/tests_run", I32, Task, "-", "tests the task ran (CSAs in order)"),
      ofRow("/tasks/parameters", Parameters, "-", "the task's parameter point, in the units of its keys (attribute parameter_names)", [](auto& r) -> auto& { return r.parameters; }),
      // The sample.
      ofRealization("/sample/particles", I64, "-", "particle count N", [](auto& r) -> auto& { return r.particles; }),
      ofRealization("/sample/scale_factor", F64, "-", "size scale s of fixed_cell_and_count, else 1", [](auto& r) -> auto& { return r.scaleFactor; }),
      ofRealization("/sample/cloud_edge", F64, "m", "edge of the gas-like cloud's periodic cube", [](auto& r) -> auto& { return r.cloudEdge; }),
      ofRow("/sample/target_percent_finer", Sieves, "%", "the perturbed, repaired target curve of the sample", [](auto& r) -> auto& { return r.targetPercentFiner; }),
      ofRow("/sample/percent_finer_mass", Sieves, "%", "generated percent finer by mass at each sieve", [](auto& r) -> auto& { return r.byMass.percentFiner; }),
      ofRow("/sample/percent_finer_number", Sieves, "%", "generated percent finer by number at each sieve", [](auto& r) -> auto& { return r.byNumber.percentFiner; }),
      ofRealization("/sample/d10_mass", F64, "m", "D10 by mass of the drawn sizes (before the scale factor)", [](auto& r) -> auto& { return r.byMass.d10; }),
      ofRealization("/sample/d30_mass", F64, "m", "D30 by mass", [](auto& r) -> auto& { return r.byMass.d30; }),
      ofRealization("/sample/d50_mass", F64, "m", "D50 by mass", [](auto& r) -> auto& { return r.byMass.d50; }),
      ofRealization("/sample/d60_mass", F64, "m", "D60 by mass", [](auto& r) -> auto& { return r.byMass.d60; }),
      ofRealization("/sample/cu_mass", F64, "-", "Cu = D60/D10 by mass", [](auto& r) -> auto& { return r.byMass.cu; }),
      ofRealization("/sample/cc_mass", F64, "-", "Cc = D30^2/(D10 D60) by mass", [](auto& r) -> auto& { return r.byMass.cc; }),
      ofRealization("/sample/fines_mass", F64, "%", "fines content by mass", [](auto& r) -> auto& { return r.byMass.fines; }),
      ofRealization("/sample/d10_number", F64, "m", "D10 by number", [](auto& r) -> auto& { return r.byNumber.d10; }),
      ofRealization("/sample/d30_number", F64, "m", "D30 by number", [](auto& r) -> auto& { return r.byNumber.d30; }),
      ofRealization("/sample/d50_number", F64, "m", "D50 by number", [](auto& r) -> auto& { return r.byNumber.d50; }),
      ofRealization("/sample/d60_number", F64, "m", "D60 by number", [](auto& r) -> auto& { return r.byNumber.d60; }),
      ofRealization("/sample/cu_number", F64, "-", "Cu by number", [](auto& r) -> auto& { return r.byNumber.cu; }),
      ofRealization("/sample/cc_number", F64, "-", "Cc by number", [](auto& r) -> auto& { return r.byNumber.cc; }),
      ofRealization("/sample/fines_number", F64, "%", "fines content by number", [](auto& r) -> auto& { return r.byNumber.fines; }),
      {"/sample/repair_flags", U8, Sieves, "-", "PSD repairs per sieve: 1 clamped below, 2 clamped above, 4 raised", nullptr, nullptr, repairFlags, setRepairFlags, false},
      countOf("/sample/repairs_clamped_below", Task, "-", "sieves clamped to 0 %", [](const Record& r, std::size_t) { return r.repairs.clampedBelow.size(); }),
      countOf("/sample/repairs_clamped_above", Task, "-", "sieves clamped to 100 %", [](const Record& r, std::size_t) { return r.repairs.clampedAbove.size(); }),
      countOf("/sample/repairs_raised", Task, "-", "sieves raised to the running maximum", [](const Record& r, std::size_t) { return r.repairs.raised.size(); }),
      // The consolidation.
      ofRealization("/consolidation/void_ratio", F64, "-", "void ratio e the tests start from", [](auto& r) -> auto& { return r.consolidation.voidRatio; }),
      ofRealization("/consolidation/pressure", F64, "Pa", "mean stress p the tests start from", [](auto& r) -> auto& { return r.consolidation.pressure; }),
      ofRealization("/consolidation/friction_at_target_deg", F64, "degree", "friction at which e <= e0 was reached", [](auto& r) -> auto& { return r.consolidation.frictionAtTargetDeg; }),
      ofRealization("/consolidation/void_ratio_initial", F64, "-", "e after the isotropic compression at the initial friction", [](auto& r) -> auto& { return r.consolidation.voidRatioInitial; }),
      ofRealization("/consolidation/unbalanced", F64, "-", "unbalanced-force ratio at the end", [](auto& r) -> auto& { return r.consolidation.unbalanced; }),
      ofRealization("/consolidation/friction_steps", I32, "-", "friction reductions", [](auto& r) -> auto& { return r.consolidation.frictionSteps; }),
      ofRealization("/consolidation/re_servoed", I8, "-", "1 when the calibrated swap needed a re-servo to sigma0", [](auto& r) -> auto& { return r.consolidation.reServoed; }),
      ofRealization("/consolidation/steps", U64, "steps", "DEM steps of the consolidation", [](auto& r) -> auto& { return r.consolidation.steps; }),
      ofRealization("/consolidation/coordination", F64, "-", "coordination number Z the tests start from", [](auto& r) -> auto& { return r.consolidation.coordination; }),
      ofRealization("/consolidation/void_ratio_before", F64, "-", "e of the sample as it came (cloud or imported packing)", [](auto& r) -> auto& { return r.consolidation.voidRatioBefore; }),
      ofRealization("/consolidation/pressure_before", F64, "Pa", "p of the sample as it came, zero contact history", [](auto& r) -> auto& { return r.consolidation.pressureBefore; }),
      ofRealization("/consolidation/coordination_before", F64, "-", "Z of the sample as it came", [](auto& r) -> auto& { return r.consolidation.coordinationBefore; }),
      ofRealization("/consolidation/as_is", I8, "-", "1: an imported packing kept as it is (consolidation.mode: as_is)", [](auto& r) -> auto& { return r.consolidation.asIs; }),
      // The tests.
      ofTest("/tests/amplitude", F64, "-", "CSA (strain control) or CSR (stress control) asked for", [](auto& t) -> auto& { return t.amplitude; }),
      ofTest("/tests/frequency", F64, "Hz", "loading frequency after time scaling", [](auto& t) -> auto& { return t.frequency; }),
      ofTest("/tests/density", F64, "kg/m^3", "grain density of the test after time scaling", [](auto& t) -> auto& { return t.density; }),
      ofTest("/tests/nu", F64, "cycles", "criterion (a) delta_N <= delta_f: N_U when met, cycles run when censored", [](auto& t) -> auto& { return t.result.byDegradation.cycles; }),
      ofTest("/tests/nu_met", I8, "-", "1 when criterion (a) was met", [](auto& t) -> auto& { return t.result.byDegradation.met; }),
      ofTest("/tests/nu_p", F64, "cycles", "criterion (b) p <= ratio p0: N_U_p when met, cycles run when censored", [](auto& t) -> auto& { return t.result.byPressure.cycles; }),
      ofTest("/tests/nu_p_met", I8, "-", "1 when criterion (b) was met", [](auto& t) -> auto& { return t.result.byPressure.met; }),
      ofTest("/tests/nu_strain", F64, "cycles", "criterion (a') of stress control: double-amplitude strain", [](auto& t) -> auto& { return t.result.byStrain.cycles; }),
      ofTest("/tests/nu_strain_met", I8, "-", "1 when criterion (a') was met", [](auto& t) -> auto& { return t.result.byStrain.met; }),
      derived("/tests/outcome", I8, Tests, "-", "0 pending, 1 liquefied, 2 censored, 3 failed (written last)"),
      {"/tests/control", I8, Tests, "-", "0 strain control, 1 stress control",
       [](const Record& r, std::size_t j, std::size_t) { return FieldValue(r.tests[j].result.control == CyclicControl::Stress ? 1.0 : 0.0); },
       [](Record& r, std::size_t j, std::size_t, const FieldValue& v) {
         r.tests[j].result.control = std::get<double>(v) != 0 ? CyclicControl::Stress : CyclicControl::Strain;
       }},
      ofTest("/tests/csr", F64, "-", "CSR = q_max,1/sigma0", [](auto& t) -> auto& { return t.result.csr; }),
      ofTest("/tests/csa", F64, "-", "half the first cycle's double-amplitude axial strain", [](auto& t) -> auto& { return t.result.csa; }),
      ofTest("/tests/p0", F64, "Pa", "mean stress at the start of the test", [](auto& t) -> auto& { return t.result.p0; }),
      ofTest("/tests/void_ratio", F64, "-", "void ratio of the test (constant volume)", [](auto& t) -> auto& { return t.result.voidRatio; }),
      ofTest("/tests/inertial_number", F64, "-", "inertial number at p0 and the peak strain rate", [](auto& t) -> auto& { return t.result.inertialNumber; }),
      ofTest("/tests/inertial_number_max", F64, "-", "largest inertial number before criterion (b)", [](auto& t) -> auto& { return t.result.inertialNumberMax; }),
      ofTest("/tests/volume_drift", F64, "-", "|V/V0 - 1| at the end", [](auto& t) -> auto& { return t.result.volumeDrift; }),
      ofTest("/tests/steps", U64, "steps", "DEM steps of the test", [](auto& t) -> auto& { return t.result.steps; }),
      ofTest("/tests/wall_seconds", F64, "s", "wall time of the test", [](auto& t) -> auto& { return t.result.wallSeconds; }),
      {"/tests/stop_reason", I8, Tests, "-", "0 none, 1 both criteria, 2 after first criterion, 3 cycle cap, 4 other",
       [](const Record& r, std::size_t j, std::size_t) { return FieldValue(static_cast<double>(stopReasonCode(r.tests[j].result.stopReason))); },
       [](Record& r, std::size_t j, std::size_t, const FieldValue& v) {
         r.tests[j].result.stopReason = stopReasonText(static_cast<StopReason>(static_cast<int>(std::get<double>(v))));
       },
       nullptr, nullptr, false},
      derived("/tests/cycles_run", I32, Tests, "cycles", "completed cycles recorded in /cycles"),
      countOf("/tests/warnings", Tests, "-", "number of warnings of the test", [](const Record& r, std::size_t j) { return r.tests[j].result.warnings.size(); }),
      ofTest("/tests/failure", Text, "-", "why the test failed (empty unless failed)", [](auto& t) -> auto& { return t.failure; }),
      {"/tests/warning", Text, Tests, "-", "the test's first warning",
       [](const Record& r, std::size_t j, std::size_t) {
         const std::vector<std::string>& w = r.tests[j].result.warnings;
         return FieldValue(w.empty() ? std::string() : w.front());
       },
       [](Record& r, std::size_t j, std::size_t, const FieldValue& v) {
         if (!std::get<std::string>(v).empty()) r.tests[j].result.warnings.push_back(std::get<std::string>(v));
       },
       nullptr, nullptr, false},
      // The cycles.
      ofCycle("/cycles/q_max", "Pa", "compression peak of the deviator stress in each cycle", [](auto& c) -> auto& { return c.qMax; }),
      ofCycle("/cycles/q_min", "Pa", "extension peak of the deviator stress", [](auto& c) -> auto& { return c.qMin; }),
      ofCycle("/cycles/p_at_qmax", "Pa", "mean stress at q_max", [](auto& c) -> auto& { return c.pAtQMax; }),
      ofCycle("/cycles/p_at_qmin", "Pa", "mean stress at q_min", [](auto& c) -> auto& { return c.pAtQMin; }),
      ofCycle("/cycles/p_end", "Pa", "mean stress at the end of the cycle", [](auto& c) -> auto& { return c.pEnd; }),
      ofCycle("/cycles/strain_max", "-", "largest axial strain of the cycle (compression positive)", [](auto& c) -> auto& { return c.strainMax; }),
      ofCycle("/cycles/strain_min", "-", "smallest axial strain of the cycle", [](auto& c) -> auto& { return c.strainMin; }),
      // delta_N is kept beside the cycles, one per cycle (CyclicTestResult::delta).
      {"/cycles/delta", F64, Cycles, "-", "delta_N = q_max,N/q_max,1",
       [](const Record& r, std::size_t j, std::size_t k) {
         const std::vector<double>& d = r.tests[j].result.delta;
         return FieldValue(k < d.size() ? d[k] : std::numeric_limits<double>::quiet_NaN());
       },
       [](Record& r, std::size_t j, std::size_t k, const FieldValue& v) {
         std::vector<double>& d = r.tests[j].result.delta;
         if (d.size() <= k) d.resize(k + 1, std::numeric_limits<double>::quiet_NaN());
         d[k] = std::get<double>(v);
       }},
  };
  return v;
}

}  // namespace

const std::vector<RecordField>& recordFields() {
  static const std::vector<RecordField> fields = table();
  return fields;
}

const RecordField* recordField(const std::string& path) {
  static const std::map<std::string, const RecordField*> index = [] {
    std::map<std::string, const RecordField*> m;
    for (const RecordField& f : recordFields()) m[f.path] = &f;
    return m;
  }();
  const auto it = index.find(path);
  return it == index.end() ? nullptr : it->second;
}

StopReason stopReasonCode(const std::string& reason) {
  if (reason.empty()) return StopReason::None;
  if (reason == "both criteria") return StopReason::BothCriteria;
  if (reason == "after first criterion") return StopReason::AfterFirstCriterion;
  if (reason == "cycle cap") return StopReason::CycleCap;
  return StopReason::Other;
}

std::string stopReasonText(StopReason code) {
  switch (code) {
    case StopReason::None: return "";
    case StopReason::BothCriteria: return "both criteria";
    case StopReason::AfterFirstCriterion: return "after first criterion";
    case StopReason::CycleCap: return "cycle cap";
    case StopReason::Other: return "other";
  }
  return "other";
}

}  // namespace sgf
