#include "SeismicStudy.h"

#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "Error.h"
#include "Gnuplot.h"
#include "GroundMotion.h"
#include "MonopileModel.h"
#include "NumberText.h"
#include "Statistics.h"

#ifndef SGF_TURBINES_DIR
#define SGF_TURBINES_DIR ""
#endif

namespace sgf {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kG = 9.80665;

std::string num(double x, int precision = 4) { return std::isfinite(x) ? significant(x, precision) : "nan"; }

std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << x;
  return os.str();
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : std::string(w - s.size(), ' ') + s; }

std::string runName(const SeismicCase& c, const SeismicTask& t) {
  switch (t.kind) {
    case RunKind::NonDegrading: return "nondegrading";
    case RunKind::Baseline: return "baseline";
    case RunKind::Realization: return "r" + std::to_string(c.members[t.member].realization);
  }
  return "?";
}

}  // namespace

std::vector<std::string> builtinTurbineDirs() {
  std::vector<std::string> dirs;
  if (std::string(SGF_TURBINES_DIR).size() > 0) dirs.push_back(SGF_TURBINES_DIR);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / "turbines").string());
  return dirs;
}

// ---- the case ---------------------------------------------------------------------------------------------

SeismicCase::SeismicCase(SeismicSpec s)
    : spec(std::move(s)),
      system(buildMonopileModel(spec.turbine, spec.soil, spec.structure), spec.structure) {
  for (const EventSpec& e : spec.events) {
    records.push_back(eventRecord(e));
    motions.push_back(supportMotion(system, records.back(), spec.soil, spec.turbine, spec.numerics.tail));
  }
  members = spec.ensemble.members;
  if (spec.degradation.realizations > 0 && members.size() > static_cast<std::size_t>(spec.degradation.realizations))
    members.resize(static_cast<std::size_t>(spec.degradation.realizations));
  SeismicEnsemble used = spec.ensemble;
  used.members = members;
  baseline = used.mean();
  for (std::size_t e = 0; e < spec.events.size(); ++e) {
    tasks.push_back({e, RunKind::NonDegrading, 0});
    tasks.push_back({e, RunKind::Baseline, 0});
    for (std::size_t m = 0; m < members.size(); ++m) tasks.push_back({e, RunKind::Realization, m});
  }
}

DegradationParams SeismicCase::degradation(const SeismicTask& t) const {
  const FatigueParameterSet& p = t.kind == RunKind::Realization ? members[t.member] : baseline;
  DegradationParams d;
  d.enabled = t.kind != RunKind::NonDegrading;
  d.ks = p.ks, d.s1 = p.s1, d.theta = p.theta, d.deltaF = p.deltaF;
  d.csrThreshold = spec.degradation.csrThreshold;
  return d;
}

SeismicSimulationOptions SeismicCase::runOptions() const {
  SeismicSimulationOptions o;
  o.newmark.substeps = spec.numerics.substeps;
  o.newmark.tolerance = spec.numerics.tolerance;
  o.newmark.maxIterations = spec.numerics.maxIterations;
  o.newmark.maxHalvings = spec.numerics.maxHalvings;
  o.del.wohlerExponent = spec.analysis.wohlerExponent;
  o.del.equivalentCycles = spec.analysis.equivalentCycles;
  o.keepPeakHistory = true;
  return o;
}

std::string SeismicCase::label(const SeismicTask& t) const { return spec.events[t.event].name + "/" + runName(*this, t); }

double SeismicCase::cost(const SeismicTask& t) const {
  return static_cast<double>(motions[t.event].samples() * static_cast<std::size_t>(spec.numerics.substeps));
}

