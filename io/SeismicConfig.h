#pragma once
// The seismic monopile application's input (analysis/seismic/README.md): a seismic file (YAML,
// `schema: 1`), the turbine file it names (the IEA 15 MW monopile by default) and the parameter
// ensemble (CSV) it names, turned into one immutable, validated spec in SI units. The keys carry
// friendlier units in their names (pga_g, shear_modulus_MPa, wall_top_mm, ...); every key, its
// default and accepted range: jobs/examples/seismic.yaml and analysis/seismic/README.md.
//
// Nothing here writes. Bad input throws sgf::Error(BadInput) with a one-line message
//   FILE:LINE:COL: key.path: what is wrong; accepted: ...[; did you mean 'x'?]
// (FILE:LINE: column: ... for the ensemble CSV). io/ knows no structural or signal types: the
// analysis (analysis/seismic) turns these specs into models and records.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sgf {

inline constexpr int kSeismicSchemaVersion = 1;

/// A monopile turbine: tower on a transition piece on a monopile, the rotor–nacelle assembly (RNA) on
/// top. Elevations z are from mean sea level, up. Diameters and walls vary linearly along the tower;
/// the monopile's wall is pileWallBottom up to pileWallConstantBelowZ, then linear to pileWallTop.
struct TurbineSpec {
  std::string name;                  // the file's stem
  std::string source;                // the file it was read from
  double hubHeight = 150;            // [m] informational
  double rotorDiameter = 0;          // [m] informational
  double towerZBottom = 15, towerZTop = 144.386;               // [m]
  double towerDiameterBottom = 10, towerDiameterTop = 6.5;     // [m]
  double towerWallBottom = 0.0395, towerWallTop = 0.024;       // [m]
  std::optional<double> towerMass;   // [kg]: when given, the tower's steel mass per length is scaled to it
  double pileZBottom = -75, pileZTop = 15;                     // [m]
  double pileDiameter = 10;                                    // [m]
  double pileWallBottom = 0.0553, pileWallTop = 0.0411;        // [m]
  double pileWallConstantBelowZ = -25;                         // [m]
  double waterDepth = 30;            // [m] (mudline at z = −waterDepth)
  double embedment = 45;             // [m] (pile tip at mudline − embedment = pileZBottom)
  double transitionPieceMass = 100e3;  // [kg] point mass at the pile top
  double rnaMass = 1017e3;           // [kg] point mass at the tower top
  double rnaRotaryInertia = 0;       // [kg·m²] about the tower top, fore-aft rocking axis
  double rnaCmHeight = 0;            // [m] height of the RNA's centre of mass above the tower top
  double youngModulus = 200e9, shearModulus = 79.3e9, poisson = 0.3;  // steel [Pa], [Pa], [-]
  double steelDensity = 7850;        // [kg/m³]
  double outfittingFactor = 1.07;    // [-] on the steel mass (bolts, flanges, paint)
  std::optional<double> referenceFrequency;  // [Hz] the turbine file's first natural frequency, for reports
};

enum class PySpringModel { PySimple1, ApiElastic, Linear };
enum class ApiLoading { Cyclic, Static };
enum class Foundation { Springs, Fixed };

struct SoilSpec {
  double frictionAngleDeg = 35;       // φ′ [°] (API sand)
  double shearModulus = 140e6;        // G [Pa]
  double density = 2000;              // ρ (saturated) [kg/m³]; γ′ = (ρ − ρ_w)·g
  double poisson = 0.3;               // ν [-] (radiation dashpot, the G check)
  double waterDensity = 1025;         // ρ_w [kg/m³]
  ApiLoading loading = ApiLoading::Cyclic;  // API's A factor: 0.9, or 3 − 0.8 z/D ≥ 0.9
  std::optional<double> subgradeModulus;    // k [N/m³]; default the API/DNV fit of φ′ (submerged sand)
  PySpringModel spring = PySpringModel::PySimple1;
  double pyC = 0.5, pyN = 2, pyCr = 0.2;    // PySimple1 plastic law (Boulanger et al. 1999, sand values)
  bool radiationDamping = true;
  // Site response (linear 1D shear beam): the soil layer from the mudline to the pile tip (or
  // columnDepth) over an elastic half-space; the record is the half-space's outcrop (or within) motion.
  bool siteResponse = true;
  double siteDampingRatio = 0.05;     // ζ [-] of the soil layer
  double columnDepth = 0;             // [m] 0: the pile's embedment
  double baseShearWaveSpeed = 760;    // [m/s]
  double baseDensity = 2200;          // [kg/m³]
  double baseDampingRatio = 0.01;     // [-]
  bool outcropInput = true;           // false: the record is the motion within the column's base
};

struct StructureSpec {
  double elementLengthEmbedded = 1.0; // [m] target element length below the mudline (spring spacing)
  double elementLength = 2.5;         // [m] target element length above the mudline
  double dampingRatio = 0.014;        // Rayleigh ζ [-] at the two modes below
  int dampingModes[2] = {1, 2};       // 1-based fore-aft bending modes (with the springs' initial stiffness)
  bool gravityStiffness = true;       // geometric (P-Δ) stiffness of the self weight and the RNA
  double addedMassCoefficient = 1.0;  // C_a [-] of the displaced water between mudline and sea level
  bool internalWater = false;         // the water inside the monopile moves with it
  Foundation foundation = Foundation::Springs;
};

