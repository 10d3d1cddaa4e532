#include "SeismicConfig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "Error.h"
#include "YamlSchema.h"
#include "YamlTree.h"

namespace sgf {

namespace fs = std::filesystem;
using yaml::Document;
using yaml::MapReader;
using yaml::Node;
using yaml::Range;

namespace {

constexpr double kGravity = 9.80665;
constexpr std::size_t kMaxEvents = 100, kMaxPercentiles = 20;

// Every key of schema 1, section by section (jobs/examples/seismic.yaml shows each with its default).
const yaml::KeyIndex kSchema = {
    {"",
     {"schema", "seismic", "turbine", "soil", "structure", "degradation", "events", "analysis", "numerics",
      "outputs"}},
    {"seismic", {"name", "output"}},
    {"turbine", {"file"}},
    {"soil",
     {"friction_angle_deg", "shear_modulus_MPa", "density_kg_m3", "poisson", "water_density_kg_m3", "loading",
      "subgrade_modulus_MN_m3", "spring", "pysimple1_c", "pysimple1_n", "pysimple1_cr", "radiation_damping",
      "site_response", "site_damping_ratio", "column_depth_m", "base_shear_wave_speed_m_s", "base_density_kg_m3",
      "base_damping_ratio", "input"}},
    {"structure",
     {"element_length_embedded_m", "element_length_m", "damping_ratio", "damping_modes", "gravity_stiffness",
      "added_mass_coefficient", "internal_water", "foundation"}},
    {"degradation", {"ensemble", "cov", "csa_percent", "delta_f", "csr_threshold", "realizations"}},
    {"events",
     {"name", "synthetic", "at2", "pga_g", "seed", "dt_s", "duration_s", "rise_time_s", "strong_end_s",
      "ground_frequency_rad_s", "ground_damping"}},
    {"analysis", {"wohler_exponent", "equivalent_cycles", "percentiles", "histogram_bins"}},
    {"numerics", {"substeps", "tolerance", "max_iterations", "max_halvings", "tail_s"}},
    {"outputs", {"histories", "plots"}},
};

const std::vector<std::string>& keysOf(const std::string& section) {
  for (const auto& [name, keys] : kSchema)
    if (name == section) return keys;
  throw Error(ErrorKind::Runtime, "seismic schema: no section " + section);
}

// The turbine file's keys (the IEA 15-MW reference turbine's published values plus the two RNA keys
// they lack; analysis/seismic/turbines/iea15mw_monopile.yaml).
const yaml::KeyIndex kTurbineSchema = {
    {"",
     {"hub_height_m", "rotor_diameter_m", "tower", "monopile", "transition_piece_mass_t", "rna_mass_t",
      "rna_rotary_inertia_kgm2", "rna_cm_above_tower_top_m", "steel", "first_natural_frequency_Hz",
      "soil_in_the_paper", "rotor_speed_rpm"}},
    {"tower", {"z_bottom_m", "z_top_m", "diameter_bottom_m", "diameter_top_m", "wall_bottom_mm", "wall_top_mm", "mass_t"}},
    {"monopile",
     {"z_bottom_m", "z_top_m", "diameter_m", "wall_below_minus25m_mm", "wall_bottom_mm", "wall_constant_below_z_m",
      "wall_top_mm", "water_depth_m", "embedment_m"}},
    {"steel", {"E_GPa", "G_GPa", "poisson", "density_kg_m3", "outfitting_factor"}},
    {"soil_in_the_paper", {"shear_modulus_kPa", "density_kg_m3"}},
};

const std::vector<std::string>& turbineKeysOf(const std::string& section) {
  for (const auto& [name, keys] : kTurbineSchema)
    if (name == section) return keys;
  throw Error(ErrorKind::Runtime, "turbine schema: no section " + section);
}

std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }
std::string displayPath(const fs::path& p) { return p.lexically_normal().string(); }

fs::path besideFile(const std::string& filePath, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.is_absolute()) return rel;
  return fs::path(filePath).parent_path() / rel;
}

// A number that must be present.
double required(const MapReader& m, const std::string& key, const Range& range) {
  if (!m.has(key)) m.failAt(key, "is missing", range.text());
  return m.number(key, 0, range);
}

// ---- turbine -----------------------------------------------------------------------------------------