std::string SeismicCase::describe() const {
  std::ostringstream os;
  const MonopileModel& m = system.model();
  os << "sgf-mc seismic: " << spec.name << " (" << spec.sourcePath << "), turbine " << spec.turbine.name << " ("
     << spec.turbine.source << ")\n";
  os << describeModel(m, spec.soil);
  os << "foundation " << toString(spec.structure.foundation) << ", springs " << toString(spec.soil.spring)
     << ", API loading " << toString(spec.soil.loading) << ", radiation dashpots "
     << (spec.soil.radiationDamping ? "on" : "off") << ", geometric stiffness "
     << (spec.structure.gravityStiffness ? "on" : "off") << "\n";
  const ModalResult& modes = system.modes();
  os << "fore-aft modes (springs at initial stiffness):";
  for (std::size_t i = 0; i < std::min<std::size_t>(4, modes.frequencies.size()); ++i) os << " " << num(modes.frequencies[i]) << " Hz";
  if (spec.turbine.referenceFrequency) os << " (turbine file: " << num(*spec.turbine.referenceFrequency) << " Hz)";
  os << "\n";
  const RayleighDamping& r = system.rayleigh();
  os << "Rayleigh damping " << num(100 * r.ratio) << " % at modes " << r.modes[0] << " and " << r.modes[1] << " ("
     << num(r.frequencies[0]) << " and " << num(r.frequencies[1]) << " Hz): a0 = " << num(r.a0) << " 1/s, a1 = " << num(r.a1)
     << " s\n";
  for (std::size_t e = 0; e < spec.events.size(); ++e) {
    const EventSpec& ev = spec.events[e];
    const AccelerationRecord& rec = records[e];
    os << "event " << ev.name << ": "
       << (ev.kind == EventKind::Synthetic ? "synthetic " + ev.preset + " (seed " + std::to_string(ev.seed) + ")"
                                           : "AT2 " + ev.file)
       << ", " << num(rec.duration()) << " s at dt " << num(rec.dt) << " s, PGA " << num(rec.pga() / kG) << " g, "
       << motions[e].samples() << " samples; motion at " << motions[e].channels() << " depths "
       << (spec.soil.siteResponse ? "(site response" : "(uniform");
    // Free-field peak acceleration at the mudline (channel 0) from the velocity's differences.
    const SupportMotion& mo = motions[e];
    double peak = 0;
    for (Eigen::Index k = 1; k < mo.velocity.cols(); ++k)
      peak = std::max(peak, std::abs(mo.velocity(0, k) - mo.velocity(0, k - 1)) / mo.dt);
    os << ", mudline PGA about " << num(peak / kG, 3) << " g)\n";
  }
  const SeismicEnsemble& en = spec.ensemble;
  os << "ensemble " << en.path << ": cov " << num(en.cov) << ", theta at CSA " << num(en.csaPercent) << " %; "
     << members.size() << " realizations used";
  if (members.size() < en.members.size()) os << " of " << en.members.size();
  os << ", " << en.skippedNan << " rows skipped (nan ks, s1 or theta), " << en.otherCov << " rows of other COV levels\n";
  os << "baseline (ensemble mean): ks " << num(baseline.ks) << ", S1 " << num(baseline.s1) << ", theta " << num(baseline.theta)
     << ", delta_f " << num(baseline.deltaF) << "; CSR threshold " << num(spec.degradation.csrThreshold) << "\n";
  os << tasks.size() << " runs (" << spec.events.size() << (spec.events.size() == 1 ? " event" : " events")
     << " x (non-degrading + baseline + " << members.size() << " realizations))\n";
  return os.str();
}

TaskOutcome runTask(const SeismicCase& c, const SeismicTask& t) {
  TaskOutcome o;
  try {
    SeismicSimulation run(c.system, c.motions[t.event], c.degradation(t), c.runOptions());
    while (!run.advance(1u << 20)) {
    }
    o.result = run.result();
    o.ok = true;
  } catch (const Error& e) {
    o.failure = e.what();
  }
  return o;
}

// ---- reduction --------------------------------------------------------------------------------------------

