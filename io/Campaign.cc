#include "Campaign.h"

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "CostEstimate.h"
#include "Cpus.h"
#include "Error.h"
#include "YamlSchema.h"
#include "YamlTree.h"

#ifndef SGF_MATERIALS_DIR
#define SGF_MATERIALS_DIR ""
#endif

namespace sgf {

namespace fs = std::filesystem;
using yaml::Document;
using yaml::MapReader;
using yaml::Node;
using yaml::Range;

namespace {

// Accepted ranges shared by the keys and the parameters a point may set. The bounds are where the method
// stops being a test of sand (tests/core/stability.md): below k = 1e5 1/m the grains overlap by tens of
// percent, and time steps above c = 0.85 are unstable for every rolling stiffness.
const Range kStiffnessRange = Range::closed(1e5, 1e12, "1/m");
const Range kTimeStepFactorRange = Range{0, 0.85, true, false, ""};

// Every key of schema 1, section by section, but for the campaign types' own sections (their rows in
// kTypeRows add them after "campaign"): the readers below refuse anything else, and a key typed in the
// wrong section is suggested where it belongs. io/campaign-reference.md documents each one.
const yaml::KeyIndex kCommonSchema = {
    {"",
     {"schema", "campaign", "material", "sample", "contact", "consolidation", "test", "numerics", "outputs",
      "checkpoint"}},
    {"campaign", {"name", "type", "seed", "output"}},
    {"material", {"file", "name", "psd", "specific_gravity", "e_max", "e_min"}},
    {"sample",
     {"cov", "realizations", "particles", "cell_policy", "cell_size_mm", "drawing", "d_fines_mm",
      "cloud_solid_fraction", "target_standard_error", "min_realizations", "packing", "packing_format",
      "packing_cell_mm"}},
    {"contact",
     {"file", "law", "k_per_m", "young_modulus_MPa", "combination", "shear_ratio", "friction_deg", "rolling", "alpha_r",
      "eta_r", "twisting", "alpha_tw", "eta_tw"}},
    {"consolidation",
     {"sigma0_kPa", "e0", "initial_friction_deg", "friction_factor", "friction_step_deg", "min_friction_deg",
      "rolling_during_compression", "pressure_tolerance", "unbalanced_tolerance", "max_strain_per_step", "max_steps",
      "damping", "mode", "restabilise_steps", "restabilise_change"}},
    {"test",
     {"csa_percent", "frequency_Hz", "time_scaling", "target_inertial_number", "scale_each_csa", "max_cycles", "cycles_after_first",
      "delta_f", "p_ratio", "nu_criterion", "fractional_nu", "time_step_factor"}},
    {"numerics",
     {"density_kg_m3", "damping", "time_step_factor", "fixed_time_step_s", "skin_factor", "inertial_limit",
      "inertial_action", "particles_per_part", "threads"}},
    {"outputs", {"history_per_cycle", "packings", "fabric"}},
    {"checkpoint", {"interval_s"}},
};

const yaml::KeyIndex& schema();

const std::vector<std::string>& keysOf(const std::string& section) {
  for (const auto& [name, keys] : schema())
    if (name == section) return keys;
  throw Error(ErrorKind::Runtime, "campaign schema: no section " + section);
}

const std::vector<std::string> kMaterialFileKeys = {"name", "psd", "specific_gravity", "e_max", "e_min"};
// A contact-law file (io/materials/laws/NAME.yaml): a name, free provenance, and a contact map.
const std::vector<std::string> kLawFileKeys = {"name", "description", "provenance", "contact"};
constexpr const char* kBuiltinDefault = "ottawa_f65";
constexpr std::size_t kMaxSieves = 1000, kMaxCovLevels = 1000, kMaxCsa = 100;

std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string displayPath(const fs::path& p) { return p.lexically_normal().string(); }

// A campaign's relative paths are relative to its own folder, so a campaign can be run from anywhere.
fs::path besideCampaign(const std::string& campaignPath, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.is_absolute()) return rel;
  return fs::path(campaignPath).parent_path() / rel;
}

fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::vector<std::string> builtinNames(const std::string& sub = "") {
  std::set<std::string> names;
  for (const std::string& dir : builtinMaterialDirs()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / sub, ec))
      if (e.path().extension() == ".yaml") names.insert(e.path().stem().string());
  }
  return {names.begin(), names.end()};
}

// ---- material ----------------------------------------------------------------------------------------

void readPsd(const MapReader& m, MaterialSpec& out) {
  const std::string accepted = "a list of [size_mm, percent_finer] rows, at least 2 and at most 1000";
  const Node* psd = m.list("psd", kMaxSieves, accepted);
  if (!psd) m.failAt("psd", "is missing", accepted);
  if (psd->items.size() < 2) m.failAt("psd", "has only one row", accepted);
  const Document& doc = m.document();
  const std::string path = m.keyPath("psd");
  const Range size = Range::positive(1000, "mm"), percent = Range::closed(0, 100, "%");
  for (std::size_t i = 0; i < psd->items.size(); ++i) {
    const Node& row = psd->items[i];
    if (row.kind != Node::Kind::Sequence || row.items.size() != 2)
      yaml::fail(doc, row.mark, item(path, i), "is " + yaml::describe(row) + ", not a [size_mm, percent_finer] pair",
                 "two numbers: a sieve size in (0, 1000] mm and a percent finer in [0, 100]");
    const double d = readNumber(doc, row.items[0], item(item(path, i), 0), size);
    const double p = readNumber(doc, row.items[1], item(item(path, i), 1), percent);
    if (i > 0 && !(d * 1e-3 > out.sieveSize.back()))
      yaml::fail(doc, row.items[0].mark, item(item(path, i), 0),
                 "sieve size " + yaml::shorten(row.items[0].scalar) + " mm is not larger than the previous row's " +
                     yaml::formatNumber(out.sieveSize.back() * 1e3) + " mm",
                 "sieve sizes strictly increasing from fine to coarse");
    if (i > 0 && p < out.percentFiner.back())
      yaml::fail(doc, row.items[1].mark, item(item(path, i), 1),
                 "percent finer " + yaml::shorten(row.items[1].scalar) + " is below the previous row's " +
                     yaml::formatNumber(out.percentFiner.back()),
                 "percent finer non-decreasing with sieve size");
    out.sieveSize.push_back(d * 1e-3);
    out.percentFiner.push_back(p);
  }
  if (out.percentFiner.back() != 100) {
    const Node& last = psd->items.back().items[1];
    yaml::fail(doc, last.mark, item(item(path, psd->items.size() - 1), 1),
               "the coarsest sieve has " + yaml::shorten(last.scalar) + " % finer", "100 at the last (coarsest) sieve");
  }
}

// The keys a material file and an inline material share.
void readMaterialBody(const MapReader& m, MaterialSpec& out, const std::string& defaultName) {
  out.name = m.string("name", defaultName);
  readPsd(m, out);
  out.specificGravity = m.number("specific_gravity", 2.65, Range::positive(10));
  if (m.has("e_max")) out.eMax = m.number("e_max", 0, Range::positive(5));
  if (m.has("e_min")) out.eMin = m.number("e_min", 0, Range::positive(5));
  if (out.eMax && out.eMin && !(*out.eMin < *out.eMax))
    m.failAt("e_min", yaml::formatNumber(*out.eMin) + " is not below e_max " + yaml::formatNumber(*out.eMax),
             "e_min < e_max");
}

MaterialSpec readMaterialFile(const std::string& path, const std::string& defaultName) {
  const Document doc = yaml::readYamlFile(path, "material file");
  if (doc.root.isNull()) yaml::fail(doc, doc.root.mark, "", "the material file is empty", "a map with at least 'psd'");
  const MapReader m(doc, &doc.root, "", kMaterialFileKeys);
  MaterialSpec out;
  readMaterialBody(m, out, defaultName);
  out.source = path;
  return out;
}