TurbineSpec buildTurbine(const Document& doc) {
  const std::string top = "a map with the sections tower, monopile and steel and the masses (see "
                          "analysis/seismic/turbines/iea15mw_monopile.yaml)";
  if (doc.root.isNull()) yaml::fail(doc, doc.root.mark, "", "the turbine file is empty", top);
  const MapReader root(doc, &doc.root, "", turbineKeysOf(""), doc.root.mark, &kTurbineSchema);
  TurbineSpec t;
  t.source = doc.path;
  t.name = fs::path(doc.path).stem().string();
  const Range length = Range::closed(-1e4, 1e4, "m");
  const Range size = Range::positive(1000, "m");
  const Range wall = Range::positive(1000, "mm");
  t.hubHeight = root.number("hub_height_m", std::numeric_limits<double>::quiet_NaN(), length);
  t.rotorDiameter = root.number("rotor_diameter_m", 0, Range::closed(0, 1e4, "m"));

  const MapReader tw = root.section("tower", turbineKeysOf("tower"));
  if (!root.has("tower")) root.failAt("tower", "is missing", "a map of " + yaml::joinChoices(turbineKeysOf("tower")));
  t.towerZBottom = required(tw, "z_bottom_m", length);
  t.towerZTop = required(tw, "z_top_m", length);
  if (!(t.towerZTop > t.towerZBottom))
    tw.failAt("z_top_m", yaml::formatNumber(t.towerZTop) + " m is not above z_bottom_m " +
                             yaml::formatNumber(t.towerZBottom) + " m", "z_top_m > z_bottom_m");
  t.towerDiameterBottom = required(tw, "diameter_bottom_m", size);
  t.towerDiameterTop = required(tw, "diameter_top_m", size);
  t.towerWallBottom = 1e-3 * required(tw, "wall_bottom_mm", wall);
  t.towerWallTop = 1e-3 * required(tw, "wall_top_mm", wall);
  if (!(2 * t.towerWallBottom < t.towerDiameterBottom))
    tw.failAt("wall_bottom_mm", "is not below half the diameter", "a wall thinner than the radius");
  if (!(2 * t.towerWallTop < t.towerDiameterTop))
    tw.failAt("wall_top_mm", "is not below half the diameter", "a wall thinner than the radius");
  if (tw.has("mass_t")) t.towerMass = 1e3 * tw.number("mass_t", 0, Range::positive(1e6, "t"));

  const MapReader mp = root.section("monopile", turbineKeysOf("monopile"));
  if (!root.has("monopile"))
    root.failAt("monopile", "is missing", "a map of " + yaml::joinChoices(turbineKeysOf("monopile")));
  t.pileZBottom = required(mp, "z_bottom_m", length);
  t.pileZTop = required(mp, "z_top_m", length);
  if (!(t.pileZTop > t.pileZBottom))
    mp.failAt("z_top_m", yaml::formatNumber(t.pileZTop) + " m is not above z_bottom_m " +
                             yaml::formatNumber(t.pileZBottom) + " m", "z_top_m > z_bottom_m");
  t.pileDiameter = required(mp, "diameter_m", size);
  // The reference file's key encodes the breakpoint in its name; a general file names it.
  const std::string wallRule =
      "either wall_below_minus25m_mm (constant up to z = -25 m), or wall_bottom_mm with an optional "
      "wall_constant_below_z_m (default: the pile bottom, a linear wall all along)";
  if (mp.has("wall_below_minus25m_mm")) {
    if (mp.has("wall_bottom_mm")) mp.failAt("wall_bottom_mm", "is given together with wall_below_minus25m_mm", wallRule);
    if (mp.has("wall_constant_below_z_m"))
      mp.failAt("wall_constant_below_z_m", "is given together with wall_below_minus25m_mm", wallRule);
    t.pileWallBottom = 1e-3 * mp.number("wall_below_minus25m_mm", 0, wall);
    t.pileWallConstantBelowZ = -25;
  } else {
    if (!mp.has("wall_bottom_mm")) mp.failAt("wall_bottom_mm", "is missing", wallRule);
    t.pileWallBottom = 1e-3 * mp.number("wall_bottom_mm", 0, wall);
    t.pileWallConstantBelowZ = mp.number("wall_constant_below_z_m", t.pileZBottom, length);
  }
  t.pileWallTop = 1e-3 * required(mp, "wall_top_mm", wall);
  if (!(t.pileWallConstantBelowZ >= t.pileZBottom && t.pileWallConstantBelowZ < t.pileZTop))
    mp.failAt(mp.has("wall_constant_below_z_m") ? "wall_constant_below_z_m" : "wall_below_minus25m_mm",
              "the wall breakpoint z = " + yaml::formatNumber(t.pileWallConstantBelowZ) + " m is outside the pile",
              "a breakpoint in [z_bottom_m, z_top_m)");
  if (!(2 * std::max(t.pileWallBottom, t.pileWallTop) < t.pileDiameter))
    mp.failAt("wall_top_mm", "a wall is not below half the diameter", "walls thinner than the radius");
  t.waterDepth = required(mp, "water_depth_m", Range::closed(0, 1e4, "m"));
  t.embedment = required(mp, "embedment_m", Range::positive(1e4, "m"));
  const double tip = -t.waterDepth - t.embedment;
  if (std::abs(tip - t.pileZBottom) > 0.01)
    mp.failAt("embedment_m",
              "mudline (z = -water_depth_m = " + yaml::formatNumber(-t.waterDepth) + " m) minus embedment_m gives a tip at z = " +
                  yaml::formatNumber(tip) + " m, not z_bottom_m = " + yaml::formatNumber(t.pileZBottom) + " m",
              "z_bottom_m = -(water_depth_m + embedment_m) within 0.01 m");
  if (!(t.pileZTop > -t.waterDepth))
    mp.failAt("z_top_m", "the pile top is not above the mudline", "z_top_m > -water_depth_m");
  if (std::abs(t.towerZBottom - t.pileZTop) > 0.01)
    tw.failAt("z_bottom_m",
              "the tower base z = " + yaml::formatNumber(t.towerZBottom) + " m is not at the monopile top z = " +
                  yaml::formatNumber(t.pileZTop) + " m",
              "tower.z_bottom_m = monopile.z_top_m within 0.01 m");

  const Range mass = Range::closed(0, 1e7, "t");
  t.transitionPieceMass = 1e3 * root.number("transition_piece_mass_t", 0, mass);
  t.rnaMass = 1e3 * required(root, "rna_mass_t", mass);
  t.rnaRotaryInertia = root.number("rna_rotary_inertia_kgm2", 0, Range::closed(0, 1e13, "kg m^2"));
  t.rnaCmHeight = root.number("rna_cm_above_tower_top_m", 0, Range::closed(-100, 100, "m"));
  if (t.rnaRotaryInertia > 0 && !(t.rnaRotaryInertia > t.rnaMass * t.rnaCmHeight * t.rnaCmHeight))
    root.failAt("rna_rotary_inertia_kgm2",
                "is not above rna_mass·rna_cm_above_tower_top_m² = " +
                    yaml::formatNumber(t.rnaMass * t.rnaCmHeight * t.rnaCmHeight) + " kg m^2",
                "an inertia about the tower top larger than the centre of mass's own m·h² (a positive mass matrix)");
  if (t.rnaRotaryInertia == 0 && t.rnaCmHeight != 0)
    root.failAt("rna_cm_above_tower_top_m", "is given without rna_rotary_inertia_kgm2",
                "both, with the inertia about the tower top above m·h²");

  const MapReader st = root.section("steel", turbineKeysOf("steel"));
  t.youngModulus = 1e9 * st.number("E_GPa", 200, Range::positive(1e4, "GPa"));
  t.shearModulus = 1e9 * st.number("G_GPa", 79.3, Range::positive(1e4, "GPa"));
  t.poisson = st.number("poisson", 0.3, Range{-1, 0.5, true, true, ""});
  t.steelDensity = st.number("density_kg_m3", 7850, Range::positive(1e5, "kg/m^3"));
  t.outfittingFactor = st.number("outfitting_factor", 1.0, Range::closed(1, 10));
  if (root.has("first_natural_frequency_Hz"))
    t.referenceFrequency = root.number("first_natural_frequency_Hz", 0, Range::positive(100, "Hz"));

  // Informational sections: validated as numbers, not used by the model.
  const MapReader soil = root.section("soil_in_the_paper", turbineKeysOf("soil_in_the_paper"));
  soil.number("shear_modulus_kPa", 0, Range::positive(1e9, "kPa"));
  soil.number("density_kg_m3", 0, Range::positive(1e5, "kg/m^3"));
  if (const Node* rpm = root.list("rotor_speed_rpm", 2, "a list of one or two rotor speeds in (0, 100] rpm"))
    for (std::size_t i = 0; i < rpm->items.size(); ++i)
      yaml::readNumber(doc, rpm->items[i], item("rotor_speed_rpm", i), Range::positive(100, "rpm"));
  return t;
}