StatLine statLine(const std::vector<double>& x) {
  StatLine s;
  s.n = x.size();
  if (x.empty()) {
    s.mean = s.cov = s.min = s.max = kNaN;
    return s;
  }
  s.mean = gsl_stats_mean(x.data(), 1, x.size());
  s.cov = x.size() > 1 ? gsl_stats_sd_m(x.data(), 1, x.size(), s.mean) / s.mean : kNaN;
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

EventReduction reduceEvent(const SeismicCase& c, std::size_t event, const std::vector<TaskOutcome>& outcomes) {
  EventReduction r;
  r.event = c.spec.events[event].name;
  std::vector<const SeismicSimulationResult*> ok;
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const SeismicTask& t = c.tasks[i];
    if (t.event != event) continue;
    const TaskOutcome& o = outcomes[i];
    if (!o.ok) {
      r.failures.push_back(c.label(t) + ": " + o.failure);
      continue;
    }
    if (t.kind == RunKind::NonDegrading) r.reference = o.result, r.referenceOk = true;
    else if (t.kind == RunKind::Baseline) r.baseline = o.result, r.baselineOk = true;
    else {
      r.okMembers.push_back(t.member);
      ok.push_back(&o.result);
    }
  }
  std::vector<double> peak, del, norm, ratio, elev, minDelta;
  for (const SeismicSimulationResult* x : ok) {
    minDelta.push_back(x->minDelta);
    peak.push_back(x->peakMoment);
    del.push_back(x->del);
    elev.push_back(x->peakElevation);
    if (r.referenceOk && r.reference.del > 0) norm.push_back(x->del / r.reference.del);
    if (r.referenceOk && r.reference.peakMoment > 0) ratio.push_back(x->peakMoment / r.reference.peakMoment);
  }
  r.peak = statLine(peak), r.del = statLine(del), r.delNorm = statLine(norm), r.peakRatio = statLine(ratio);
  r.elevation = statLine(elev);
  r.minDelta = statLine(minDelta);
  r.delNormValues = norm;
  const SeismicSimulationResult* any = r.referenceOk ? &r.reference : r.baselineOk ? &r.baseline : ok.empty() ? nullptr : ok[0];
  if (any) {
    r.elevations = any->elevation;
    const std::size_t nodes = r.elevations.size();
    r.bands.assign(c.spec.analysis.percentiles.size(), std::vector<double>(nodes, kNaN));
    r.bandMean.assign(nodes, kNaN);
    for (std::size_t j = 0; j < nodes && !ok.empty(); ++j) {
      std::vector<double> v;
      for (const SeismicSimulationResult* x : ok) v.push_back(x->envelope[j]);
      for (std::size_t p = 0; p < c.spec.analysis.percentiles.size(); ++p)
        r.bands[p][j] = quantile(v, c.spec.analysis.percentiles[p] / 100.0);
      r.bandMean[j] = gsl_stats_mean(v.data(), 1, v.size());
    }
  }
  return r;
}