struct DegradationSpec {
  std::string ensembleFile;           // resolved path
  double cov = 0.05;                  // the ensemble's COV level to use
  double csaPercent = 0.2;            // the CSA [%] whose θ is used
  std::optional<double> deltaF;       // overrides the ensemble's δ_f when given
  double defaultDeltaF = 0.05;        // δ_f where the ensemble has none
  double csrThreshold = 0.05;         // cycles with CSR below it do no damage [-]
  std::int64_t realizations = 0;      // 0: every usable ensemble row
};

enum class EventKind { Synthetic, At2 };

struct EventSpec {
  std::string name;
  EventKind kind = EventKind::Synthetic;
  std::string preset = "short";       // synthetic: "short" or "long" (analysis/signals SyntheticGroundMotion)
  std::string file;                   // AT2: resolved path
  double pga = 0.25 * 9.80665;        // target PGA [m/s²]
  std::uint64_t seed = 1;             // synthetic
  // Synthetic overrides of the preset (absent: the preset's values).
  std::optional<double> dt, duration, riseTime, strongEnd, groundFrequency, groundDamping;
};

struct SeismicAnalysisSpec {
  double wohlerExponent = 4;          // m [-] of the DEL
  double equivalentCycles = 2e8;      // N_eq [-]
  std::vector<double> percentiles = {5, 50, 95};  // envelope bands [%]
  int histogramBins = 0;              // DEL_norm histogram; 0: Sturges
};

struct SeismicNumericsSpec {
  int substeps = 1;                   // time steps per record sample
  double tolerance = 1e-8;            // Newton: |R| ≤ tolerance·(force scale)
  int maxIterations = 30;
  int maxHalvings = 8;                // a failed step is retried in 2, 4, … 2^maxHalvings substeps
  double tail = 0;                    // [s] free vibration after the record (≤ the site response's padding, 20 s)
};

struct SeismicOutputSpec {
  bool histories = true;              // per run: the peak-section moment history and its rainflow cycles (CSV)
  bool plots = true;                  // PNGs through gnuplot
};

/// One parameter set of the fatigue model for one run.
struct FatigueParameterSet {
  std::string label;                  // "realization 3", "ensemble mean"
  std::int64_t realization = -1;      // the ensemble's realization index, −1 for the mean
  double ks = 0.286, s1 = 1.049;      // fatigue line CSR = S1 − k_s·log10 N_U
  double theta = 1;                   // Allotey–El Naggar shape at the chosen CSA
  double deltaF = 0.05;               // δ_f
};

/// The rows of an ensemble CSV at one COV level (see readSeismicEnsemble).
struct SeismicEnsemble {
  std::string path;
  double cov = 0.05, csaPercent = 0.2;
  std::vector<FatigueParameterSet> members;  // usable rows, file order
  std::size_t skippedNan = 0;         // rows of this COV with a NaN k_s, S1 or θ
  std::size_t otherCov = 0;           // rows of other COV levels
  std::vector<double> csaColumns;     // the CSAs [%] that have a θ column
  FatigueParameterSet mean() const;   // member-wise mean (label "ensemble mean")
};

struct SeismicSpec {
  int schema = kSeismicSchemaVersion;
  std::string name;
  std::string sourcePath, sourceText;
  std::string outputDir;              // resolved
  TurbineSpec turbine;
  SoilSpec soil;
  StructureSpec structure;
  DegradationSpec degradation;
  SeismicEnsemble ensemble;           // read and checked with the file
  std::vector<EventSpec> events;
  SeismicAnalysisSpec analysis;
  SeismicNumericsSpec numerics;
  SeismicOutputSpec outputs;
};

struct SeismicLoadOptions {
  std::string outputOverride;                 // --out (relative to the working directory)
  std::optional<std::int64_t> realizations;   // --realizations, overrides degradation.realizations
  std::vector<std::string> turbineDirs;       // where built-in turbine names are looked up, in order
};

/// Reads and validates a seismic file, its turbine file and its ensemble. Relative paths in the file
/// are relative to its folder.
SeismicSpec loadSeismicConfig(const std::string& path, const SeismicLoadOptions& options = {});
/// The same from text (tests): `path` names it in messages and anchors its relative paths.
SeismicSpec parseSeismicConfig(const std::string& path, std::string text, const SeismicLoadOptions& options = {});

/// A turbine file alone (its keys: analysis/seismic/turbines/iea15mw_monopile.yaml).
TurbineSpec loadTurbineFile(const std::string& path);
TurbineSpec parseTurbineText(const std::string& path, std::string text);

/// An ensemble CSV: a header line, then rows. Columns (any order, all named in the header):
///   cov,realization,ks,s1,delta_f,theta_csa<A>...,nu_csa<A>...   (A the CSA in percent, %g)
/// Only the theta column of csaPercent is needed; "nan" marks a missing value. Rows of other COV levels
/// (|cov − wanted| > 1e-9) are counted in otherCov; rows with a NaN or non-positive k_s, a NaN S1 or a
/// NaN or non-positive θ in skippedNan; a NaN δ_f takes defaultDeltaF. BadInput (naming file, line and
/// column) for a missing file or column, a malformed number, a wrong number of fields, or no usable row.
SeismicEnsemble readSeismicEnsemble(const std::string& path, double cov, double csaPercent,
                                    double defaultDeltaF = 0.05);
SeismicEnsemble parseSeismicEnsemble(const std::string& path, const std::string& text, double cov,
                                     double csaPercent, double defaultDeltaF = 0.05);

/// Every key path of schema 1, for documentation checks.
std::vector<std::string> seismicKeyPaths();

const char* toString(PySpringModel m);
const char* toString(ApiLoading l);
const char* toString(Foundation f);

}  // namespace sgf