std::vector<std::string> builtinTurbines(const std::vector<std::string>& dirs) {
  std::vector<std::string> names;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

TurbineSpec readTurbineSection(const MapReader& root, const std::string& seismicPath,
                               const std::vector<std::string>& dirs) {
  const MapReader m = root.section("turbine", keysOf("turbine"));
  const std::string file = m.string("file", "iea15mw_monopile");
  if (file.empty()) m.failAt("file", "is empty", "a built-in turbine name or a YAML file");
  const bool builtin = file.find('/') == std::string::npos && file.find('.') == std::string::npos;
  if (builtin) {
    for (const std::string& dir : dirs) {
      const fs::path p = fs::path(dir) / (file + ".yaml");
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return loadTurbineFile(displayPath(p));
    }
    const std::vector<std::string> names = builtinTurbines(dirs);
    std::string hint;
    if (auto near = yaml::nearest(file, names)) hint = "did you mean '" + *near + "'?";
    m.failAt("file",
             yaml::quoted(file) + " is not a built-in turbine" +
                 (dirs.empty() ? std::string(" (no built-in folder known)")
                               : " (searched " + yaml::joinChoices(dirs, " and ") + ")"),
             "a YAML file relative to the seismic file's folder, or a built-in name: " +
                 (names.empty() ? std::string("none installed") : yaml::joinChoices(names)),
             hint);
  }
  const std::string resolved = displayPath(besideFile(seismicPath, file));
  std::error_code ec;
  if (!fs::exists(resolved, ec))
    m.failAt("file", yaml::quoted(file, 200) + " does not exist (looked for " + yaml::shorten(resolved, 200) + ")",
             "a YAML file relative to the seismic file's folder, or a built-in name such as iea15mw_monopile");
  return loadTurbineFile(resolved);
}

// ---- seismic sections --------------------------------------------------------------------------------

void readSoil(const MapReader& root, SoilSpec& s) {
  const MapReader m = root.section("soil", keysOf("soil"));
  s.frictionAngleDeg = m.number("friction_angle_deg", 35, Range{20, 50, false, false, "deg"});
  s.shearModulus = 1e6 * m.number("shear_modulus_MPa", 140, Range::positive(1e5, "MPa"));
  s.density = m.number("density_kg_m3", 2000, Range::positive(1e4, "kg/m^3"));
  s.poisson = m.number("poisson", 0.3, Range{0, 0.5, false, true, ""});
  s.waterDensity = m.number("water_density_kg_m3", 1025, Range::closed(0, 2000, "kg/m^3"));
  if (!(s.density > s.waterDensity))
    m.failAt("density_kg_m3",
             yaml::formatNumber(s.density) + " kg/m^3 is not above the water's " + yaml::formatNumber(s.waterDensity),
             "a saturated density above water_density_kg_m3 (a positive effective unit weight)");
  s.loading = m.choice("loading", 0, {"cyclic", "static"}) == 0 ? ApiLoading::Cyclic : ApiLoading::Static;
  if (m.has("subgrade_modulus_MN_m3"))
    s.subgradeModulus = 1e6 * m.number("subgrade_modulus_MN_m3", 0, Range::positive(1e4, "MN/m^3"));
  const std::size_t spring = m.choice("spring", 0, {"pysimple1", "api_elastic", "linear"});
  s.spring = spring == 0 ? PySpringModel::PySimple1 : spring == 1 ? PySpringModel::ApiElastic : PySpringModel::Linear;
  s.pyC = m.number("pysimple1_c", 0.5, Range::positive(100));
  s.pyN = m.number("pysimple1_n", 2, Range::closed(0.5, 20));
  s.pyCr = m.number("pysimple1_cr", 0.2, Range{0, 0.5, true, true, ""});
  s.radiationDamping = m.boolean("radiation_damping", true);
  s.siteResponse = m.boolean("site_response", true);
  s.siteDampingRatio = m.number("site_damping_ratio", 0.05, Range{0, 0.5, false, true, ""});
  s.columnDepth = m.number("column_depth_m", 0, Range::closed(0, 1e4, "m"));
  s.baseShearWaveSpeed = m.number("base_shear_wave_speed_m_s", 760, Range::positive(1e5, "m/s"));
  s.baseDensity = m.number("base_density_kg_m3", 2200, Range::positive(1e5, "kg/m^3"));
  s.baseDampingRatio = m.number("base_damping_ratio", 0.01, Range{0, 0.5, false, true, ""});
  s.outcropInput = m.choice("input", 0, {"outcrop", "within"}) == 0;
}

void readStructure(const MapReader& root, StructureSpec& s) {
  const MapReader m = root.section("structure", keysOf("structure"));
  s.elementLengthEmbedded = m.number("element_length_embedded_m", 1.0, Range::closed(0.05, 20, "m"));
  s.elementLength = m.number("element_length_m", 2.5, Range::closed(0.05, 50, "m"));
  s.dampingRatio = m.number("damping_ratio", 0.014, Range{0, 0.5, false, true, ""});
  const std::string modesRule = "two distinct mode numbers in [1, 20], e.g. [1, 2]";
  if (const Node* modes = m.list("damping_modes", 2, modesRule)) {
    if (modes->items.size() != 2) m.failAt("damping_modes", "has one item", modesRule);
    for (std::size_t i = 0; i < 2; ++i)
      s.dampingModes[i] = static_cast<int>(
          yaml::readInteger(m.document(), modes->items[i], item(m.keyPath("damping_modes"), i), 1, 20));
    if (s.dampingModes[0] == s.dampingModes[1]) m.failAt("damping_modes", "names one mode twice", modesRule);
  }
  s.gravityStiffness = m.boolean("gravity_stiffness", true);
  s.addedMassCoefficient = m.number("added_mass_coefficient", 1.0, Range::closed(0, 5));
  s.internalWater = m.boolean("internal_water", false);
  s.foundation = m.choice("foundation", 0, {"springs", "fixed"}) == 0 ? Foundation::Springs : Foundation::Fixed;
}

void readDegradation(const MapReader& root, const std::string& path, const SeismicLoadOptions& options,
                     DegradationSpec& d) {
  const MapReader m = root.section("degradation", keysOf("degradation"));
  if (!m.has("ensemble"))
    m.failAt("ensemble", "is missing", "a CSV file of fatigue parameters (cov,realization,ks,s1,delta_f,theta_csa...), "
                                       "relative to the seismic file's folder");
  const std::string file = m.string("ensemble", "");
  if (file.empty()) m.failAt("ensemble", "is empty", "a CSV file path");
  d.ensembleFile = displayPath(besideFile(path, file));
  std::error_code ec;
  if (!fs::is_regular_file(d.ensembleFile, ec))
    m.failAt("ensemble", yaml::quoted(file, 200) + " is not a file (looked for " + yaml::shorten(d.ensembleFile, 200) + ")",
             "a CSV file relative to the seismic file's folder");
  d.cov = m.number("cov", 0.05, Range::closed(0, 1));
  d.csaPercent = m.number("csa_percent", 0.2, Range::positive(100, "%"));
  if (m.has("delta_f")) d.deltaF = m.number("delta_f", 0.05, Range{0, 1, true, false, ""});
  d.csrThreshold = m.number("csr_threshold", d.csrThreshold, Range::closed(0, 10));
  d.realizations = m.integer("realizations", 0, 0, 10'000'000);
  if (options.realizations) {
    if (*options.realizations < 0) badInput("--realizations: " + std::to_string(*options.realizations) +
                                            " is negative; accepted: 0 (all) or a positive count");
    d.realizations = *options.realizations;
  }
}

void readEvents(const MapReader& root, const std::string& path, std::vector<EventSpec>& events) {
  const std::string accepted =
      "a list of events, each a map with a name and either 'synthetic: short|long' or 'at2: FILE'";
  const Node* list = root.list("events", kMaxEvents, accepted);
  if (!list) {
    // The paper's pair of events, synthetic.
    EventSpec shortEvent, longEvent;
    shortEvent.name = "short", shortEvent.preset = "short", shortEvent.seed = 1;
    longEvent.name = "long", longEvent.preset = "long", longEvent.seed = 2;
    events = {shortEvent, longEvent};
    return;
  }
  const Document& doc = root.document();
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string where = item("events", i);
    const MapReader m(doc, &list->items[i], where, keysOf("events"), list->items[i].mark);
    if (list->items[i].kind != Node::Kind::Map) yaml::fail(doc, list->items[i].mark, where, "is not a map", accepted);
    EventSpec e;
    e.name = m.string("name", "event" + std::to_string(i + 1));
    const bool nameOk = !e.name.empty() && e.name.size() <= 40 &&
                        std::all_of(e.name.begin(), e.name.end(), [](char c) {
                          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
                        });
    if (!nameOk) m.failAt("name", yaml::quoted(e.name) + " is not a valid event name", "1 to 40 letters, digits, '_' or '-'");
    for (const EventSpec& other : events)
      if (other.name == e.name) m.failAt("name", "repeats the event name " + yaml::quoted(e.name), "distinct names");
    if (m.has("synthetic") == m.has("at2"))
      m.failAt(m.has("at2") ? "at2" : "synthetic", m.has("at2") ? "is given together with synthetic" : "is missing",
               "either 'synthetic: short|long' or 'at2: FILE'");
    if (m.has("synthetic")) {
      e.kind = EventKind::Synthetic;
      e.preset = m.choice("synthetic", 0, {"short", "long"}) == 0 ? "short" : "long";
    } else {
      e.kind = EventKind::At2;
      const std::string file = m.string("at2", "");
      e.file = displayPath(besideFile(path, file));
      std::error_code ec;
      if (file.empty() || !fs::is_regular_file(e.file, ec))
        m.failAt("at2", yaml::quoted(file, 200) + " is not a file (looked for " + yaml::shorten(e.file, 200) + ")",
                 "a PEER NGA .AT2 file relative to the seismic file's folder");
      for (const char* key : {"seed", "dt_s", "duration_s", "rise_time_s", "strong_end_s", "ground_frequency_rad_s",
                              "ground_damping"})
        if (m.has(key)) m.failAt(key, "applies to synthetic events only", "no synthetic keys with 'at2'");
    }
    e.pga = kGravity * m.number("pga_g", 0.25, Range::positive(5, "g"));
    e.seed = m.unsignedInteger("seed", i + 1);
    auto opt = [&](const char* key, std::optional<double>& out, const Range& r) {
      if (m.has(key)) out = m.number(key, 0, r);
    };
    opt("dt_s", e.dt, Range::closed(1e-4, 0.1, "s"));
    opt("duration_s", e.duration, Range::positive(3600, "s"));
    opt("rise_time_s", e.riseTime, Range::positive(3600, "s"));
    opt("strong_end_s", e.strongEnd, Range::positive(3600, "s"));
    opt("ground_frequency_rad_s", e.groundFrequency, Range::positive(1000, "rad/s"));
    opt("ground_damping", e.groundDamping, Range{0, 5, true, false, ""});
    events.push_back(std::move(e));
  }
}