std::string summaryTable(const SeismicCase& c, const std::vector<EventReduction>& events) {
  std::ostringstream os;
  const auto row = [&](const std::string& name, const std::string& peak, const std::string& z, const std::string& del,
                       const std::string& norm, const std::string& delta) {
    os << "  " << std::left << std::setw(26) << name << std::right << pad(peak, 12) << pad(z, 9) << pad(del, 11)
       << pad(norm, 10) << pad(delta, 11) << "\n";
  };
  for (std::size_t e = 0; e < events.size(); ++e) {
    const EventReduction& r = events[e];
    const EventSpec& ev = c.spec.events[e];
    const std::size_t total = c.members.size();
    os << "\nevent " << ev.name << " (" << num(c.records[e].duration()) << " s, PGA " << num(c.records[e].pga() / kG)
       << " g): " << r.okMembers.size() << " of " << total << " realizations done";
    if (!r.failures.empty()) os << ", " << r.failures.size() << " runs FAILED";
    os << "\n";
    row("", "peak M", "at z", "DEL", "DEL_norm", "min delta");
    row("", "[MN m]", "[m]", "[MN m]", "[-]", "[-]");
    const auto run = [&](const std::string& name, bool ok, const SeismicSimulationResult& x) {
      if (!ok) {
        row(name, "FAILED", "", "", "", "");
        return;
      }
      const double norm = r.referenceOk && r.reference.del > 0 ? x.del / r.reference.del : kNaN;
      row(name, fixed(x.peakMoment / 1e6, 1), fixed(x.peakElevation, 1), fixed(x.del / 1e6, 3), fixed(norm, 3),
          fixed(x.minDelta, 3));
    };
    run("non-degrading", r.referenceOk, r.reference);
    run("ensemble mean (baseline)", r.baselineOk, r.baseline);
    if (!r.okMembers.empty()) {
      row("realizations: mean", fixed(r.peak.mean / 1e6, 1), fixed(r.elevation.mean, 1), fixed(r.del.mean / 1e6, 3),
          fixed(r.delNorm.mean, 3), fixed(r.minDelta.mean, 3));
      row("              COV", fixed(r.peak.cov, 3), "", fixed(r.del.cov, 3), fixed(r.delNorm.cov, 3), fixed(r.minDelta.cov, 3));
      row("              min", fixed(r.peak.min / 1e6, 1), fixed(r.elevation.min, 1), fixed(r.del.min / 1e6, 3),
          fixed(r.delNorm.min, 3), fixed(r.minDelta.min, 3));
      row("              max", fixed(r.peak.max / 1e6, 1), fixed(r.elevation.max, 1), fixed(r.del.max / 1e6, 3),
          fixed(r.delNorm.max, 3), fixed(r.minDelta.max, 3));
      if (r.referenceOk)
        os << "  peak moment vs non-degrading: " << fixed(100 * (r.peakRatio.mean - 1), 1) << " % on average (range "
           << fixed(100 * (r.peakRatio.min - 1), 1) << " to " << fixed(100 * (r.peakRatio.max - 1), 1) << " %)\n";
    }
    for (const std::string& f : r.failures) os << "  FAILED " << f << "\n";
  }
  return os.str();
}

// ---- files and plots ------------------------------------------------------------------------------------

namespace {

void check(std::ofstream& f, const std::string& path) {
  if (!f) throw Error(ErrorKind::Runtime, "cannot write " + path);
}

// Writes DIR/STEM.gp and runs gnuplot on it; "" on success, else why.
std::string gnuplot(const std::string& dir, const std::string& stem, const std::string& script) {
  const std::string gp = dir + "/" + stem + ".gp";
  {
    std::ofstream f(gp);
    check(f, gp);
    f << script;
  }
  return runGnuplotScript(dir, stem + ".gp");
}

const char* kHeader = "set terminal pngcairo size 1100,800 font ',11'\nset grid\nset datafile separator ','\n";

}  // namespace