MaterialSpec readMaterial(const MapReader& root, const std::string& campaignPath) {
  const MapReader m = root.section("material", keysOf("material"));
  const std::string accepted = "either 'file' (a YAML file or a built-in name such as " + std::string(kBuiltinDefault) +
                               ") or an inline 'psd' table";
  std::string file = kBuiltinDefault;  // no material section: the project's default sand
  if (m.has("file")) {
    for (const char* inlineKey : {"name", "psd", "specific_gravity", "e_max", "e_min"})
      if (m.has(inlineKey)) m.failAt(inlineKey, "is given together with 'file'", accepted + ", not both");
    file = m.string("file", "");
  } else if (m.has("psd")) {
    MaterialSpec out;
    readMaterialBody(m, out, "inline");
    out.source = "inline";
    return out;
  } else if (root.has("material")) {
    root.failAt("material", "has neither 'file' nor 'psd'", accepted);
  }

  // A word without '/' or '.' names a built-in material; anything else is a path.
  const bool builtin = file.find('/') == std::string::npos && file.find('.') == std::string::npos;
  if (builtin) {
    for (const std::string& dir : builtinMaterialDirs()) {
      const fs::path p = fs::path(dir) / (file + ".yaml");
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return readMaterialFile(displayPath(p), file);
    }
    const std::vector<std::string> names = builtinNames();
    std::string hint;
    if (auto near = yaml::nearest(file, names)) hint = "did you mean '" + *near + "'?";
    m.failAt("file",
             yaml::quoted(file) + " is not a built-in material (searched " +
                 yaml::joinChoices(builtinMaterialDirs(), " and ") + ")",
             "a YAML file relative to the campaign's folder, or a built-in name: " +
                 (names.empty() ? std::string("none installed") : yaml::joinChoices(names)),
             hint);
  }
  const std::string resolved = displayPath(besideCampaign(campaignPath, file));
  std::error_code ec;
  if (!fs::exists(resolved, ec))
    m.failAt(
        "file", yaml::quoted(file, 200) + " does not exist (looked for " + yaml::shorten(resolved, 200) + ")",
        "a YAML file relative to the campaign's folder, or a built-in name such as " + std::string(kBuiltinDefault));
  return readMaterialFile(resolved, fs::path(file).stem().string());
}

// ---- sections ------------------------------------------------------------------------------------------

void readCampaignSection(const MapReader& root, const LoadOptions& options, CampaignSpec& spec) {
  const MapReader m = root.section("campaign", keysOf("campaign"));
  const std::string nameRule = "1 to 64 letters, digits, '_', '-' or '.', not starting with '.' or '-'";
  const std::string stem = fs::path(spec.sourcePath).stem().string();
  spec.name = m.string("name", stem);
  const bool nameOk = !spec.name.empty() && spec.name.size() <= 64 && spec.name[0] != '.' && spec.name[0] != '-' &&
                      std::all_of(spec.name.begin(), spec.name.end(), [](char c) {
                        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                      });
  if (!nameOk) {
    if (m.has("name")) m.failAt("name", yaml::quoted(spec.name) + " is not a valid campaign name", nameRule);
    m.failAt("name",
             "the default name from the file name, " + yaml::quoted(spec.name) + ", is not a valid campaign name",
             "set campaign.name to " + nameRule);
  }

  // The type was read first (readDesign); here it is only checked for what a typo looks like.
  const std::string type = m.string("type", "sweep");
  if (!campaignTypeNamed(type)) {
    std::vector<std::string> names;
    for (const CampaignTypeInfo& t : campaignTypes()) names.push_back(t.name);
    const auto near = yaml::nearest(type, names);
    m.failAt("type", yaml::quoted(type) + " is not a campaign type", yaml::joinChoices(names),
             near ? "did you mean '" + *near + "'?" : "");
  }
  spec.seed = m.unsignedInteger("seed", 1);

  // The store: --output wins, else campaign.output (relative to the campaign's folder), else <name>.h5.
  fs::path store;
  if (!options.outputOverride.empty()) {
    store = options.outputOverride;
  } else {
    const std::string out = m.string("output", spec.name + ".h5");
    if (out.empty()) m.failAt("output", "is empty", "a file path for the HDF5 store");
    store = besideCampaign(spec.sourcePath, out);
  }
  spec.storePath = displayPath(store);
  const std::string accepted = "a file path in an existing folder";
  if (spec.storePath.empty() || spec.storePath.back() == '/') {
    if (!options.outputOverride.empty())
      badInput("--output: '" + options.outputOverride + "' is a folder; accepted: " + accepted);
    m.failAt("output", yaml::quoted(spec.storePath, 200) + " is a folder", accepted);
  }
  const fs::path parent = fs::path(spec.storePath).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    const std::string what = "the store's folder " + yaml::quoted(parent.string(), 200) + " does not exist";
    if (!options.outputOverride.empty()) badInput("--output: " + what + "; accepted: " + accepted);
    m.failAt("output", what, accepted);
  }
}

void readSample(const MapReader& root, CampaignSpec& spec) {
  const MapReader m = root.section("sample", keysOf("sample"));
  SamplingSpec& s = spec.sample;
  const std::size_t sieves = spec.material.sieveSize.size();
  const std::string accepted =
      "a list of COVs, each a number in [0, 1] or a list of " + std::to_string(sieves) + " numbers (one per sieve)";
  const Range covRange = Range::closed(0, 1);
  if (const Node* list = m.list("cov", kMaxCovLevels, accepted)) {
    const Document& doc = m.document();
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const Node& n = list->items[i];
      const std::string path = item(m.keyPath("cov"), i);
      CovLevel level;
      if (n.kind == Node::Kind::Sequence) {
        if (n.items.size() != sieves)
          yaml::fail(doc, n.mark, path,
                     "has " + std::to_string(n.items.size()) + " per-sieve values for a PSD of " +
                         std::to_string(sieves) + " sieves",
                     accepted);
        double sum = 0;
        for (std::size_t j = 0; j < n.items.size(); ++j) {
          level.perSieve.push_back(readNumber(doc, n.items[j], item(path, j), covRange));
          sum += level.perSieve.back();
        }
        level.value = sum / static_cast<double>(sieves);
      } else {
        if (n.kind != Node::Kind::Scalar)
          yaml::fail(doc, n.mark, path, "is " + yaml::describe(n) + ", not a COV", accepted);
        level.value = readNumber(doc, n, path, covRange);
      }
      // Two levels with one seed key would draw identical samples: refuse rather than duplicate work.
      for (std::size_t j = 0; j < s.cov.size(); ++j)
        if (s.cov[j].seedKey() == level.seedKey())
          yaml::fail(doc, n.mark, path,
                     "repeats cov[" + std::to_string(j) + "] (both " + yaml::formatNumber(level.value) +
                         (level.perSieve.empty() ? "" : " on average over the sieves, which seeds the random streams") +
                         ")",
                     "distinct COV levels");
      s.cov.push_back(std::move(level));
    }
  } else {
    s.cov = {CovLevel{0.05, {}}};
  }
  // One count for every level, or one per level (the paper: 30, and 50 at its widest COV).
  if (const Node* n = m.value("realizations"); n && n->kind == Node::Kind::Sequence) {
    const std::string accepted = "an integer in [1, 1000000], or a list of " + std::to_string(s.cov.size()) +
                                 " such integers (one per cov level)";
    if (n->items.size() != s.cov.size())
      yaml::fail(m.document(), n->mark, m.keyPath("realizations"),
                 "has " + std::to_string(n->items.size()) + " counts for " + std::to_string(s.cov.size()) +
                     " cov levels",
                 accepted);
    s.realizations = 0;
    for (std::size_t i = 0; i < n->items.size(); ++i) {
      s.realizationsPerLevel.push_back(
          readInteger(m.document(), n->items[i], item(m.keyPath("realizations"), i), 1, 1'000'000));
      s.realizations = std::max(s.realizations, s.realizationsPerLevel.back());
    }
  } else {
    s.realizations = m.integer("realizations", 10, 1, 1'000'000);
  }
  s.particles = m.integer("particles", 3000, kMinParticles, kMaxParticles);
  s.cellPolicy =
      static_cast<CellPolicy>(m.choice("cell_policy", 0, {"particles", "fixed_cell", "fixed_cell_and_count"}));
  s.cellSize = 1e-3 * m.number("cell_size_mm", 4, Range::positive(1000, "mm"));
  s.drawing = m.choice("drawing", 0, {"mass", "number"}) == 0 ? SizeBasis::Mass : SizeBasis::Number;
  s.dFines = 1e-3 * m.number("d_fines_mm", 0.075, Range::positive(1000, "mm"));
  s.cloudSolidFraction = m.number("cloud_solid_fraction", 0.3, Range::closed(0.01, 0.6));
  s.targetStandardError = m.number("target_standard_error", 0, Range{0, 1, false, true, ""});
  s.minRealizations = m.integer("min_realizations", 5, 2, 1'000'000);

  // The cloud is compressed to the target, so it must start looser than e0's solid fraction.
  const double target = 1 / (1 + spec.consolidation.e0);
  if (!(s.cloudSolidFraction < target))
    m.failAt("cloud_solid_fraction",
             yaml::formatNumber(s.cloudSolidFraction) + " is not below the target solid fraction 1/(1 + e0) = " +
                 yaml::formatNumber(std::round(target * 1e4) / 1e4),
             "a cloud looser than the consolidated sample");
}