void readAnalysis(const MapReader& root, SeismicAnalysisSpec& a) {
  const MapReader m = root.section("analysis", keysOf("analysis"));
  a.wohlerExponent = m.number("wohler_exponent", 4, Range::positive(50));
  a.equivalentCycles = m.number("equivalent_cycles", 2e8, Range::positive(1e15));
  const std::string rule = "a list of percentiles in [0, 100], increasing";
  if (const Node* list = m.list("percentiles", kMaxPercentiles, rule)) {
    a.percentiles.clear();
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const double p =
          yaml::readNumber(m.document(), list->items[i], item(m.keyPath("percentiles"), i), Range::closed(0, 100, "%"));
      if (!a.percentiles.empty() && !(p > a.percentiles.back()))
        yaml::fail(m.document(), list->items[i].mark, item(m.keyPath("percentiles"), i), "is not above the previous one", rule);
      a.percentiles.push_back(p);
    }
  }
  a.histogramBins = static_cast<int>(m.integer("histogram_bins", 0, 0, 200));
}

void readNumerics(const MapReader& root, SeismicNumericsSpec& n) {
  const MapReader m = root.section("numerics", keysOf("numerics"));
  n.substeps = static_cast<int>(m.integer("substeps", 1, 1, 100));
  n.tolerance = m.number("tolerance", 1e-8, Range{1e-14, 1e-2, false, false, ""});
  n.maxIterations = static_cast<int>(m.integer("max_iterations", 30, 2, 1000));
  n.maxHalvings = static_cast<int>(m.integer("max_halvings", 8, 0, 16));
  n.tail = m.number("tail_s", 0, Range::closed(0, 20, "s"));
}