std::vector<std::string> writeSeismicOutputs(const SeismicCase& c, const std::vector<TaskOutcome>& outcomes,
                                             const std::vector<EventReduction>& events, const std::string& dir,
                                             std::string& plotMessage) {
  std::vector<std::string> files;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::Runtime, "cannot create the output folder " + dir + ": " + ec.message());
  const auto open = [&](const std::string& path) {
    std::ofstream f(path);
    check(f, path);
    f << std::setprecision(10);
    files.push_back(path);
    return f;
  };

  {  // Every run.
    std::ofstream f = open(dir + "/runs.csv");
    f << "event,run,realization,ks,s1,theta,delta_f,status,peak_moment_Nm,peak_elevation_m,del_Nm,del_norm,min_delta,"
         "max_damage,max_top_displacement_m,max_mudline_deflection_m,samples,steps,newton_iterations,"
         "substepped_samples,deepest_halving,wall_s,failure\n";
    for (std::size_t i = 0; i < c.tasks.size(); ++i) {
      const SeismicTask& t = c.tasks[i];
      const TaskOutcome& o = outcomes[i];
      const FatigueParameterSet& p = t.kind == RunKind::Realization ? c.members[t.member] : c.baseline;
      const EventReduction& ev = events[t.event];
      const double norm = o.ok && ev.referenceOk && ev.reference.del > 0 ? o.result.del / ev.reference.del : kNaN;
      std::string why = o.failure;
      std::replace(why.begin(), why.end(), ',', ';');
      std::replace(why.begin(), why.end(), '\n', ' ');
      const SeismicSimulationResult& r = o.result;
      f << c.spec.events[t.event].name << ',' << runName(c, t) << ','
        << (t.kind == RunKind::Realization ? std::to_string(p.realization) : "") << ',' << p.ks << ',' << p.s1 << ','
        << p.theta << ',' << p.deltaF << ',' << (o.ok ? "done" : "failed") << ',';
      if (o.ok)
        f << r.peakMoment << ',' << r.peakElevation << ',' << r.del << ',' << num(norm, 10) << ',' << r.minDelta << ','
          << r.maxDamage << ',' << r.maxTopDisplacement << ',' << r.maxMudlineDeflection << ',' << r.samples << ','
          << r.steps << ',' << r.iterations << ',' << r.substeppedSamples << ',' << r.deepestHalving << ','
          << r.wallSeconds << ",\n";
      else
        f << ",,,,,,,,,,,,,," << why << "\n";
    }
  }
  {
    std::ofstream f = open(dir + "/summary.txt");
    f << c.describe() << summaryTable(c, events);
  }

  const bool plots = c.spec.outputs.plots && !findOnPath("gnuplot").empty();
  if (c.spec.outputs.plots && !plots) plotMessage = "gnuplot not found on PATH: no PNGs (the CSV files are written)";
  const std::vector<double>& pct = c.spec.analysis.percentiles;
  for (std::size_t e = 0; e < events.size(); ++e) {
    const EventReduction& r = events[e];
    const std::string name = c.spec.events[e].name, sub = dir + "/" + name;
    fs::create_directories(sub, ec);
    if (ec) throw Error(ErrorKind::Runtime, "cannot create " + sub + ": " + ec.message());
    {  // Envelopes.
      std::ofstream f = open(sub + "/envelopes.csv");
      f << "elevation_m,nondegrading_Nm,baseline_Nm,mean_Nm";
      for (double p : pct) f << ",p" << num(p) << "_Nm";
      f << "\n";
      for (std::size_t j = 0; j < r.elevations.size(); ++j) {
        f << r.elevations[j] << ',' << (r.referenceOk ? num(r.reference.envelope[j], 10) : "nan") << ','
          << (r.baselineOk ? num(r.baseline.envelope[j], 10) : "nan") << ',' << num(r.bandMean[j], 10);
        for (std::size_t p = 0; p < pct.size(); ++p) f << ',' << num(r.bands[p][j], 10);
        f << "\n";
      }
    }
    {  // Springs at the end: damage and δ of the baseline, and the realizations' mean δ.
      std::ofstream f = open(sub + "/springs.csv");
      f << "depth_m,nondegrading_D,baseline_D,baseline_delta,realizations_mean_delta\n";
      const SeismicSimulationResult* ref = r.referenceOk ? &r.reference : r.baselineOk ? &r.baseline : nullptr;
      if (ref)
        for (std::size_t s = 0; s < ref->springDepth.size(); ++s) {
          double mean = 0;
          std::size_t n = 0;
          for (std::size_t i = 0; i < c.tasks.size(); ++i)
            if (c.tasks[i].event == e && c.tasks[i].kind == RunKind::Realization && outcomes[i].ok)
              mean += outcomes[i].result.springDelta[s], ++n;
          f << ref->springDepth[s] << ',' << (r.referenceOk ? num(r.reference.springDamage[s], 10) : "nan") << ','
            << (r.baselineOk ? num(r.baseline.springDamage[s], 10) : "nan") << ','
            << (r.baselineOk ? num(r.baseline.springDelta[s], 10) : "nan") << ',' << (n ? num(mean / n, 10) : "nan") << "\n";
        }
    }
    // DEL_norm histogram: Sturges' rule unless histogram_bins is given.
    std::vector<double> edges, counts;
    if (!r.delNormValues.empty()) {
      const double lo = *std::min_element(r.delNormValues.begin(), r.delNormValues.end());
      const double hi = *std::max_element(r.delNormValues.begin(), r.delNormValues.end());
      int bins = c.spec.analysis.histogramBins > 0
                     ? c.spec.analysis.histogramBins
                     : static_cast<int>(std::ceil(std::log2(static_cast<double>(r.delNormValues.size())))) + 1;
      double a = lo, b = hi;
      if (!(b > a)) a -= 0.005, b += 0.005, bins = 1;
      for (int k = 0; k <= bins; ++k) edges.push_back(a + (b - a) * k / bins);
      counts.assign(static_cast<std::size_t>(bins), 0.0);
      for (double v : r.delNormValues) {
        int k = static_cast<int>((v - a) / (b - a) * bins);
        counts[static_cast<std::size_t>(std::clamp(k, 0, bins - 1))] += 1;
      }
      std::ofstream f = open(sub + "/del_norm_histogram.csv");
      f << "bin_lo,bin_hi,count\n";
      for (int k = 0; k < bins; ++k) f << edges[k] << ',' << edges[k + 1] << ',' << counts[k] << "\n";
    }
    if (c.spec.outputs.histories) {
      const std::string hdir = sub + "/histories";
      fs::create_directories(hdir, ec);
      for (std::size_t i = 0; i < c.tasks.size(); ++i) {
        if (c.tasks[i].event != e || !outcomes[i].ok) continue;
        const SeismicSimulationResult& x = outcomes[i].result;
        const std::string stem = hdir + "/" + runName(c, c.tasks[i]);
        {
          std::ofstream f = open(stem + ".csv");
          f << "# bending moment at z = " << x.peakElevation << " m (the envelope's peak)\nt_s,moment_Nm\n";
          for (std::size_t k = 0; k < x.peakHistory.size(); ++k) f << k * x.dt << ',' << x.peakHistory[k] << "\n";
        }
        std::ofstream f = open(stem + "-cycles.csv");
        f << "range_Nm,mean_Nm,count\n";
        for (const RainflowCycle& cy : x.cycles) f << cy.range << ',' << cy.mean << ',' << cy.count << "\n";
      }
    }
    if (!plots || (!r.referenceOk && !r.baselineOk && r.okMembers.empty())) continue;
    {  // Envelope plot: the band between the lowest and highest percentile, the median, baseline, reference.
      std::ofstream poly = open(sub + "/envelope-band.csv");
      if (pct.size() >= 2 && !r.okMembers.empty()) {
        for (std::size_t j = 0; j < r.elevations.size(); ++j) poly << r.bands.front()[j] / 1e6 << ',' << r.elevations[j] << "\n";
        for (std::size_t j = r.elevations.size(); j-- > 0;) poly << r.bands.back()[j] / 1e6 << ',' << r.elevations[j] << "\n";
      }
      poly.close();
      std::ostringstream gp;
      gp << kHeader << "set output '" << name << "-envelopes.png'\n"
         << "set title 'Bending-moment envelope, event " << name << " (" << r.okMembers.size()
         << " realizations)'\nset xlabel 'max |M| [MN m]'\nset ylabel 'elevation z [m]'\nset key bottom right\n"
         << "set arrow from graph 0, first " << -c.spec.turbine.waterDepth << " to graph 1, first "
         << -c.spec.turbine.waterDepth << " nohead dt 2 lc rgb '#8b4513'\n"
         << "set label 'mudline' at graph 0.02, first " << -c.spec.turbine.waterDepth + 3 << "\n"
         << "set arrow from graph 0, first 0 to graph 1, first 0 nohead dt 3 lc rgb '#1e90ff'\n"
         << "plot ";
      bool first = true;
      const auto sep = [&] {
        if (!first) gp << ", \\\n     ";
        first = false;
      };
      if (pct.size() >= 2 && !r.okMembers.empty()) {
        sep();
        gp << "'" << name << "/envelope-band.csv' using 1:2 with filledcurves closed fc rgb '#b0c4de' fs solid 0.6 title 'p"
           << num(pct.front()) << "-p" << num(pct.back()) << " of realizations'";
      }
      const std::size_t median = static_cast<std::size_t>(
          std::min_element(pct.begin(), pct.end(), [](double a, double b) { return std::abs(a - 50) < std::abs(b - 50); }) -
          pct.begin());
      if (!r.okMembers.empty()) {
        sep();
        gp << "'" << name << "/envelopes.csv' using ($" << 5 + median << "/1e6):1 every ::1 with lines lw 2 lc rgb '#1f4e9c' title 'p"
           << num(pct[median]) << "'";
      }
      if (r.baselineOk) {
        sep();
        gp << "'" << name << "/envelopes.csv' using ($3/1e6):1 every ::1 with lines lw 2 dt 2 lc rgb '#2e8b57' title 'ensemble mean (baseline)'";
      }
      if (r.referenceOk) {
        sep();
        gp << "'" << name << "/envelopes.csv' using ($2/1e6):1 every ::1 with lines lw 2 lc rgb '#c0392b' title 'non-degrading'";
      }
      gp << "\n";
      const std::string why = gnuplot(dir, name + "-envelopes", gp.str());
      if (why.empty()) files.push_back(dir + "/" + name + "-envelopes.png");
      else plotMessage = why;
    }
    if (c.spec.outputs.histories && (r.referenceOk || r.baselineOk)) {
      std::ostringstream gp;
      gp << kHeader << "set output '" << name << "-peak-history.png'\nset datafile commentschars '#'\n"
         << "set title 'Bending moment at the envelope peak, event " << name << "'\nset xlabel 't [s]'\nset ylabel 'M [MN m]'\n"
         << "plot ";
      if (r.referenceOk)
        gp << "'" << name << "/histories/nondegrading.csv' using 1:($2/1e6) every ::1 with lines lw 1 lc rgb '#c0392b' title 'non-degrading (z = "
           << fixed(r.reference.peakElevation, 1) << " m)'" << (r.baselineOk ? ", \\\n     " : "");
      if (r.baselineOk)
        gp << "'" << name << "/histories/baseline.csv' using 1:($2/1e6) every ::1 with lines lw 1 lc rgb '#2e8b57' title 'ensemble mean (z = "
           << fixed(r.baseline.peakElevation, 1) << " m)'";
      gp << "\n";
      const std::string why = gnuplot(dir, name + "-peak-history", gp.str());
      if (why.empty()) files.push_back(dir + "/" + name + "-peak-history.png");
      else plotMessage = why;
    }
  }
  if (plots) {  // DEL_norm histograms, one panel per event.
    std::ostringstream gp;
    gp << kHeader << "set output 'del_norm.png'\nset multiplot layout 1," << events.size()
       << " title 'DEL_{norm} = DEL / DEL(non-degrading)'\nset style fill solid 0.6 border -1\nset ylabel 'realizations'\n"
       << "set xlabel 'DEL_{norm}'\nset yrange [0:*]\n";
    bool any = false;
    for (const EventReduction& r : events) {
      gp << "set title 'event " << r.event << "'\n";
      if (r.delNormValues.empty()) {
        gp << "set label 1 'no data' at graph 0.4, graph 0.5\nplot [0:1][0:1] NaN notitle\nunset label 1\n";
        continue;
      }
      any = true;
      gp << "plot '" << r.event << "/del_norm_histogram.csv' using (($1+$2)/2):3:($2-$1) every ::1 with boxes lc rgb '#4682b4' notitle\n";
    }
    gp << "unset multiplot\n";
    if (any) {
      const std::string why = gnuplot(dir, "del_norm", gp.str());
      if (why.empty()) files.push_back(dir + "/del_norm.png");
      else plotMessage = why;
    }
  }
  return files;
}

}  // namespace sgf