// The contact keys of one map, each falling back to the value `c` already holds (the defaults, or a law file's).
void readContactBody(const MapReader& m, ContactSpec& c) {
  c.law = m.choice("law", c.law == StiffnessLaw::PressureScaled ? 0 : 1, {"pressure_scaled", "young"}) == 0
              ? StiffnessLaw::PressureScaled
              : StiffnessLaw::Young;
  c.k = m.number("k_per_m", c.k, kStiffnessRange);
  c.youngModulus = 1e6 * m.number("young_modulus_MPa", c.youngModulus / 1e6, Range::closed(1, 1e7, "MPa"));
  c.combination = m.choice("combination", c.combination == StiffnessCombination::Series ? 0 : 1,
                           {"series", "harmonic_mean"}) == 0
                      ? StiffnessCombination::Series
                      : StiffnessCombination::HarmonicMean;
  c.shearRatio = m.number("shear_ratio", c.shearRatio, Range::positive(1));
  c.frictionDeg = m.number("friction_deg", c.frictionDeg, Range::closed(0, 89, "degrees"));
  c.rolling = m.boolean("rolling", c.rolling);
  c.alphaR = m.number("alpha_r", c.alphaR, Range::closed(0, 100));
  c.etaR = m.number("eta_r", c.etaR, Range::closed(0, 10));
  c.twisting = m.boolean("twisting", c.twisting);
  c.alphaTw = m.number("alpha_tw", c.alphaTw, Range::closed(0, 100));
  c.etaTw = m.number("eta_tw", c.etaTw, Range::closed(0, 10));
}

// contact.file names a law (a built-in name from io/materials/laws/, or a path beside the campaign) whose
// values the campaign's other contact keys may override.
void readContactFile(const MapReader& m, const std::string& campaignPath, ContactSpec& c) {
  const std::string file = m.string("file", "");
  const bool builtin = file.find('/') == std::string::npos && file.find('.') == std::string::npos;
  std::string resolved;
  if (builtin) {
    for (const std::string& dir : builtinMaterialDirs()) {
      const fs::path p = fs::path(dir) / "laws" / (file + ".yaml");
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) { resolved = displayPath(p); break; }
    }
    if (resolved.empty()) {
      const std::vector<std::string> names = builtinNames("laws");
      std::string hint;
      if (auto near = yaml::nearest(file, names)) hint = "did you mean '" + *near + "'?";
      m.failAt("file", yaml::quoted(file) + " is not a built-in contact law",
               "a YAML law file relative to the campaign's folder, or a built-in name: " +
                   (names.empty() ? std::string("none installed") : yaml::joinChoices(names)),
               hint);
    }
  } else {
    resolved = displayPath(besideCampaign(campaignPath, file));
    std::error_code ec;
    if (!fs::exists(resolved, ec))
      m.failAt("file", yaml::quoted(file, 200) + " does not exist (looked for " + yaml::shorten(resolved, 200) + ")",
               "a YAML law file relative to the campaign's folder, or a built-in name");
  }
  const Document doc = yaml::readYamlFile(resolved, "contact law file");
  if (doc.root.isNull()) yaml::fail(doc, doc.root.mark, "", "the contact law file is empty", "a map with 'contact'");
  const MapReader top(doc, &doc.root, "", kLawFileKeys);
  if (!top.has("contact")) top.failAt("contact", "is missing", "a contact map with the keys of a campaign's contact section");
  std::vector<std::string> keys = keysOf("contact");
  keys.erase(std::find(keys.begin(), keys.end(), "file"));
  readContactBody(top.section("contact", keys), c);
  c.lawName = top.string("name", fs::path(file).stem().string());
  c.lawSource = resolved;
}

void readContact(const MapReader& root, const std::string& campaignPath, ContactSpec& c) {
  const MapReader m = root.section("contact", keysOf("contact"));
  if (m.has("file")) {
    readContactFile(m, campaignPath, c);
    for (const std::string& key : keysOf("contact"))
      if (key != "file" && m.has(key)) c.overridden.push_back(key);
  }
  readContactBody(m, c);
}

void readConsolidation(const MapReader& root, ConsolidationSpec& c) {
  const MapReader m = root.section("consolidation", keysOf("consolidation"));
  c.sigma0 = 1e3 * m.number("sigma0_kPa", 100, Range::closed(1, 1e5, "kPa"));
  c.e0 = m.number("e0", 0.608, Range::positive(3));
  c.initialFrictionDeg = m.number("initial_friction_deg", 30, Range::closed(0, 89, "degrees"));
  c.frictionFactor = m.number("friction_factor", 0.7, Range{0, 1, true, true, ""});
  c.frictionStepDeg = m.number("friction_step_deg", 0, Range::closed(0, 89, "degrees"));
  c.minFrictionDeg = m.number("min_friction_deg", 0.5, Range::closed(0, 89, "degrees"));
  c.rollingDuringCompression = m.boolean("rolling_during_compression", false);
  c.pressureTolerance = m.number("pressure_tolerance", 0.01, Range::positive(0.5));
  c.unbalancedTolerance = m.number("unbalanced_tolerance", 1e-3, Range::positive(1));
  c.maxStrainPerStep = m.number("max_strain_per_step", 1e-4, Range::positive(0.1));
  c.maxSteps = m.integer("max_steps", 2'000'000, 1, 1'000'000'000'000);
  c.damping = m.has("damping") ? m.number("damping", 0.2, Range{0, 1, false, true, ""}) : -1;
  c.mode = m.choice("mode", 0, {"reconsolidate", "as_is"}) == 0 ? ConsolidationMode::Reconsolidate : ConsolidationMode::AsIs;
  c.restabiliseSteps = m.integer("restabilise_steps", 100'000, 1000, 1'000'000'000'000, "steps");
  c.restabiliseChange = m.number("restabilise_change", 0.002, Range::closed(0, 1));
}

// ---- sample.packing: the user's own samples ------------------------------------------------------------

// One file read, checked and described: its format, cell, e, d50 and the largest overlap (through an
// engine with the campaign's law, which also applies the engine's own cell-size check).
ImportedPacking describePacking(const std::string& path, PackingFormat format, const CampaignSpec& spec) {
  const PackingRead read = readPacking(path, format, spec.sample.packingCell);
  const Packing& p = read.packing;
  ImportedPacking f;
  f.path = path;
  f.format = read.format;
  f.detected = format == PackingFormat::Auto;
  f.cellFromFile = read.cellFromFile;
  f.particles = p.radius.size();
  f.cell = p.cell;
  f.voidRatio = voidRatio(p);
  f.d50 = massMedianDiameter(p);
  f.minRadius = *std::min_element(p.radius.begin(), p.radius.end());
  f.meanParticleVolume = 0;
  for (double r : p.radius) f.meanParticleVolume += 4.0 / 3.0 * M_PI * r * r * r / static_cast<double>(f.particles);
  f.wrapped = read.wrapped;
  f.fingerprint = packingFingerprint(path);
  EngineSettings settings = engineSettings(spec);
  settings.particlesPerPart = 0;
  settings.threads = 1;
  try {
    Engine engine(PeriodicCell(p.cell), settings, contactParams(spec));
    for (std::size_t i = 0; i < f.particles; ++i) engine.addParticle(p.position[i], p.radius[i], i);
    engine.prepare();
    f.maxOverlap = engine.maxRelativeOverlap();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadInput) throw;
    badInput(path + ": " + e.what());
  }
  if (f.maxOverlap > kMaxImportedOverlap) {
    char text[240];
    std::snprintf(text, sizeof text,
                  ": grains overlap heavily: the largest overlap is %.3g %% of the smaller radius; accepted: at most "
                  "%.3g %% (a packing in equilibrium overlaps by well under 1 %%)",
                  100 * f.maxOverlap, 100 * kMaxImportedOverlap);
    badInput(path + text);
  }
  if (f.particles < static_cast<std::size_t>(kMinParticles))
    badInput(path + ": has " + std::to_string(f.particles) + " particles; accepted: at least " +
             std::to_string(kMinParticles));
  return f;
}

