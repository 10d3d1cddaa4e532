#pragma once
// A campaign file (YAML, `schema: 1`) turned into an immutable, validated spec. The spec holds SI
// units (m, s, kg, Pa; angles in degrees like ContactParams, strain amplitudes as fractions); the
// YAML keys carry friendlier units in their names (sigma0_kPa, csa_percent, d_fines_mm, ...).
// Every key, its default, unit and accepted range: io/campaign-reference.md.
//
// loadCampaign() reads, never writes: bad input throws sgf::Error(BadInput) with a one-line message
//   FILE:LINE:COL: key.path: what is wrong; accepted: ...[; did you mean 'x'?]
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "Consolidation.h"
#include "CundallStrack.h"
#include "CyclicTriaxialTest.h"
#include "Engine.h"
#include "PackingText.h"
#include "ParticleSizeDistribution.h"
#include "SampleGenerator.h"
#include "TestOutcome.h"

namespace sgf {

// Below kMinParticles a periodic sample has too few grains to carry load through a contact network; below
// kRepresentativeParticles it is accepted with a warning (in check's plan, the triaxial JSON and every test
// record of the store): below it the scatter of N_U between samples exceeds 25 %, and the 3000-particle
// RVE of the paper is itself 6–16 % above 8000 particles in N_U (jobs/examples/convergence-particles-report).
inline constexpr std::int64_t kMinParticles = 50;
inline constexpr std::int64_t kRepresentativeParticles = 1000;
inline constexpr std::int64_t kMaxParticles = 5'000'000;  // the sample generator's own cap
std::string representativenessWarning(double particles);  // "" at or above kRepresentativeParticles

inline constexpr int kCampaignSchemaVersion = 1;

// CellPolicy and SizeBasis are core's (SampleGenerator.h), StiffnessLaw and StiffnessCombination
// core's too (CundallStrack.h), and NuCriterion (TestOutcome.h): the spec speaks the engine's language
// where the engine has a word.
enum class CampaignType { Sweep, Morris, Calibrate, Convergence };  // a COV × realization grid, or parameter points
enum class TimeScaling { None, Frequency, Density };
enum class InertialAction { Warn, Fail };

/// A particle size distribution: sieve sizes and mass percent finer, fine to coarse.
struct MaterialSpec {
  std::string name;                       // e.g. "Ottawa F65"
  std::string source;                     // the file it was read from, or "inline"
  std::vector<double> sieveSize;          // d_i [m], strictly increasing
  std::vector<double> percentFiner;       // P_i [%], non-decreasing within [0, 100], last = 100
  double specificGravity = 2.65;          // G_s [-]
  std::optional<double> eMax, eMin;       // index void ratios [-], for reports
};

/// One level of the COV sweep: a number for every sieve, or one per sieve.
struct CovLevel {
  double value = 0;                       // the scalar COV, or the mean of the per-sieve values
  std::vector<double> perSieve;           // empty: `value` at every sieve