void readOutputs(const MapReader& root, SeismicOutputSpec& o) {
  const MapReader m = root.section("outputs", keysOf("outputs"));
  o.histories = m.boolean("histories", true);
  o.plots = m.boolean("plots", true);
}

void readSeismicSection(const MapReader& root, const SeismicLoadOptions& options, SeismicSpec& spec) {
  const MapReader m = root.section("seismic", keysOf("seismic"));
  spec.name = m.string("name", fs::path(spec.sourcePath).stem().string());
  const bool ok = !spec.name.empty() && spec.name.size() <= 64 && spec.name[0] != '.' && spec.name[0] != '-' &&
                  std::all_of(spec.name.begin(), spec.name.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                  });
  if (!ok) m.failAt("name", yaml::quoted(spec.name) + " is not a valid name",
                    "1 to 64 letters, digits, '_', '-' or '.', not starting with '.' or '-'");
  // The output folder: --out wins (relative to the working directory), else seismic.output (relative
  // to the file's folder), else <name>-seismic beside the file. It may exist; its parent must.
  fs::path out;
  if (!options.outputOverride.empty()) {
    out = options.outputOverride;
  } else {
    const std::string o = m.string("output", spec.name + "-seismic");
    if (o.empty()) m.failAt("output", "is empty", "a folder path");
    out = besideFile(spec.sourcePath, o);
  }
  spec.outputDir = displayPath(out);
  if (!spec.outputDir.empty() && spec.outputDir.size() > 1 && spec.outputDir.back() == '/') spec.outputDir.pop_back();
  std::error_code ec;
  const std::string accepted = "a folder (created if absent) in an existing folder";
  if (fs::exists(spec.outputDir, ec) && !fs::is_directory(spec.outputDir, ec)) {
    const std::string what = yaml::quoted(spec.outputDir, 200) + " exists and is not a folder";
    if (!options.outputOverride.empty()) badInput("--out: " + what + "; accepted: " + accepted);
    m.failAt("output", what, accepted);
  }
  const fs::path parent = fs::path(spec.outputDir).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    const std::string what = "the output's parent folder " + yaml::quoted(parent.string(), 200) + " does not exist";
    if (!options.outputOverride.empty()) badInput("--out: " + what + "; accepted: " + accepted);
    m.failAt("output", what, accepted);
  }
}