void readPackings(const MapReader& root, const LoadOptions& options, CampaignSpec& spec) {
  const MapReader m = root.section("sample", keysOf("sample"));
  const MapReader cons = root.section("consolidation", keysOf("consolidation"));
  SamplingSpec& s = spec.sample;
  std::vector<std::string> files;
  if (!options.packingOverride.empty()) {
    files.push_back(options.packingOverride);
  } else if (const Node* n = m.value("packing")) {
    const std::string accepted = "a packing file, or a list of them (one sample each)";
    if (n->kind == Node::Kind::Scalar) {
      files.push_back(displayPath(besideCampaign(spec.sourcePath, n->scalar)));
    } else {
      const Node* list = m.list("packing", 100'000, accepted);
      for (const Node& item : list->items) {
        if (item.kind != Node::Kind::Scalar || item.scalar.empty())
          yaml::fail(m.document(), item.mark, m.keyPath("packing"), "has an item that is not a file name", accepted);
        files.push_back(displayPath(besideCampaign(spec.sourcePath, item.scalar)));
      }
      if (files.empty()) m.failAt("packing", "is an empty list", accepted);
    }
  }
  if (files.empty()) {
    for (const char* key : {"packing_format", "packing_cell_mm"})
      if (m.has(key)) m.failAt(key, "has no effect without sample.packing", "sample.packing: FILE, or no " + std::string(key));
    if (spec.consolidation.mode == ConsolidationMode::AsIs)
      cons.failAt("mode", "as_is keeps an imported packing, and there is none", "reconsolidate, or sample.packing: FILE");
    return;
  }
  // A campaign that names its packings refuses the generator's keys; --packing on the command line
  // replaces the generated sample of any campaign, whose generator keys are then not used.
  const bool fromKey = options.packingOverride.empty();
  for (const char* key : {"particles", "cell_policy", "cell_size_mm", "cloud_solid_fraction", "drawing"})
    if (fromKey && m.has(key)) m.failAt(key, "is set by the packing file (sample.packing)", "no sample." + std::string(key));
  if (fromKey && s.cov.size() > 1) m.failAt("cov", "has several levels, and sample.packing's samples have no PSD to perturb",
                                 "one level (or no cov) with sample.packing");
  if (fromKey && m.has("realizations") && s.realizations != static_cast<std::int64_t>(files.size()))
    m.failAt("realizations", "is not the number of files in sample.packing (" + std::to_string(files.size()) + ")",
             "no realizations, or one per packing file");
  s.cov = {CovLevel{0, {}}};
  s.realizations = static_cast<std::int64_t>(files.size());
  s.realizationsPerLevel.clear();

  std::string formatName = options.packingFormatOverride;
  if (formatName.empty()) formatName = kPackingFormatNames[m.choice("packing_format", 0, kPackingFormatNames)];
  const auto known = std::find(kPackingFormatNames.begin(), kPackingFormatNames.end(), formatName);
  if (known == kPackingFormatNames.end())
    badInput("--packing-format: '" + formatName + "' is not a packing format; accepted: " +
             yaml::joinChoices(kPackingFormatNames));
  const auto format = static_cast<PackingFormat>(known - kPackingFormatNames.begin());
  if (const Node* n = m.value("packing_cell_mm")) {
    const std::string accepted = "3 edges [Lx, Ly, Lz] or the 9 entries of H row by row, in mm";
    const Node* list = m.list("packing_cell_mm", 9, accepted);
    if (list->items.size() != 3 && list->items.size() != 9)
      yaml::fail(m.document(), n->mark, m.keyPath("packing_cell_mm"), "has " + std::to_string(list->items.size()) + " numbers", accepted);
    std::vector<double> v;
    for (std::size_t i = 0; i < list->items.size(); ++i)
      v.push_back(1e-3 * readNumber(m.document(), list->items[i], item(m.keyPath("packing_cell_mm"), i),
                                    list->items.size() == 3 ? Range::positive(1e6, "mm") : Range::closed(-1e6, 1e6, "mm")));
    Mat3 h = Mat3::Zero();
    if (v.size() == 3) h.diagonal() << v[0], v[1], v[2];
    else
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) h(a, b) = v[3 * a + b];
    if (!(h.determinant() > 0)) m.failAt("packing_cell_mm", "has det H <= 0", accepted + ", with det H > 0");
    s.packingCell = h;
  }
  for (const std::string& file : files) s.packings.push_back(describePacking(file, format, spec));
  s.particles = static_cast<std::int64_t>(s.packings.front().particles);
}