  /// The COV entering the random streams' seeds (core/README.md §6): `value`, which the loader
  /// keeps unique across levels.
  double seedKey() const { return value; }
  double at(std::size_t sieve) const { return perSieve.empty() ? value : perSieve[sieve]; }
  /// One value or one per sieve, as the PSD perturbation takes them.
  std::vector<double> values() const { return perSieve.empty() ? std::vector<double>{value} : perSieve; }
};

/// A packing of the user's own (sample.packing), read and checked when the campaign is loaded.
struct ImportedPacking {
  std::string path;                       // as resolved (relative to the campaign's folder)
  PackingFormat format = PackingFormat::Auto;  // the format used (detected under auto)
  bool detected = false;                  // the format came from the content, not sample.packing_format
  bool cellFromFile = true;               // false: from sample.packing_cell_mm
  std::size_t particles = 0;
  Mat3 cell = Mat3::Identity();           // H [m]
  double voidRatio = 0;                   // e of the file, overlaps ignored [-]
  double d50 = 0;                         // mass median diameter [m]
  double minRadius = 0, meanParticleVolume = 0;  // [m], [m³]
  double maxOverlap = 0;                  // largest overlap / smaller radius [-]
  std::size_t wrapped = 0;                // centres wrapped into the cell
  std::string fingerprint;                // of the file's bytes (packingFingerprint)
};

/// Above this largest overlap (of the smaller radius) an imported packing is refused: the grains'
/// stored elastic energy would blow the sample apart at the first step.
inline constexpr double kMaxImportedOverlap = 0.05;

struct SamplingSpec {
  std::vector<CovLevel> cov;
  std::int64_t realizations = 10;         // per COV level: the largest, when levels have their own counts
  std::vector<std::int64_t> realizationsPerLevel;  // empty: `realizations` at every level
  std::int64_t realizationsOf(std::size_t level) const {
    return realizationsPerLevel.empty() ? realizations : realizationsPerLevel[level];
  }
  std::int64_t particles = 3000;          // requested count (policies particles, fixed_cell_and_count)
  CellPolicy cellPolicy = CellPolicy::Particles;
  double cellSize = 4e-3;                 // [m] cube edge (policies fixed_cell, fixed_cell_and_count)
  SizeBasis drawing = SizeBasis::Mass;
  double dFines = 0.075e-3;               // [m] fines limit for the fines content
  double cloudSolidFraction = 0.3;        // solid fraction of the gas-like cloud before compression [-]
  double targetStandardError = 0;         // > 0: stop a level once sd/(√k·mean) of N_U ≤ this at every CSA
  std::int64_t minRealizations = 5;       // ... but not before this many (analysis/StoppingRule.h)
  std::vector<ImportedPacking> packings;  // sample.packing: realization r is packings[r mod size]; empty: generated
  std::optional<Mat3> packingCell;        // sample.packing_cell_mm [m], for YADE text without a cell header
};

struct ContactSpec {
  StiffnessLaw law = StiffnessLaw::PressureScaled;
  double k = 2e7;                         // [1/m] (k_i = 2·k·σ0·r_i²)
  double youngModulus = 2e8;              // [Pa] (k_i = 2·E·r_i)
  StiffnessCombination combination = StiffnessCombination::Series;
  double shearRatio = 0.2;                // υ = k_t/k_n [-]
  double frictionDeg = 15;                // μ [°]
  bool rolling = true;
  double alphaR = 3, etaR = 0.1;          // [-]
  bool twisting = false;
  double alphaTw = 1, etaTw = 0.1;        // [-]
  std::string lawName;                    // the named law file the values came from ("" = the campaign alone)
  std::string lawSource;                  // its path
  std::vector<std::string> overridden;    // keys the campaign set over the law file's values
};

enum class ConsolidationMode { Reconsolidate, AsIs };

struct ConsolidationSpec {
  ConsolidationMode mode = ConsolidationMode::Reconsolidate;  // as_is: an imported packing kept (sample.packing)
  std::int64_t restabiliseSteps = 100'000;  // as_is: at most this many constant-volume steps ...
  double restabiliseChange = 0.002;       // ... ending once p changes by less than this per 1000 steps [-] (0: never)
  double sigma0 = 1e5;                    // [Pa] isotropic confining pressure (also enters k_i)
  double e0 = 0.608;                      // target void ratio [-]
  double initialFrictionDeg = 30;         // [°] friction while compressing
  double frictionFactor = 0.7;            // tan μ multiplied by this per reduction ...
  double frictionStepDeg = 0;             // [°] ... or, when > 0, μ lowered by this much
  double minFrictionDeg = 0.5;            // [°] below this the next reduction goes to μ = 0
  bool rollingDuringCompression = false;  // the calibrated rolling resistance while compressing
  double pressureTolerance = 0.01;        // |p − σ0|/σ0 [-]
  double unbalancedTolerance = 1e-3;      // unbalanced-force ratio [-]
  double maxStrainPerStep = 1e-4;         // servo cap of |L_kk|·Δt [-]
  double damping = -1;                    // local damping λ while consolidating [-]; < 0: numerics.damping
  std::int64_t maxSteps = 2'000'000;      // per servo stage
};

struct CyclicTestSpec {
  std::vector<double> csa;                // single-amplitude axial strains [-] (0.002 = 0.2 %)
  double frequency = 0.0083;              // [Hz]
  TimeScaling timeScaling = TimeScaling::None;
  double targetInertialNumber = 0;        // [-] at every CSA, for timeScaling != None; 0: targetInertialNumberAt's rule
  bool scaleEachCsa = false;              // each CSA scaled to the target on its own (else the largest)
  std::int64_t maxCycles = 200;
  std::vector<std::int64_t> csaMaxCycles;  // a cap per CSA (calibrate targets' max_cycles); empty: maxCycles
  std::int64_t cyclesAfterFirst = 3;      // cycles run after the first criterion is met
  double deltaF = 0.05;                   // δ_f [-]
  double pressureRatio = 0.05;            // p/p0 [-]
  NuCriterion nuCriterion = NuCriterion::Degradation;
  bool fractionalNu = true;               // N_U interpolated between cycles
  double timeStepFactor = 0;              // c during the cyclic test [-]; 0 = the default (testTimeStepFactor)
};

struct NumericsSpec {
  double density = 1e13;                  // ρ [kg/m³] (density scaling)
  double damping = 0.2;                   // local non-viscous damping [-]
  double timeStepFactor = 0.5;            // c [-] of the consolidation (and of the test, when given)
  bool timeStepFactorGiven = false;       // the campaign names it (then the test follows it by default)
  double fixedTimeStep = 0;               // [s]; 0 = the critical-step estimate
  double skinFactor = 0.3;                // Verlet skin / mean radius [-]
  double inertialLimit = 0;               // largest quasi-static inertial number [-]; 0: inertialLimitAt's rule
  InertialAction inertialAction = InertialAction::Warn;
  std::int64_t particlesPerPart = 10000;  // a sample of ≥ 2× this many particles is cut into METIS parts; 0 = never
  std::int64_t threads = 0;               // threads per task of a partitioned sample; 0 = auto (the rank's CPUs)
};

struct OutputsSpec {
  std::int64_t historyPerCycle = 0;       // (t, ε_zz, q, p) samples per cycle; 0 = none
  bool packings = false;                  // the consolidated packing of every sample
  bool fabric = false;                    // per-cycle coordination number and fabric anisotropy
};

struct CheckpointSpec {
  double interval = 600;                  // [s] wall-clock time between DEM state checkpoints; 0 = off
};

/// A parameter that a Morris design or a calibration varies: one of kPointParameterNames, in the
/// unit of its key (k_per_m [1/m], friction_deg [°], eta_r, alpha_r, shear_ratio, damping [-]).
struct PointParameter {
  std::string name;
  double lo = 0, hi = 1;
  double start = 0;                       // calibrate: the first point
  bool logScale = false;                  // levels (Morris) and the search (calibrate) in ln of the value
};

/// The keys a point may set: contact.<name>, or numerics.damping.
inline const std::vector<std::string> kPointParameterNames = {"k_per_m", "friction_deg", "eta_r",
                                                              "alpha_r", "shear_ratio", "damping"};

struct MorrisSpec {                       // campaign.type: morris (analysis/README.md §7)
  std::vector<PointParameter> parameters;
  std::int64_t trajectories = 50, levels = 6;
  bool campolongo = false;                // Campolongo (2007) selection of r out of `candidates`
  std::int64_t candidates = 0;            // 0: 10·r
  std::int64_t seeds = 1;                 // samples per point; every point uses the same ones (common random numbers)
};

struct CalibrationTargetSpec {
  double csa = 0;                         // [-] (0.002 = 0.2 %)
  double cycles = 0;                      // N_U to match
  double weight = 1;
  double csr = 0;                         // CSR to match (0: none)
  double csrWeight = 0;                   // on the squared relative CSR error (default 1 when csr is given)
  std::int64_t maxCycles = 0;             // this target's cycle cap (0: test.max_cycles): a test ends once
                                          // its evaluation is decided
};

enum class CalibrationMethod { Simplex, GaussNewton };

struct CalibrateSpec {                    // campaign.type: calibrate (analysis/README.md §8)
  std::vector<PointParameter> parameters;
  std::vector<CalibrationTargetSpec> targets;  // their CSAs are the tests' (test.csa_percent is not given)
  std::int64_t seeds = 2;                 // samples per evaluation, the same for every point
  std::int64_t maxEvaluations = 60;       // the budget: the store holds this many points
  double sizeTolerance = 1e-3;            // simplex size (transformed coordinates) at which it stops
  double initialStep = 0.2;               // of each parameter's transformed range
  bool censoredAsCap = true;              // a censored test counts as N_U = cap, else as a failure penalty
  CalibrationMethod method = CalibrationMethod::Simplex;
  double trustRadius = 0.15;              // gauss_newton: initial step, as a fraction of each transformed range
};

/// The numerical settings an error-against-run-time study varies (campaign.type: convergence), as
/// numerics.time_step_factor, test.target_inertial_number, sample.particles, numerics.skin_factor and
/// test.time_step_factor (c in the cyclic test only: every rung tests the same consolidated packing, so
/// its bias pairs sample by sample). The store keeps a ladder's index into this list: append only.
inline const std::vector<std::string> kConvergenceSettingNames = {"time_step_factor", "target_inertial_number",
                                                                  "particles", "skin_factor", "test_time_step_factor"};

struct ConvergenceLadder {
  std::string name;                       // one of kConvergenceSettingNames
  std::vector<double> values;             // as given
  double reference = 0;                   // the most accurate value: the smallest c or I, the most particles;
                                          // for the skin (exact either way) the campaign's own value
};

struct ConvergenceSpec {                  // campaign.type: convergence (analysis/README.md §9)
  std::vector<ConvergenceLadder> ladders;
  std::int64_t seeds = 8;                 // realizations per setting, the same samples at every setting
  std::vector<PointParameter> parameters; // one per ladder (its name; the campaign's own value as start)
  std::vector<std::vector<double>> points;  // [0]: the campaign's own settings; then each ladder's values
                                            // one at a time, the others at the campaign's (no duplicates)
};

struct CampaignSpec {
  int schema = kCampaignSchemaVersion;
  std::string name;
  CampaignType type = CampaignType::Sweep;
  std::uint64_t seed = 1;
  std::string storePath;                  // resolved: --output, else campaign.output, else <name>.h5
  std::string sourcePath;                 // the campaign file as named
  std::string sourceText;                 // its verbatim text (stored in the store, compared on resume)