SeismicSpec buildSpec(const Document& doc, const SeismicLoadOptions& options) {
  const std::vector<std::string> sections(keysOf("").begin() + 1, keysOf("").end());
  const std::string top = "a map with 'schema: 1' and the sections " + yaml::joinChoices(sections, " and ");
  if (doc.root.isNull()) yaml::fail(doc, doc.root.mark, "", "the seismic file is empty", top);
  const MapReader root(doc, &doc.root, "", keysOf(""), doc.root.mark, &kSchema);
  SeismicSpec spec;
  spec.sourcePath = doc.path;
  spec.sourceText = doc.text;
  if (!root.has("schema")) yaml::fail(doc, doc.root.mark, "schema", "is missing", "schema: 1 as the version of this format");
  spec.schema = static_cast<int>(root.integer("schema", 0, 0, 1'000'000));
  if (spec.schema != kSeismicSchemaVersion)
    root.failAt("schema", "version " + std::to_string(spec.schema) + " is not supported by this sgf-mc",
                std::to_string(kSeismicSchemaVersion));
  spec.turbine = readTurbineSection(root, spec.sourcePath, options.turbineDirs);
  readSoil(root, spec.soil);
  if (spec.soil.columnDepth > 0 && spec.soil.columnDepth < spec.turbine.embedment)
    root.section("soil", keysOf("soil"))
        .failAt("column_depth_m",
                yaml::formatNumber(spec.soil.columnDepth) + " m is shallower than the pile's embedment " +
                    yaml::formatNumber(spec.turbine.embedment) + " m",
                "0 (the embedment) or a depth at least the embedment");
  readStructure(root, spec.structure);
  readDegradation(root, spec.sourcePath, options, spec.degradation);
  readEvents(root, spec.sourcePath, spec.events);
  readAnalysis(root, spec.analysis);
  readNumerics(root, spec.numerics);
  readOutputs(root, spec.outputs);
  readSeismicSection(root, options, spec);
  // The ensemble last: its messages name the CSV, not the YAML.
  const DegradationSpec& d = spec.degradation;
  spec.ensemble = readSeismicEnsemble(d.ensembleFile, d.cov, d.csaPercent, d.deltaF.value_or(d.defaultDeltaF));
  if (d.deltaF)
    for (FatigueParameterSet& p : spec.ensemble.members) p.deltaF = *d.deltaF;
  return spec;
}