void readTest(const MapReader& root, const NumericsSpec& numerics, CyclicTestSpec& t) {
  const MapReader m = root.section("test", keysOf("test"));
  const Range csaRange = Range{0, 10, true, false, "%"};
  const std::string accepted = "a list of distinct strain amplitudes, each " + csaRange.text();
  if (const Node* list = m.list("csa_percent", kMaxCsa, accepted)) {
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const std::string path = item(m.keyPath("csa_percent"), i);
      const double csa = 1e-2 * readNumber(m.document(), list->items[i], path, csaRange);
      for (std::size_t j = 0; j < t.csa.size(); ++j)
        if (t.csa[j] == csa)
          yaml::fail(m.document(), list->items[i].mark, path, "repeats csa_percent[" + std::to_string(j) + "]",
                     accepted);
      t.csa.push_back(csa);
    }
  } else {
    t.csa = {0.001, 0.002, 0.004};
  }
  t.frequency = m.number("frequency_Hz", 0.0083, Range::positive(1e6, "Hz"));
  // The default loading (chosen by the full-size error studies, defaultTargetInertialNumber): each CSA
  // time-scaled on its own to the inertial number its amplitude tolerates. A campaign that names its
  // frequency and no scaling runs at that frequency, as written.
  const int scalingDefault = m.has("frequency_Hz") ? 0 : 1;
  t.timeScaling = static_cast<TimeScaling>(m.choice("time_scaling", scalingDefault, {"none", "frequency", "density"}));
  t.targetInertialNumber = m.number("target_inertial_number", 0, Range::positive(1));
  if (m.has("scale_each_csa") && m.boolean("scale_each_csa", true) && t.timeScaling == TimeScaling::None)
    m.failAt("scale_each_csa", "has no effect with test.time_scaling: none", "test.time_scaling: frequency or density");
  t.scaleEachCsa = t.timeScaling != TimeScaling::None && m.boolean("scale_each_csa", true);
  t.maxCycles = m.integer("max_cycles", 200, 1, 100'000, "cycles");
  t.cyclesAfterFirst = m.integer("cycles_after_first", 3, 0, 100'000, "cycles");
  t.deltaF = m.number("delta_f", 0.05, Range{0, 1, true, true, ""});
  t.pressureRatio = m.number("p_ratio", 0.05, Range{0, 1, true, true, ""});
  t.nuCriterion =
      m.choice("nu_criterion", 0, {"delta", "p_ratio"}) == 0 ? NuCriterion::Degradation : NuCriterion::PressureRatio;
  t.fractionalNu = m.boolean("fractional_nu", true);
  if (m.has("time_step_factor")) {
    t.timeStepFactor = m.number("time_step_factor", numerics.timeStepFactor, kTimeStepFactorRange);
    if (numerics.fixedTimeStep > 0)
      m.failAt("time_step_factor", "has no effect with numerics.fixed_time_step_s > 0",
               "numerics.fixed_time_step_s: 0, or no test.time_step_factor");
  }

  // A given target above the limit is refused here; the default target is capped at a given limit.
  if (t.timeScaling != TimeScaling::None && t.targetInertialNumber > 0)
    for (double csa : t.csa) {
      const double limit = numerics.inertialLimit > 0 ? numerics.inertialLimit : defaultTargetInertialNumber(csa);
      if (t.targetInertialNumber > limit)
        m.failAt("target_inertial_number",
                 yaml::formatNumber(t.targetInertialNumber) + " is above " +
                     (numerics.inertialLimit > 0 ? "numerics.inertial_limit " : "the default numerics.inertial_limit ") +
                     yaml::formatNumber(limit) + " at CSA " + yaml::formatNumber(100 * csa) + " %",
                 "a target at most numerics.inertial_limit (raise the limit explicitly to accept a faster test)");
    }
}

void readNumerics(const MapReader& root, NumericsSpec& n) {
  const MapReader m = root.section("numerics", keysOf("numerics"));
  n.density = m.number("density_kg_m3", 1e13, Range::closed(100, 1e20, "kg/m^3"));
  n.damping = m.number("damping", 0.2, Range{0, 1, false, true, ""});
  n.timeStepFactor = m.number("time_step_factor", 0.5, kTimeStepFactorRange);
  n.timeStepFactorGiven = m.has("time_step_factor");
  n.fixedTimeStep = m.number("fixed_time_step_s", 0, Range::closed(0, 1e6, "s"));
  n.skinFactor = m.number("skin_factor", 0.3, Range::positive(2));
  n.inertialLimit = m.number("inertial_limit", 0, Range::positive(1));
  n.inertialAction =
      m.choice("inertial_action", 0, {"warn", "fail"}) == 0 ? InertialAction::Warn : InertialAction::Fail;
  n.particlesPerPart = m.integer("particles_per_part", 10000, 0, std::int64_t{1} << 40, "particles (0: never partition)");
  n.threads = 0;
  if (m.has("threads") && m.string("threads", "auto") != "auto") n.threads = m.integer("threads", 0, 1, 256, "threads, or auto");
}

void readOutputs(const MapReader& root, OutputsSpec& o) {
  const MapReader m = root.section("outputs", keysOf("outputs"));
  o.historyPerCycle = m.integer("history_per_cycle", 0, 0, 100'000, "samples per cycle");
  o.packings = m.boolean("packings", false);
  o.fabric = m.boolean("fabric", false);
}

void readCheckpoint(const MapReader& root, CheckpointSpec& c) {
  const MapReader m = root.section("checkpoint", keysOf("checkpoint"));
  c.interval = m.number("interval_s", 600, Range::closed(0, 1e7, "s"));
}

// Ranges of the parameters a point may set: the keys' own accepted ranges (readContact, readNumerics).
Range pointRange(const std::string& name) {
  if (name == "k_per_m") return kStiffnessRange;
  if (name == "friction_deg") return Range::closed(0, 89, "degrees");
  if (name == "eta_r") return Range::closed(0, 10);
  if (name == "alpha_r") return Range::closed(0, 100);
  if (name == "shear_ratio") return Range::positive(1);
  return Range{0, 1, false, true, ""};  // damping
}

std::vector<PointParameter> readPointParameters(const MapReader& m, const CampaignSpec& spec, bool withStart) {
  const std::string names = yaml::joinChoices(kPointParameterNames);
  const std::string accepted = "a list of {name, lo, hi" + std::string(withStart ? ", start" : "") +
                               ", log} maps, name one of " + names;
  const Node* list = m.list("parameters", kPointParameterNames.size(), accepted);
  if (!list) m.failAt("parameters", "is missing", accepted);
  std::vector<PointParameter> out;
  std::vector<std::string> keys = {"name", "lo", "hi", "log"};
  if (withStart) keys.push_back("start");
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string path = item(m.keyPath("parameters"), i);
    const MapReader p(m.document(), &list->items[i], path, keys, list->items[i].mark);
    PointParameter q;
    q.name = p.string("name", "");
    if (std::find(kPointParameterNames.begin(), kPointParameterNames.end(), q.name) == kPointParameterNames.end()) {
      const auto near = yaml::nearest(q.name, kPointParameterNames);
      p.failAt("name", yaml::quoted(q.name) + " is not a parameter a point can set", names,
               near ? "did you mean '" + *near + "'?" : "");
    }
    for (const PointParameter& o : out)
      if (o.name == q.name) p.failAt("name", yaml::quoted(q.name) + " is listed twice", "each parameter once");
    // A parameter the campaign's law does not use would only measure noise.
    if (q.name == "k_per_m" && spec.contact.law != StiffnessLaw::PressureScaled)
      p.failAt("name", "k_per_m is not used by contact.law: young", "contact.law: pressure_scaled, or another parameter");
    if ((q.name == "alpha_r" || q.name == "eta_r") && !spec.contact.rolling)
      p.failAt("name", q.name + " is not used with contact.rolling: false", "contact.rolling: true, or another parameter");
    const Range r = pointRange(q.name);
    if (!p.has("lo") || !p.has("hi")) p.failAt(p.has("lo") ? "hi" : "lo", "is missing", r.text());
    q.lo = p.number("lo", 0, r);
    q.hi = p.number("hi", 0, r);
    if (!(q.hi > q.lo)) p.failAt("hi", yaml::formatNumber(q.hi) + " is not above lo = " + yaml::formatNumber(q.lo), "hi > lo");
    q.logScale = p.boolean("log", false);
    if (q.logScale && !(q.lo > 0)) p.failAt("log", "true needs lo > 0", "log: false, or lo > 0");
    if (withStart) {
      q.start = p.number("start", q.logScale ? std::sqrt(q.lo * q.hi) : 0.5 * (q.lo + q.hi), Range::closed(q.lo, q.hi));
      if (!(q.start > q.lo && q.start < q.hi))
        p.failAt("start", yaml::formatNumber(q.start) + " is on a bound", "a start strictly between lo and hi");
    }
    out.push_back(q);
  }
  return out;
}

double settingOf(const CampaignSpec& spec, const std::string& name) {
  if (name == "time_step_factor") return spec.numerics.timeStepFactor;
  if (name == "test_time_step_factor") return testTimeStepFactor(spec);
  if (name == "target_inertial_number")  // a ladder sets one I for every CSA; its base is the largest CSA's
    return targetInertialNumberAt(spec, *std::max_element(spec.test.csa.begin(), spec.test.csa.end()));
  if (name == "particles") return static_cast<double>(spec.sample.particles);
  return spec.numerics.skinFactor;
}

// Ladders of numerical settings, one at a time around the campaign's own (analysis/README.md §9).
void readConvergence(const MapReader& root, CampaignSpec& spec) {
  const MapReader m = root.section("convergence", keysOf("convergence"));
  ConvergenceSpec& c = spec.convergence;
  c.seeds = m.integer("seeds", 8, 2, 1000);
  const std::string names = yaml::joinChoices(kConvergenceSettingNames);
  const std::string accepted = "a list of {name, values} maps, name one of " + names;
  const Node* list = m.list("settings", kConvergenceSettingNames.size(), accepted);
  if (!list) m.failAt("settings", "is missing", accepted);
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string path = item(m.keyPath("settings"), i);
    const MapReader q(m.document(), &list->items[i], path, {"name", "values"}, list->items[i].mark);
    ConvergenceLadder l;
    l.name = q.string("name", "");
    if (std::find(kConvergenceSettingNames.begin(), kConvergenceSettingNames.end(), l.name) ==
        kConvergenceSettingNames.end()) {
      const auto near = yaml::nearest(l.name, kConvergenceSettingNames);
      q.failAt("name", yaml::quoted(l.name) + " is not a setting a convergence study varies", names,
               near ? "did you mean '" + *near + "'?" : "");
    }
    for (const ConvergenceLadder& o : c.ladders)
      if (o.name == l.name) q.failAt("name", yaml::quoted(l.name) + " is listed twice", "each setting once");
    if (l.name == "particles" && spec.sample.cellPolicy == CellPolicy::FixedCell)
      q.failAt("name", "particles has no effect with sample.cell_policy: fixed_cell (N follows from the cell)",
               "sample.cell_policy: particles or fixed_cell_and_count, or another setting");
    if ((l.name == "time_step_factor" || l.name == "test_time_step_factor") && spec.numerics.fixedTimeStep > 0)
      q.failAt("name", l.name + " has no effect with numerics.fixed_time_step_s > 0",
               "numerics.fixed_time_step_s: 0, or another setting");
    if (l.name == "target_inertial_number" && spec.test.timeScaling == TimeScaling::None)
      q.failAt("name", "target_inertial_number has no effect with test.time_scaling: none",
               "test.time_scaling: frequency or density, or another setting");
    const Range range = l.name == "time_step_factor" || l.name == "test_time_step_factor" ? kTimeStepFactorRange
                        : l.name == "target_inertial_number" ? Range{0, 1, true, false, ""}
                        : l.name == "particles"              ? Range::closed(kMinParticles, kMaxParticles)
                                                             : Range{0, 2, true, false, ""};
    const std::string valuesAccepted = "a list of 2-20 distinct values, each " + range.text();
    const Node* values = q.list("values", 20, valuesAccepted);
    if (!values || values->items.size() < 2) q.failAt("values", "needs at least two values", valuesAccepted);
    for (std::size_t j = 0; j < values->items.size(); ++j) {
      const std::string vpath = item(q.keyPath("values"), j);
      const double v = l.name == "particles"
                           ? static_cast<double>(readInteger(m.document(), values->items[j], vpath, kMinParticles, kMaxParticles))
                           : readNumber(m.document(), values->items[j], vpath, range);
      if (std::find(l.values.begin(), l.values.end(), v) != l.values.end())
        yaml::fail(m.document(), values->items[j].mark, vpath, "repeats an earlier value", valuesAccepted);
      l.values.push_back(v);
    }
    const double own = settingOf(spec, l.name);
    if (l.name == "particles")
      l.reference = *std::max_element(l.values.begin(), l.values.end());
    else if (l.name == "skin_factor")
      l.reference = std::find(l.values.begin(), l.values.end(), own) != l.values.end() ? own : l.values.front();
    else
      l.reference = *std::min_element(l.values.begin(), l.values.end());
    PointParameter p;
    p.name = l.name;
    p.start = own;
    p.lo = *std::min_element(l.values.begin(), l.values.end());
    p.hi = *std::max_element(l.values.begin(), l.values.end());
    c.parameters.push_back(p);
    c.ladders.push_back(std::move(l));
  }
  std::vector<double> base;
  for (const PointParameter& p : c.parameters) base.push_back(p.start);
  c.points.push_back(base);
  for (std::size_t i = 0; i < c.ladders.size(); ++i)
    for (double v : c.ladders[i].values) {
      std::vector<double> point = base;
      point[i] = v;
      if (std::find(c.points.begin(), c.points.end(), point) == c.points.end()) c.points.push_back(point);
    }
}