  MaterialSpec material;
  SamplingSpec sample;
  ContactSpec contact;
  ConsolidationSpec consolidation;
  CyclicTestSpec test;
  NumericsSpec numerics;
  OutputsSpec outputs;
  CheckpointSpec checkpoint;
  MorrisSpec morris;
  CalibrateSpec calibrate;
  ConvergenceSpec convergence;

  /// The parameters the campaign's points set (empty for a sweep).
  const std::vector<PointParameter>& pointParameters() const;
  /// Points of the plan: Morris r·(p + 1), calibrate its budget, convergence its settings, 0 for a sweep.
  std::size_t points() const;
  std::size_t seedsPerPoint() const;
  /// Tasks (= samples): the COV levels' realizations, or points × seeds.
  std::size_t samples() const {
    if (points() > 0) return points() * seedsPerPoint();
    std::size_t n = 0;
    for (std::size_t c = 0; c < sample.cov.size(); ++c) n += static_cast<std::size_t>(sample.realizationsOf(c));
    return n;
  }
  std::size_t tests() const { return samples() * test.csa.size(); }
};

struct LoadOptions {
  LoadOptions() = default;
  explicit LoadOptions(std::string output) : outputOverride(std::move(output)) {}
  std::string outputOverride;             // --output PATH (relative to the working directory)
  std::string packingOverride;            // --packing FILE: as sample.packing (relative to the working directory)
  std::string packingFormatOverride;      // --packing-format: as sample.packing_format
};

/// The campaign with one point's values set (names as pointParameters(), in their order).
CampaignSpec withPoint(const CampaignSpec& spec, const std::vector<double>& values);

/// Reads and validates a campaign file. Relative paths inside it are relative to its folder.
CampaignSpec loadCampaign(const std::string& path, const LoadOptions& options = {});

/// Validates campaign text already in memory, as if read from `path`.
CampaignSpec parseCampaign(const std::string& path, std::string text, const LoadOptions& options = {});

// Conversions to the engine's and the drivers' own types.

/// The calibrated contact law of the cyclic test, σ0 from the consolidation.
ContactParams contactParams(const CampaignSpec& spec);
/// Engine settings as configured; the cyclic test's density may differ under time scaling.
EngineSettings engineSettings(const CampaignSpec& spec);
/// The threads a task of this campaign runs a partitioned sample on in this process: numerics.threads,
/// or under auto the CPUs of the process's affinity mask (one-part samples always run on one).
int taskThreads(const CampaignSpec& spec);
/// c during the cyclic test when neither test.time_step_factor nor numerics.time_step_factor is given:
/// the full-size error study (jobs/examples/convergence-test-c-report/) found c = 0.5 and 0.8 within
/// 0.6 % of c = 0.25 on N_U, CSR and θ; 0.7 keeps a fifth of margin below the measured stable bound 0.85.
inline constexpr double kDefaultTestTimeStepFactor = 0.7;
/// c during the cyclic test: test.time_step_factor; else numerics.time_step_factor if the campaign gives
/// it (a campaign that lowers c for stability lowers it everywhere); else kDefaultTestTimeStepFactor.
double testTimeStepFactor(const CampaignSpec& spec);
/// The default time scaling's target inertial number at a CSA, per CSA as the full-size error studies
/// chose it (jobs/examples/convergence-report/, jobs/examples/paper-i-per-csa-report/): I = 2e-3 up to a CSA of
/// 0.2 %, where N_U stays within 5 % of the paper's time scale, and 1e-3 from 0.4 %, where 2e-3 is 6.8 %
/// off; between them 2e-3·(0.2 %/CSA), so the bias, which grows with the amplitude, has no step.
double defaultTargetInertialNumber(double csa);
/// The inertial number a time-scaled test at this CSA is loaded to: test.target_inertial_number, else
/// defaultTargetInertialNumber, never above a numerics.inertial_limit the campaign gives.
double targetInertialNumberAt(const CampaignSpec& spec, double csa);
/// The quasi-static limit a test at this CSA warns (or fails) above: numerics.inertial_limit, else the
/// default target itself, the fastest loading the error studies accepted at that amplitude.
double inertialLimitAt(const CampaignSpec& spec, double csa);
/// λ while consolidating: consolidation.damping, else numerics.damping.
inline double consolidationDamping(const CampaignSpec& spec) {
  return spec.consolidation.damping >= 0 ? spec.consolidation.damping : spec.numerics.damping;
}
/// The target PSD (sizes in m).
ParticleSizeDistribution targetPsd(const CampaignSpec& spec);
/// The sample generator's spec: policy, N, cell, e0, cloud, drawing, fines size.
SampleSpec sampleSpec(const CampaignSpec& spec);
ConsolidationOptions consolidationOptions(const CampaignSpec& spec);
/// consolidation.mode: as_is, its constant-volume re-stabilisation.
RestabiliseOptions restabiliseOptions(const CampaignSpec& spec);
/// One strain-controlled test at `csa` [-] with the configured frequency. Under time scaling the
/// caller sets `frequency` (and the engine's density) from CostEstimate; `historyEvery` (steps) from
/// outputs.history_per_cycle and the time step, both known only once a sample exists.
CyclicTestOptions cyclicTestOptions(const CampaignSpec& spec, double csa);

/// The packing files' fingerprints, comma-separated in sample.packing's order ("" for generated samples):
/// the store keeps them, and a resume with changed files is refused.
std::string packingFingerprints(const CampaignSpec& spec);

/// Every key path of schema 1 ("schema", "campaign.name", ...), in the order of io/campaign-reference.md's table.
std::vector<std::string> campaignKeyPaths();

/// The folders searched for built-in materials (`material: {file: ottawa_f65}`), in order.
std::vector<std::string> builtinMaterialDirs();

// The YAML spellings of the values (core's own toString(CellPolicy) reads "fixed cell").
const char* yamlName(CellPolicy p);
const char* yamlName(SizeBasis b);
const char* toString(CampaignType t);

struct CostEstimate;
namespace yaml {
class MapReader;
}

/// A campaign type as the campaign file and `check` know it: one row per type in io/Campaign.cc. What a
/// type does once read (its task list, its run, its analysis and report) is its row in
/// mc/CampaignTypes.cc, one level up: those name the farm and the analysis, which io may not.
struct CampaignTypeInfo {
  CampaignType type;
  const char* name;     // campaign.type, and the store's campaign_type attribute
  const char* section;  // its own top-level section ("" for a sweep)
  // Reads that section once every other section is read (nullptr: none). `testGaveCsa`: the test
  // section listed csa_percent (a calibration takes its CSAs from its targets instead).
  void (*read)(const yaml::MapReader& root, CampaignSpec& spec, bool testGaveCsa);
  // The parameters its points set and how many points × seeds it plans (a sweep: none, 0 and 0).
  const std::vector<PointParameter>& (*parameters)(const CampaignSpec& spec);
  std::size_t (*points)(const CampaignSpec& spec);
  std::size_t (*seedsPerPoint)(const CampaignSpec& spec);
  // `check`'s line counting its samples (io/CostEstimate.cc).
  std::string (*samplesLine)(const CampaignSpec& spec, const CostEstimate& plan);
};
const std::vector<CampaignTypeInfo>& campaignTypes();  // in CampaignType order
const CampaignTypeInfo& campaignTypeInfo(CampaignType t);
const CampaignTypeInfo* campaignTypeNamed(const std::string& name);  // nullptr when no type has it
const char* toString(TimeScaling t);
const char* toString(NuCriterion c);
/// The inverse of toString(NuCriterion), as a store's nu_criterion attribute holds it.
NuCriterion nuCriterionNamed(const std::string& name);
const char* toString(InertialAction a);
const char* toString(ConsolidationMode m);
const char* toString(StiffnessLaw l);
const char* toString(StiffnessCombination c);

}  // namespace sgf