// ---- ensemble CSV --------------------------------------------------------------------------------------

std::string trim(std::string s) {
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!s.empty() && space(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && space(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A CSV number: decimal, or nan/NaN (missing). Anything else is refused.
bool parseCsvNumber(const std::string& s, double& out) {
  std::string l = s;
  for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (l == "nan" || l == "-nan" || l.empty()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return !l.empty();
  }
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(out);
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

FatigueParameterSet SeismicEnsemble::mean() const {
  FatigueParameterSet m;
  m.label = "ensemble mean";
  m.realization = -1;
  if (members.empty()) return m;
  double ks = 0, s1 = 0, theta = 0, df = 0;
  for (const FatigueParameterSet& p : members) ks += p.ks, s1 += p.s1, theta += p.theta, df += p.deltaF;
  const double n = static_cast<double>(members.size());
  m.ks = ks / n, m.s1 = s1 / n, m.theta = theta / n, m.deltaF = df / n;
  return m;
}

SeismicEnsemble parseSeismicEnsemble(const std::string& path, const std::string& text, double cov, double csaPercent,
                                     double defaultDeltaF) {
  SeismicEnsemble e;
  e.path = path;
  e.cov = cov;
  e.csaPercent = csaPercent;
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!trim(line).empty()) {
      header = splitCsv(line);
      break;
    }
  }
  const std::string columns = "a header naming cov, realization, ks, s1, delta_f and theta_csa<CSA%> columns";
  if (header.empty()) badInput(path + ": the ensemble file is empty; accepted: " + columns);
  auto column = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  for (std::size_t i = 0; i < header.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (header[i] == header[j])
        badInput(path + ":" + std::to_string(lineNo) + ": column " + yaml::quoted(header[i]) +
                 " appears twice; accepted: each column once");
  int theta = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& h = header[i];
    if (h.rfind("theta_csa", 0) != 0) continue;
    double a = 0;
    if (!parseCsvNumber(h.substr(9), a) || !std::isfinite(a))
      badInput(path + ":" + std::to_string(lineNo) + ": column " + yaml::quoted(h) +
               " does not end in a CSA; accepted: theta_csa<number>, e.g. theta_csa0.2");
    e.csaColumns.push_back(a);
    if (close(a, csaPercent)) theta = static_cast<int>(i);
  }
  for (const char* name : {"cov", "realization", "ks", "s1"})
    if (column(name) < 0)
      badInput(path + ":" + std::to_string(lineNo) + ": no column " + yaml::quoted(name) + "; accepted: " + columns);
  if (theta < 0) {
    std::string have;
    for (double a : e.csaColumns) have += (have.empty() ? "" : ", ") + yaml::formatNumber(a);
    badInput(path + ":" + std::to_string(lineNo) + ": no column theta_csa" + yaml::formatNumber(csaPercent) +
             " for degradation.csa_percent " + yaml::formatNumber(csaPercent) +
             "; accepted: a CSA with a theta column (this file has " + (have.empty() ? "none" : have) + ")");
  }
  const int cCov = column("cov"), cReal = column("realization"), cKs = column("ks"), cS1 = column("s1"),
            cDf = column("delta_f");
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != header.size())
      badInput(path + ":" + std::to_string(lineNo) + ": " + std::to_string(f.size()) + " fields; accepted: " +
               std::to_string(header.size()) + " fields as in the header");
    auto number = [&](int c) {
      double x = 0;
      if (!parseCsvNumber(f[static_cast<std::size_t>(c)], x))
        badInput(path + ":" + std::to_string(lineNo) + ": column " + header[static_cast<std::size_t>(c)] + ": " +
                 yaml::quoted(f[static_cast<std::size_t>(c)]) + " is not a number; accepted: a decimal number or nan");
      return x;
    };
    const double c = number(cCov);
    if (!std::isfinite(c))
      badInput(path + ":" + std::to_string(lineNo) + ": column cov is nan; accepted: a COV in [0, 1]");
    if (!close(c, cov)) {
      ++e.otherCov;
      continue;
    }
    FatigueParameterSet p;
    const double r = number(cReal);
    if (!std::isfinite(r) || r < 0 || r != std::floor(r))
      badInput(path + ":" + std::to_string(lineNo) + ": column realization: " + yaml::quoted(f[static_cast<std::size_t>(cReal)]) +
               " is not a realization index; accepted: an integer >= 0");
    p.realization = static_cast<std::int64_t>(r);
    p.label = "realization " + std::to_string(p.realization);
    p.ks = number(cKs);
    p.s1 = number(cS1);
    p.theta = number(theta);
    p.deltaF = cDf >= 0 ? number(cDf) : std::numeric_limits<double>::quiet_NaN();
    if (!(p.ks > 0) || !std::isfinite(p.s1) || !(p.theta > 0)) {
      ++e.skippedNan;
      continue;
    }
    if (!std::isfinite(p.deltaF)) p.deltaF = defaultDeltaF;
    if (!(p.deltaF > 0 && p.deltaF <= 1))
      badInput(path + ":" + std::to_string(lineNo) + ": column delta_f: " + yaml::formatNumber(p.deltaF) +
               " is out of range; accepted: a number in (0, 1] or nan");
    e.members.push_back(std::move(p));
  }
  if (e.members.empty())
    badInput(path + ": no usable row at cov " + yaml::formatNumber(cov) + " (" + std::to_string(e.otherCov) +
             " rows of other COV levels, " + std::to_string(e.skippedNan) +
             " with nan ks, s1 or theta); accepted: at least one row of degradation.cov with finite ks > 0, s1 and theta > 0");
  return e;
}