// Morris, calibrate and convergence campaigns vary parameter points on the samples of one COV level.
void requireOneCovLevel(const MapReader& root, const CampaignSpec& spec) {
  if (spec.sample.cov.size() != 1)
    root.section("sample", keysOf("sample"))
        .failAt("cov", "has " + std::to_string(spec.sample.cov.size()) + " levels",
                "one COV level: a " + std::string(toString(spec.type)) +
                    " campaign varies parameters on the samples of one level");
}

void readMorris(const MapReader& root, CampaignSpec& spec, bool) {
  requireOneCovLevel(root, spec);
  const MapReader m = root.section("morris", keysOf("morris"));
  MorrisSpec& d = spec.morris;
  d.parameters = readPointParameters(m, spec, false);
  d.trajectories = m.integer("trajectories", 50, 2, 100'000);
  d.levels = m.integer("levels", 6, 2, 100);
  if (d.levels % 2 != 0) m.failAt("levels", std::to_string(d.levels) + " is odd", "an even number of levels (x + Δ stays on the grid)");
  d.campolongo = m.choice("selection", 0, {"random", "campolongo"}) == 1;
  d.candidates = m.integer("candidates", 0, 0, 100'000);
  if (d.campolongo && d.candidates != 0 && d.candidates < d.trajectories)
    m.failAt("candidates", std::to_string(d.candidates) + " is below trajectories", "0 (10 x trajectories) or >= trajectories");
  d.seeds = m.integer("seeds", 1, 1, 1000);
}

void readConvergenceSection(const MapReader& root, CampaignSpec& spec, bool) {
  requireOneCovLevel(root, spec);
  readConvergence(root, spec);
}

void readCalibrate(const MapReader& root, CampaignSpec& spec, bool testGaveCsa) {
  requireOneCovLevel(root, spec);
  const MapReader m = root.section("calibrate", keysOf("calibrate"));
  CalibrateSpec& d = spec.calibrate;
  d.parameters = readPointParameters(m, spec, true);
  const std::string accepted = "a list of {csa_percent, cycles, weight, csr, csr_weight, max_cycles} maps with distinct CSAs";
  const Node* list = m.list("targets", kMaxCsa, accepted);
  if (!list) m.failAt("targets", "is missing", accepted);
  if (testGaveCsa)
    root.section("test", keysOf("test"))
        .failAt("csa_percent", "is given in a calibrate campaign", "no test.csa_percent: the tests run at calibrate.targets' CSAs");
  spec.test.csa.clear();
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string path = item(m.keyPath("targets"), i);
    const MapReader t(m.document(), &list->items[i], path,
                      {"csa_percent", "cycles", "weight", "csr", "csr_weight", "max_cycles"}, list->items[i].mark);
    CalibrationTargetSpec x;
    if (!t.has("csa_percent") || !t.has("cycles")) t.failAt(t.has("cycles") ? "csa_percent" : "cycles", "is missing", accepted);
    x.csa = 1e-2 * t.number("csa_percent", 0, Range{0, 10, true, false, "%"});
    x.cycles = t.number("cycles", 0, Range::positive(1e6, "cycles"));
    x.weight = t.number("weight", 1, Range::closed(0, 1e6));
    x.csr = t.number("csr", 0, Range{0, 10, true, false, ""});
    x.csrWeight = t.number("csr_weight", x.csr > 0 ? 1 : 0, Range::closed(0, 1e6));
    if (x.csrWeight > 0 && !(x.csr > 0)) t.failAt("csr_weight", "is given without csr", "csr: the CSR to match, in (0, 10]");
    if (static_cast<double>(spec.test.maxCycles) <= x.cycles)
      t.failAt("cycles", yaml::formatNumber(x.cycles) + " is not below test.max_cycles = " + std::to_string(spec.test.maxCycles),
               "targets below the cycle cap (raise test.max_cycles)");
    x.maxCycles = t.integer("max_cycles", spec.test.maxCycles, 1, spec.test.maxCycles, "cycles");
    if (static_cast<double>(x.maxCycles) <= x.cycles)
      t.failAt("max_cycles", std::to_string(x.maxCycles) + " is not above the target's cycles " + yaml::formatNumber(x.cycles),
               "a cap above the target (a test censored below its target tells the optimiser nothing)");
    for (double csa : spec.test.csa)
      if (csa == x.csa) t.failAt("csa_percent", "repeats an earlier target's CSA", accepted);
    spec.test.csa.push_back(x.csa);
    spec.test.csaMaxCycles.push_back(x.maxCycles);
    d.targets.push_back(x);
  }
  d.seeds = m.integer("seeds", 2, 1, 1000);
  d.maxEvaluations = m.integer("max_evaluations", 60, static_cast<std::int64_t>(d.parameters.size()) + 1, 100'000);
  d.sizeTolerance = m.number("size_tolerance", 1e-3, Range::positive(10));
  d.initialStep = m.number("initial_step", 0.2, Range{0, 1, true, true, ""});
  d.censoredAsCap = m.choice("censored", 0, {"as_cap", "penalty"}) == 0;
  d.method = m.choice("method", 0, {"simplex", "gauss_newton"}) == 0 ? CalibrationMethod::Simplex
                                                                       : CalibrationMethod::GaussNewton;
  d.trustRadius = m.number("trust_radius", 0.15, Range{0, 1, true, true, ""});
}

// ---- campaign types ------------------------------------------------------------------------------------

const std::vector<PointParameter> kNoParameters;

// One row per type, in CampaignType order. A new type is a row here (its section's keys, its reader,
// its counts, its `check` line) and a row in mc/CampaignTypes.cc (its tasks, run and analysis).
struct TypeRow {
  CampaignTypeInfo info;
  std::vector<std::string> keys;  // of its own section
};

const std::vector<TypeRow>& typeRows() {
  static const std::vector<TypeRow> rows = {
      {{CampaignType::Sweep, "sweep", "", nullptr, [](const CampaignSpec&) -> const std::vector<PointParameter>& { return kNoParameters; },
        [](const CampaignSpec&) -> std::size_t { return 0; }, [](const CampaignSpec&) -> std::size_t { return 0; },
        sweepSamplesLine},
       {}},
      {{CampaignType::Morris, "morris", "morris", readMorris,
        [](const CampaignSpec& s) -> const std::vector<PointParameter>& { return s.morris.parameters; },
        [](const CampaignSpec& s) {
          return static_cast<std::size_t>(s.morris.trajectories) * (s.morris.parameters.size() + 1);
        },
        [](const CampaignSpec& s) { return static_cast<std::size_t>(s.morris.seeds); }, morrisSamplesLine},
       {"parameters", "trajectories", "levels", "selection", "candidates", "seeds"}},
      {{CampaignType::Calibrate, "calibrate", "calibrate", readCalibrate,
        [](const CampaignSpec& s) -> const std::vector<PointParameter>& { return s.calibrate.parameters; },
        [](const CampaignSpec& s) { return static_cast<std::size_t>(s.calibrate.maxEvaluations); },
        [](const CampaignSpec& s) { return static_cast<std::size_t>(s.calibrate.seeds); }, calibrateSamplesLine},
       {"parameters", "targets", "seeds", "max_evaluations", "size_tolerance", "initial_step", "censored", "method",
        "trust_radius"}},
      {{CampaignType::Convergence, "convergence", "convergence", readConvergenceSection,
        [](const CampaignSpec& s) -> const std::vector<PointParameter>& { return s.convergence.parameters; },
        [](const CampaignSpec& s) { return s.convergence.points.size(); },
        [](const CampaignSpec& s) { return static_cast<std::size_t>(s.convergence.seeds); }, convergenceSamplesLine},
       {"settings", "seeds"}},
  };
  return rows;
}

const yaml::KeyIndex& schema() {
  static const yaml::KeyIndex index = [] {
    yaml::KeyIndex k = kCommonSchema;
    auto at = std::find_if(k.begin(), k.end(), [](const auto& e) { return e.first == "campaign"; }) + 1;
    for (const TypeRow& r : typeRows()) {
      if (!*r.info.section) continue;
      k.front().second.push_back(r.info.section);
      at = k.insert(at, {r.info.section, r.keys}) + 1;
    }
    return k;
  }();
  return index;
}

// The type decides which sections a campaign may have; its own is read last, on the rest.
void readDesign(const MapReader& root, CampaignSpec& spec, bool testGaveCsa) {
  const MapReader c = root.section("campaign", keysOf("campaign"));
  const CampaignTypeInfo* type = campaignTypeNamed(c.string("type", "sweep"));
  spec.type = type ? type->type : CampaignType::Sweep;  // a typo is refused with the campaign section
  const char* name = toString(spec.type);
  for (const TypeRow& r : typeRows()) {
    const std::string other = r.info.section;
    if (!other.empty() && root.has(other) && r.info.type != spec.type)
      root.failAt(other, "is a section of campaign.type " + other + ", and this campaign is a " + name,
                  "campaign.type: " + other + ", or no " + other + " section");
  }
  if (const auto read = campaignTypeInfo(spec.type).read) read(root, spec, testGaveCsa);
}

// What the keys imply, refused here so that check, triaxial and a run refuse the same files before any DEM
// step: a fixed cell must hold a sample the generator can make, and the loading must give a finite time
// step and frequency. Each refusal names the key that decides it.
void checkDerived(const MapReader& root, const CampaignSpec& spec) {
  const CostEstimate plan = estimateCost(spec);
  const SamplingSpec& s = spec.sample;
  if (s.packings.empty() && s.cellPolicy == CellPolicy::FixedCell &&
      !(plan.particles >= kMinParticles && plan.particles <= kMaxParticles)) {
    // The cell edge that holds n grains of this material at e0.
    const auto edgeMm = [&](double n) {
      return yaml::formatNumber(std::round(1e3 * std::cbrt(n * plan.meanParticleVolume * (1 + spec.consolidation.e0)) * 1e3) / 1e3);
    };
    const MapReader m = root.section("sample", keysOf("sample"));
    m.failAt("cell_size_mm",
             "holds about " + yaml::formatNumber(std::round(plan.particles)) + " grains of " + spec.material.name +
                 " at e0 = " + yaml::formatNumber(spec.consolidation.e0) + ", outside [" +
                 std::to_string(kMinParticles) + ", " + std::to_string(kMaxParticles) + "]",
             "a cell of " + edgeMm(kMinParticles) + " to " + edgeMm(kMaxParticles) + " mm for this material");
  }
  for (std::size_t i = 0; i < plan.csaTimeStep.size(); ++i) {
    const double dt = plan.csaTimeStep[i], f = plan.csaFrequency[i], n = plan.csaStepsPerCycle[i];
    if (std::isfinite(dt) && dt > 0 && std::isfinite(f) && f > 0 && std::isfinite(n) && n >= 1) continue;
    const auto sig3 = [](double x) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", x);
      return std::string(text);
    };
    const bool fixed = spec.numerics.fixedTimeStep > 0;
    const MapReader m = root.section("numerics", keysOf("numerics"));
    m.failAt(fixed ? "fixed_time_step_s" : "density_kg_m3",
             std::string(fixed ? "" : "with contact.k_per_m and consolidation.sigma0_kPa ") + "gives a time step of " +
                 sig3(dt) + " s, " + sig3(n) + " steps per cycle of " + sig3(f) + " Hz at CSA " +
                 yaml::formatNumber(spec.test.csa[i] * 1e2) + " %",
             "settings whose time step is finite and shorter than a loading cycle");
  }
}

CampaignSpec buildSpec(const Document& doc, const LoadOptions& options) {
  const std::vector<std::string> sections(keysOf("").begin() + 1, keysOf("").end());
  const std::string top = "a map with 'schema: 1' and the sections " + yaml::joinChoices(sections, " and ");
  if (doc.root.isNull()) yaml::fail(doc, doc.root.mark, "", "the campaign file is empty", top);
  const MapReader root(doc, &doc.root, "", keysOf(""), doc.root.mark, &schema());

  CampaignSpec spec;
  spec.sourcePath = doc.path;
  spec.sourceText = doc.text;
  if (!root.has("schema"))
    yaml::fail(doc, doc.root.mark, "schema", "is missing", "schema: 1 as the version of this format");
  spec.schema = static_cast<int>(root.integer("schema", 0, 0, 1'000'000));
  if (spec.schema != kCampaignSchemaVersion)
    root.failAt("schema", "version " + std::to_string(spec.schema) + " is not supported by this sgf-mc",
                std::to_string(kCampaignSchemaVersion));

  // Sections in dependency order: the COV list needs the PSD's length, the cloud check e0, the test the
  // numerics; the campaign section last, so that no store path is looked at before the rest is valid.
  spec.material = readMaterial(root, spec.sourcePath);
  readConsolidation(root, spec.consolidation);
  readSample(root, spec);
  readContact(root, spec.sourcePath, spec.contact);
  readNumerics(root, spec.numerics);
  readPackings(root, options, spec);
  readTest(root, spec.numerics, spec.test);
  const MapReader testSection = root.section("test", keysOf("test"));
  readDesign(root, spec, testSection.has("csa_percent"));
  if (spec.sample.targetStandardError > 0) {
    const MapReader sample = root.section("sample", keysOf("sample"));
    if (spec.type != CampaignType::Sweep)
      sample.failAt("target_standard_error", "applies to sweeps, and this campaign is a " +
                                                 std::string(toString(spec.type)), "0, or campaign.type: sweep");
    if (spec.test.csa.size() > 16)
      sample.failAt("target_standard_error", "is checked per CSA for at most 16 CSAs, and there are " +
                                                 std::to_string(spec.test.csa.size()), "0, or at most 16 CSAs");
  }
  readOutputs(root, spec.outputs);
  readCheckpoint(root, spec.checkpoint);
  checkDerived(root, spec);
  readCampaignSection(root, options, spec);
  return spec;
}


}  // namespace

CampaignSpec loadCampaign(const std::string& path, const LoadOptions& options) {
  return buildSpec(yaml::readYamlFile(path, "campaign file"), options);
}

CampaignSpec parseCampaign(const std::string& path, std::string text, const LoadOptions& options) {
  return buildSpec(yaml::parseYamlText(path, std::move(text)), options);
}

ContactParams contactParams(const CampaignSpec& spec) {
  const ContactSpec& c = spec.contact;
  ContactParams p;
  p.law = c.law;
  p.k = c.k;
  p.sigma0 = spec.consolidation.sigma0;
  p.youngModulus = c.youngModulus;
  p.combination = c.combination;
  p.shearRatio = c.shearRatio;
  p.frictionDeg = c.frictionDeg;
  p.rolling = c.rolling;
  p.alphaR = c.alphaR;
  p.etaR = c.etaR;
  p.twisting = c.twisting;
  p.alphaTw = c.alphaTw;
  p.etaTw = c.etaTw;
  return p;
}

EngineSettings engineSettings(const CampaignSpec& spec) {
  const NumericsSpec& n = spec.numerics;
  EngineSettings s;
  s.density = n.density;
  s.damping = n.damping;
  s.timeStepFactor = n.timeStepFactor;
  s.fixedTimeStep = n.fixedTimeStep;
  s.skinFactor = n.skinFactor;
  s.particlesPerPart = n.particlesPerPart;
  s.threads = taskThreads(spec);
  return s;
}

double defaultTargetInertialNumber(double csa) {
  constexpr double kFastest = 2e-3, kUpTo = 0.002, kSlowest = 1e-3;
  return csa <= kUpTo ? kFastest : std::max(kSlowest, kFastest * kUpTo / csa);
}

double targetInertialNumberAt(const CampaignSpec& spec, double csa) {
  if (spec.test.targetInertialNumber > 0) return spec.test.targetInertialNumber;
  const double rule = defaultTargetInertialNumber(csa);
  return spec.numerics.inertialLimit > 0 ? std::min(rule, spec.numerics.inertialLimit) : rule;
}