SeismicEnsemble readSeismicEnsemble(const std::string& path, double cov, double csaPercent, double defaultDeltaF) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) badInput(path + ": the ensemble file does not exist or is not a file; accepted: a CSV file");
  if (fs::file_size(path, ec) > yaml::kMaxFileBytes * 16)
    badInput(path + ": the ensemble file is larger than 16 MiB; accepted: a CSV of fatigue parameters");
  std::ifstream in(path, std::ios::binary);
  if (!in) badInput(path + ": cannot read the ensemble file; accepted: a readable CSV file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseSeismicEnsemble(path, text.str(), cov, csaPercent, defaultDeltaF);
}

SeismicSpec loadSeismicConfig(const std::string& path, const SeismicLoadOptions& options) {
  return buildSpec(yaml::readYamlFile(path, "seismic file"), options);
}

SeismicSpec parseSeismicConfig(const std::string& path, std::string text, const SeismicLoadOptions& options) {
  return buildSpec(yaml::parseYamlText(path, std::move(text)), options);
}

TurbineSpec loadTurbineFile(const std::string& path) { return buildTurbine(yaml::readYamlFile(path, "turbine file")); }

TurbineSpec parseTurbineText(const std::string& path, std::string text) {
  return buildTurbine(yaml::parseYamlText(path, std::move(text)));
}

std::vector<std::string> seismicKeyPaths() { return yaml::keyPaths(kSchema); }

const char* toString(PySpringModel m) {
  switch (m) {
    case PySpringModel::PySimple1: return "pysimple1";
    case PySpringModel::ApiElastic: return "api_elastic";
    case PySpringModel::Linear: return "linear";
  }
  return "?";
}
const char* toString(ApiLoading l) { return l == ApiLoading::Cyclic ? "cyclic" : "static"; }
const char* toString(Foundation f) { return f == Foundation::Springs ? "springs" : "fixed"; }

}  // namespace sgf