double inertialLimitAt(const CampaignSpec& spec, double csa) {
  return spec.numerics.inertialLimit > 0 ? spec.numerics.inertialLimit : defaultTargetInertialNumber(csa);
}

double testTimeStepFactor(const CampaignSpec& spec) {
  if (spec.test.timeStepFactor > 0) return spec.test.timeStepFactor;
  return spec.numerics.timeStepFactorGiven ? spec.numerics.timeStepFactor : kDefaultTestTimeStepFactor;
}

int taskThreads(const CampaignSpec& spec) {
  return spec.numerics.threads > 0 ? static_cast<int>(spec.numerics.threads) : cpusAvailable();
}

ParticleSizeDistribution targetPsd(const CampaignSpec& spec) {
  return ParticleSizeDistribution(spec.material.sieveSize, spec.material.percentFiner);
}

SampleSpec sampleSpec(const CampaignSpec& spec) {
  const SamplingSpec& s = spec.sample;
  SampleSpec out;
  out.policy = s.cellPolicy;
  out.particleCount = static_cast<std::size_t>(s.particles);
  out.cellEdge = s.cellSize;
  out.voidRatio = spec.consolidation.e0;
  out.cloudSolidFraction = s.cloudSolidFraction;
  out.drawBy = s.drawing;
  out.finesSize = s.dFines;
  return out;
}

ConsolidationOptions consolidationOptions(const CampaignSpec& spec) {
  const ConsolidationSpec& c = spec.consolidation;
  ConsolidationOptions out;
  out.sigma0 = c.sigma0;
  out.targetVoidRatio = c.e0;
  out.initialFrictionDeg = c.initialFrictionDeg;
  out.frictionFactor = c.frictionFactor;
  out.frictionStepDeg = c.frictionStepDeg;
  out.minFrictionDeg = c.minFrictionDeg;
  out.rollingDuringCompression = c.rollingDuringCompression;
  out.pressureTolerance = c.pressureTolerance;
  out.unbalancedTolerance = c.unbalancedTolerance;
  out.maxStrainPerStep = c.maxStrainPerStep;
  out.damping = c.damping;
  out.maxStepsPerStage = static_cast<std::uint64_t>(c.maxSteps);
  return out;
}

std::string packingFingerprints(const CampaignSpec& spec) {
  std::string out;
  for (const ImportedPacking& f : spec.sample.packings) out += (out.empty() ? "" : ",") + f.fingerprint;
  return out;
}

RestabiliseOptions restabiliseOptions(const CampaignSpec& spec) {
  RestabiliseOptions out;
  out.maxSteps = static_cast<std::uint64_t>(spec.consolidation.restabiliseSteps);
  out.pressureChange = spec.consolidation.restabiliseChange;
  return out;
}

CyclicTestOptions cyclicTestOptions(const CampaignSpec& spec, double csa) {
  const CyclicTestSpec& t = spec.test;
  CyclicTestOptions out;
  out.control = CyclicControl::Strain;
  out.csa = csa;
  out.frequency = t.frequency;
  out.sigma0 = spec.consolidation.sigma0;
  out.deltaFailure = t.deltaF;
  out.pressureRatio = t.pressureRatio;
  out.cyclesAfterFirst = static_cast<int>(t.cyclesAfterFirst);
  out.cycleCap = static_cast<int>(t.maxCycles);
  for (std::size_t c = 0; c < t.csa.size() && c < t.csaMaxCycles.size(); ++c)
    if (t.csa[c] == csa) out.cycleCap = static_cast<int>(t.csaMaxCycles[c]);
  out.inertialLimit = inertialLimitAt(spec, csa);
  out.refuseAboveInertialLimit = spec.numerics.inertialAction == InertialAction::Fail;
  return out;
}

std::string representativenessWarning(double particles) {
  if (!(particles < static_cast<double>(kRepresentativeParticles))) return "";
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "a sample of %.0f particles is below the %lld at which N_U settles towards the RVE: its numbers "
                "are for trying settings, not results",
                particles, static_cast<long long>(kRepresentativeParticles));
  return buf;
}

std::vector<std::string> campaignKeyPaths() { return yaml::keyPaths(schema()); }

std::vector<std::string> builtinMaterialDirs() {
  // The source tree first (a build finds the project's own copy), then beside the binary (an install).
  std::vector<std::string> dirs;
  if (std::string(SGF_MATERIALS_DIR).size() > 0) dirs.push_back(SGF_MATERIALS_DIR);
  const fs::path exe = executableDir();
  if (!exe.empty()) dirs.push_back((exe / "materials").string());
  return dirs;
}

const char* toString(CampaignType t) { return campaignTypeInfo(t).name; }

const std::vector<CampaignTypeInfo>& campaignTypes() {
  static const std::vector<CampaignTypeInfo> types = [] {
    std::vector<CampaignTypeInfo> t;
    for (const TypeRow& r : typeRows()) t.push_back(r.info);
    return t;
  }();
  return types;
}

const CampaignTypeInfo& campaignTypeInfo(CampaignType t) {
  const auto i = static_cast<std::size_t>(t);
  if (i >= campaignTypes().size() || campaignTypes()[i].type != t)
    throw Error(ErrorKind::Runtime, "campaign type " + std::to_string(i) + " has no row");
  return campaignTypes()[i];
}

const CampaignTypeInfo* campaignTypeNamed(const std::string& name) {
  for (const CampaignTypeInfo& t : campaignTypes())
    if (name == t.name) return &t;
  return nullptr;
}

const std::vector<PointParameter>& CampaignSpec::pointParameters() const { return campaignTypeInfo(type).parameters(*this); }
std::size_t CampaignSpec::points() const { return campaignTypeInfo(type).points(*this); }
std::size_t CampaignSpec::seedsPerPoint() const { return campaignTypeInfo(type).seedsPerPoint(*this); }

CampaignSpec withPoint(const CampaignSpec& spec, const std::vector<double>& values) {
  CampaignSpec s = spec;
  const std::vector<PointParameter>& names = spec.pointParameters();
  if (values.size() != names.size()) throw Error(ErrorKind::Runtime, "a point with the wrong number of values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& n = names[i].name;
    const double v = values[i];
    if (n == "k_per_m") s.contact.k = v;
    else if (n == "friction_deg") s.contact.frictionDeg = v;
    else if (n == "eta_r") s.contact.etaR = v;
    else if (n == "alpha_r") s.contact.alphaR = v;
    else if (n == "shear_ratio") s.contact.shearRatio = v;
    else if (n == "damping") s.numerics.damping = v;
    else if (n == "time_step_factor") {
      s.numerics.timeStepFactor = v;
      s.numerics.timeStepFactorGiven = true;
    }
    else if (n == "test_time_step_factor") s.test.timeStepFactor = v;
    else if (n == "target_inertial_number") s.test.targetInertialNumber = v;
    else if (n == "particles") s.sample.particles = static_cast<std::int64_t>(v);
    else if (n == "skin_factor") s.numerics.skinFactor = v;
    else throw Error(ErrorKind::Runtime, "a point sets the unknown parameter " + n);
  }
  return s;
}
const char* yamlName(CellPolicy p) {
  switch (p) {
    case CellPolicy::Particles: return "particles";
    case CellPolicy::FixedCell: return "fixed_cell";
    case CellPolicy::FixedCellAndCount: return "fixed_cell_and_count";
  }
  return "?";
}
const char* yamlName(SizeBasis b) { return b == SizeBasis::Mass ? "mass" : "number"; }
const char* toString(TimeScaling t) {
  switch (t) {
    case TimeScaling::None: return "none";
    case TimeScaling::Frequency: return "frequency";
    case TimeScaling::Density: return "density";
  }
  return "?";
}
const char* toString(NuCriterion c) { return c == NuCriterion::Degradation ? "delta" : "p_ratio"; }
NuCriterion nuCriterionNamed(const std::string& name) {
  return name == "p_ratio" ? NuCriterion::PressureRatio : NuCriterion::Degradation;
}
const char* toString(InertialAction a) { return a == InertialAction::Warn ? "warn" : "fail"; }
const char* toString(ConsolidationMode m) { return m == ConsolidationMode::AsIs ? "as_is" : "reconsolidate"; }

const char* toString(StiffnessLaw l) { return l == StiffnessLaw::PressureScaled ? "pressure_scaled" : "young"; }
const char* toString(StiffnessCombination c) { return c == StiffnessCombination::Series ? "series" : "harmonic_mean"; }

}  // namespace sgf
