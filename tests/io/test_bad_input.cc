// Bad input, end to end through the sgf-mc binary: every case must exit with code 2, print one line
// on stderr naming the file, line and column, the key path and what is accepted (and the nearest key
// for a typo), and leave the folder exactly as it was: no store created, nothing changed.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <functional>
#include <map>

#include "IoTestSupport.h"

namespace sgf {
namespace {

using test::TempDir;

struct BadCase {
  std::string name;
  std::string campaign;                           // written to campaign.yaml unless empty
  std::vector<std::string> expected;              // fragments of the stderr message, all required
  std::map<std::string, std::string> files = {};  // further files to write first
  std::function<void(const TempDir&)> setup = {};
  std::string args = "check campaign.yaml";
};

std::string lines(std::initializer_list<const char*> ls) {
  std::string s;
  for (const char* l : ls) s += std::string(l) + "\n";
  return s;
}

const std::string kValidTail = "campaign: {name: c}\n";
const std::string kOttawaFirstRows = "material:\n  psd:\n";

std::vector<BadCase> cases() {
  std::vector<BadCase> c;

  // ---- unknown keys, with suggestions ---------------------------------------------------------------
  c.push_back({"UnknownTopLevelKeyTypo",
               lines({"schema: 1", "", "contcat:", "  friction_deg: 20"}),
               {"campaign.yaml:3:1: contcat: unknown key 'contcat'", "accepted: one of schema, campaign, material",
                "did you mean 'contact'?"}});
  c.push_back({"UnknownKeyInSection",
               lines({"schema: 1", "contact:", "  frction_deg: 20"}),
               {"campaign.yaml:3:3: contact.frction_deg: unknown key 'frction_deg'", "friction_deg, rolling",
                "did you mean 'friction_deg'?"}});
  c.push_back({"KeyInTheWrongSection",
               lines({"schema: 1", "test:", "  csa_percent: [0.1]", "  friction_deg: 20"}),
               {"campaign.yaml:4:3: test.friction_deg: unknown key", "did you mean 'contact.friction_deg'?"}});
  c.push_back({"KeyWithoutItsUnit",
               lines({"schema: 1", "consolidation: {sigma0: 100}"}),
               {"campaign.yaml:2:17: consolidation.sigma0: unknown key 'sigma0'", "did you mean 'sigma0_kPa'?"}});
  c.push_back({"UnknownKeyInMaterialFile",
               lines({"schema: 1", "material: {file: sand.yaml}"}),
               {"sand.yaml:2:1: colour: unknown key 'colour'; accepted: one of name, psd, specific_gravity"},
               {{"sand.yaml", "psd: [[0.1, 0], [0.2, 100]]\ncolour: grey\n"}}});

  // ---- duplicate keys (yaml-cpp keeps them silently) --------------------------------------------------
  c.push_back({"DuplicateTopLevelKey",
               lines({"schema: 1", "campaign: {name: a}", "schema: 1"}),
               {"campaign.yaml:3:1: schema: duplicate key (first at line 1, column 1)", "accepted: each key once"}});
  c.push_back({"DuplicateNestedKey",
               lines({"schema: 1", "contact:", "  friction_deg: 20", "  friction_deg: 25"}),
               {"campaign.yaml:4:3: contact.friction_deg: duplicate key (first at line 3, column 3)"}});
  c.push_back({"DuplicateSection",
               lines({"schema: 1", "test: {max_cycles: 10}", "test: {max_cycles: 20}"}),
               {"campaign.yaml:3:1: test: duplicate key (first at line 2, column 1)"}});

  // ---- aliases that contain themselves: each once segfaulted every verb (stack exhausted) ---------------
  c.push_back({"AliasInsideItsMap", lines({"schema: 1", "sample: &s {cov: *s}"}),
               {"a YAML alias refers to a node that contains it"}});
  c.push_back({"AliasInsideItsList", lines({"schema: 1", "a: &x [*x]"}), {"a YAML alias refers to a node that contains it"}});
  c.push_back({"AliasInsideNestedMap", lines({"schema: 1", "a: &x {b: {c: *x}}"}),
               {"a YAML alias refers to a node that contains it"}});

  // ---- wrong types -------------------------------------------------------------------------------------
  c.push_back(
      {"TextForANumber",
       lines({"schema: 1", "sample:", "  particles: many"}),
       {"campaign.yaml:3:14: sample.particles: is 'many', not an integer", "accepted: an integer in [50, 5000000]"}});
  c.push_back({"QuotedNumber",
               lines({"schema: 1", "numerics:", "  damping: \"0.2\""}),
               {"campaign.yaml:3:12: numerics.damping: is the quoted text '0.2', not a number",
                "accepted: a number in [0, 1)"}});
  c.push_back(
      {"ListForANumber",
       lines({"schema: 1", "test: {frequency_Hz: [1, 2]}"}),
       {"campaign.yaml:2:22: test.frequency_Hz: is a list, not a number", "accepted: a number in (0, 1000000] Hz"}});
  c.push_back({"SectionNotAMap",
               lines({"schema: 1", "contact: 5"}),
               {"campaign.yaml:2:10: contact: is '5', not a map", "accepted: a map of the keys file, law, k_per_m"}});
  c.push_back({"YamlOneOneBoolean",
               lines({"schema: 1", "contact: {rolling: yes}"}),
               {"campaign.yaml:2:20: contact.rolling: is 'yes', not true or false", "accepted: true or false"}});
  c.push_back({"MissingValue",
               lines({"schema: 1", "numerics:", "  damping:", "  skin_factor: 0.3"}),
               {"campaign.yaml:3:3: numerics.damping: has no value", "accepted: a number in [0, 1)"}});
  c.push_back({"EnumTypo",
               lines({"schema: 1", "contact: {combination: harmonic}"}),
               {"campaign.yaml:2:24: contact.combination: 'harmonic' is not an accepted value",
                "accepted: one of series or harmonic_mean", "did you mean 'harmonic_mean'?"}});
  c.push_back({"TopLevelIsAList",
               lines({"- schema: 1"}),
               {"campaign.yaml:1:1: is a list, not a map", "accepted: a map of the keys schema, campaign"}});

  // ---- numbers out of range, non-finite, negative counts ------------------------------------------------
  c.push_back({"OutOfRange",
               lines({"schema: 1", "numerics:", "  damping: 1.5"}),
               {"campaign.yaml:3:12: numerics.damping: 1.5 is out of range; accepted: a number in [0, 1)"}});
  c.push_back({"FrictionOutOfRange",
               lines({"schema: 1", "contact: {friction_deg: 95}"}),
               {"contact.friction_deg: 95 is out of range; accepted: a number in [0, 89] degrees"}});
  c.push_back({"Infinity",
               lines({"schema: 1", "consolidation: {sigma0_kPa: .inf}"}),
               {"campaign.yaml:2:29: consolidation.sigma0_kPa: '.inf' is not a finite number",
                "accepted: a number in [1, 100000] kPa"}});
  c.push_back({"NotANumber",
               lines({"schema: 1", "contact: {k_per_m: .nan}"}),
               {"contact.k_per_m: '.nan' is not a finite number"}});
  c.push_back({"Overflow",
               lines({"schema: 1", "numerics: {density_kg_m3: 1e400}"}),
               {"numerics.density_kg_m3: '1e400' is not a finite number"}});
  // ---- values that are finite but imply an absurd sample or loading: refused by check as by triaxial -----
  c.push_back({"VanishingPressure",
               lines({"schema: 1", "consolidation: {sigma0_kPa: 1.0e-300}"}),
               {"consolidation.sigma0_kPa: 1.0e-300 is out of range; accepted: a number in [1, 100000] kPa"}});
  c.push_back({"VanishingStiffness",
               lines({"schema: 1", "contact: {k_per_m: 1.0e-300}"}),
               {"contact.k_per_m: 1.0e-300 is out of range; accepted: a number in [100000, 1e12] 1/m"}});
  c.push_back({"UnstableTimeStepFactor",
               lines({"schema: 1", "numerics: {time_step_factor: 1}"}),
               {"numerics.time_step_factor: 1 is out of range; accepted: a number in (0, 0.85]"}});
  c.push_back({"UnstableTestTimeStepFactor",
               lines({"schema: 1", "test: {time_step_factor: 0.9}"}),
               {"test.time_step_factor: 0.9 is out of range; accepted: a number in (0, 0.85]"}});
  c.push_back({"TestTimeStepFactorWithAFixedStep",
               lines({"schema: 1", "numerics: {fixed_time_step_s: 1.0e-3}", "test: {time_step_factor: 0.3}"}),
               {"test.time_step_factor: has no effect with numerics.fixed_time_step_s > 0"}});
  c.push_back({"FixedCellTooLarge",
               lines({"schema: 1", "sample: {cell_policy: fixed_cell, cell_size_mm: 1000}"}),
               {"campaign.yaml:2:49: sample.cell_size_mm: holds about 217208717830 grains of Ottawa F65",
                "outside [50, 5000000]; accepted: a cell of 0.613 to 28.447 mm for this material"}});
  c.push_back({"FixedCellTooSmall",
               lines({"schema: 1", "sample: {cell_policy: fixed_cell, cell_size_mm: 1.0e-300}"}),
               {"sample.cell_size_mm: holds about 0 grains", "accepted: a cell of 0.613 to 28.447 mm"}});
  c.push_back({"TimeStepLongerThanACycle",
               lines({"schema: 1", "numerics: {fixed_time_step_s: 100000}"}),
               {"numerics.fixed_time_step_s: gives a time step of 1e+05 s",
                "accepted: settings whose time step is finite and shorter than a loading cycle"}});
  c.push_back({"NegativeCount",
               lines({"schema: 1", "sample: {realizations: -3}"}),
               {"campaign.yaml:2:24: sample.realizations: -3 is out of range; accepted: an integer in [1, 1000000]"}});
  c.push_back({"FractionalCount",
               lines({"schema: 1", "sample: {particles: 3000.5}"}),
               {"sample.particles: 3000.5 is not a whole number"}});
  c.push_back({"NegativeSeed",
               lines({"schema: 1", "campaign: {seed: -1}"}),
               {"campaign.seed: is '-1', not a whole number written in decimal digits",
                "accepted: an integer in [0, 18446744073709551615]"}});
  c.push_back({"ZeroCycleCap",
               lines({"schema: 1", "test: {max_cycles: 0}"}),
               {"test.max_cycles: 0 is out of range; accepted: an integer in [1, 100000] cycles"}});

  // ---- empty lists, COV lists -----------------------------------------------------------------------------
  c.push_back({"EmptyCsaList",
               lines({"schema: 1", "test:", "  csa_percent: []"}),
               {"campaign.yaml:3:16: test.csa_percent: is an empty list",
                "accepted: a list of distinct strain amplitudes, each a number in (0, 10] %"}});
  c.push_back({"EmptyCovList", lines({"schema: 1", "sample: {cov: []}"}), {"sample.cov: is an empty list"}});
  c.push_back({"CsaOutOfRange",
               lines({"schema: 1", "test: {csa_percent: [0.1, -0.2]}"}),
               {"campaign.yaml:2:27: test.csa_percent[1]: -0.2 is out of range"}});
  c.push_back({"DuplicateCsa",
               lines({"schema: 1", "test: {csa_percent: [0.1, 0.2, 0.1]}"}),
               {"test.csa_percent[2]: repeats csa_percent[0]"}});
  c.push_back({"DuplicateCov",
               lines({"schema: 1", "sample: {cov: [0.05, 0, 0.05]}"}),
               {"sample.cov[2]: repeats cov[0]", "accepted: distinct COV levels"}});
  c.push_back(
      {"PerSieveCovWrongLength",
       lines({"schema: 1", "material: {psd: [[0.1, 0], [0.2, 50], [0.3, 100]]}", "sample:", "  cov: [[0.1, 0.1]]"}),
       {"campaign.yaml:4:9: sample.cov[0]: has 2 per-sieve values for a PSD of 3 sieves"}});
  c.push_back({"CovAboveOne",
               lines({"schema: 1", "sample: {cov: [1.5]}"}),
               {"sample.cov[0]: 1.5 is out of range; accepted: a number in [0, 1]"}});

  // ---- PSD tables ---------------------------------------------------------------------------------------
  c.push_back(
      {"PsdSizesNotIncreasing",
       kOttawaFirstRows + lines({"    - [0.10, 0]", "    - [0.30, 50]", "    - [0.20, 100]", "schema: 1"}),
       {"campaign.yaml:5:8: material.psd[2][0]: sieve size 0.20 mm is not larger than the previous row's 0.3 mm",
        "accepted: sieve sizes strictly increasing"}});
  c.push_back({"PsdPercentDecreasing",
               kOttawaFirstRows +
                   lines({"    - [0.10, 0]", "    - [0.20, 60]", "    - [0.30, 40]", "    - [0.40, 100]", "schema: 1"}),
               {"campaign.yaml:5:14: material.psd[2][1]: percent finer 40 is below the previous row's 60",
                "accepted: percent finer non-decreasing"}});
  c.push_back({"PsdPercentAbove100",
               kOttawaFirstRows + lines({"    - [0.10, 0]", "    - [0.20, 120]", "schema: 1"}),
               {"campaign.yaml:4:14: material.psd[1][1]: 120 is out of range; accepted: a number in [0, 100] %"}});
  c.push_back({"PsdNegativePercent",
               kOttawaFirstRows + lines({"    - [0.10, -5]", "    - [0.20, 100]", "schema: 1"}),
               {"material.psd[0][1]: -5 is out of range; accepted: a number in [0, 100] %"}});
  c.push_back({"PsdLastNot100",
               kOttawaFirstRows + lines({"    - [0.10, 0]", "    - [0.20, 99.8]", "schema: 1"}),
               {"campaign.yaml:4:14: material.psd[1][1]: the coarsest sieve has 99.8 % finer",
                "accepted: 100 at the last (coarsest) sieve"}});
  c.push_back({"PsdRowNotAPair",
               lines({"schema: 1", "material: {psd: [[0.1, 0], [0.2], [0.3, 100]]}"}),
               {"material.psd[1]: is a list, not a [size_mm, percent_finer] pair"}});
  c.push_back(
      {"PsdSingleRow", lines({"schema: 1", "material: {psd: [[0.1, 100]]}"}), {"material.psd: has only one row"}});
  c.push_back({"PsdInMaterialFileBad",
               lines({"schema: 1", "material: {file: sand.yaml}"}),
               {"sand.yaml:4:11: psd[2][1]: percent finer 30 is below the previous row's 50"},
               {{"sand.yaml", "psd:\n  - [0.1, 0]\n  - [0.2, 50]\n  - [0.3, 30]\n  - [0.4, 100]\n"}}});
  c.push_back({"FileAndInlinePsd",
               lines({"schema: 1", "material:", "  file: ottawa_f65", "  psd: [[0.1, 0], [0.2, 100]]"}),
               {"campaign.yaml:4:8: material.psd: is given together with 'file'"}});
  c.push_back({"MaterialWithoutPsdOrFile",
               lines({"schema: 1", "material: {name: sand}"}),
               {"material: has neither 'file' nor 'psd'"}});

  // ---- files -----------------------------------------------------------------------------------------------
  c.push_back({"MissingMaterialFile",
               lines({"schema: 1", "material:", "  file: sands/nope.yaml"}),
               {"campaign.yaml:3:9: material.file: 'sands/nope.yaml' does not exist", "sands/nope.yaml",
                "accepted: a YAML file relative to the campaign's folder"}});
  c.push_back({"UnknownBuiltinMaterial",
               lines({"schema: 1", "material: {file: ottawa_f56}"}),
               {"material.file: 'ottawa_f56' is not a built-in material", "did you mean 'ottawa_f65'?"}});
  c.push_back({"BinaryMaterialFile",
               lines({"schema: 1", "material: {file: sand.yaml}"}),
               {"sand.yaml: binary file (a NUL byte at line 1, column 4)"},
               {{"sand.yaml", std::string("psd\0\0", 5)}}});
  c.push_back({"MissingCampaignFile",
               "",
               {"nothere.yaml: cannot open the campaign file: No such file or directory"},
               {},
               {},
               "check nothere.yaml"});
  c.push_back({"CampaignIsADirectory",
               "",
               {"adir: is a directory, not a campaign file"},
               {},
               [](const TempDir& d) { std::filesystem::create_directory(d.path() / "adir"); },
               "check adir"});
  c.push_back({"CampaignIsAFifo",
               "",
               {"fifo.yaml: is not a regular file"},
               {},
               [](const TempDir& d) { ::mkfifo(d.file("fifo.yaml").c_str(), 0600); },
               "check fifo.yaml"});
  c.push_back({"BinaryCampaign",
               "",
               {"bin.yaml: binary file (a NUL byte at line 2, column 3)", "accepted: a readable UTF-8"},
               {{"bin.yaml", std::string("schema: 1\nab\0cd\n", 16)}},
               {},
               "check bin.yaml"});
  c.push_back({"NotUtf8",
               "",
               {"latin1.yaml: not UTF-8 text (an invalid byte at line 2, column 14)"},
               {{"latin1.yaml", "schema: 1\n# Tombari & M\xe4ksimov\n"}},
               {},
               "check latin1.yaml"});
  c.push_back({"HugeFile",
               "",
               {"huge.yaml: the campaign file is 2097152 bytes, larger than 1 MiB"},
               {},
               [](const TempDir& d) { d.write("huge.yaml", "schema: 1\n" + std::string(2 * 1024 * 1024 - 10, '#')); },
               "check huge.yaml"});
  c.push_back({"EmptyFile", "# nothing but a comment\n", {"campaign.yaml:1:1: the campaign file is empty"}});
  c.push_back({"YamlSyntaxError",
               lines({"schema: 1", "test: {csa_percent: [0.1, 0.2}"}),
               {"campaign.yaml:2:", "YAML syntax error"}});
  c.push_back({"TwoDocuments",
               lines({"schema: 1", "---", "schema: 1"}),
               {"campaign.yaml:3:1: a second YAML document (after '---')"}});
  c.push_back({"DeepNesting",
               "schema: 1\nx: " + std::string(5000, '[') + "\n",
               {"campaign.yaml:", "accepted: a campaign-sized document"}});

  // ---- schema version, campaign section -----------------------------------------------------------------------
  c.push_back({"MissingSchema",
               lines({"campaign: {name: c}"}),
               {"campaign.yaml:1:1: schema: is missing; accepted: schema: 1"}});
  c.push_back({"FutureSchema",
               lines({"schema: 2"}),
               {"campaign.yaml:1:9: schema: version 2 is not supported by this sgf-mc; accepted: 1"}});
  c.push_back({"CampaignTypeMisspelt",
               lines({"schema: 1", "campaign: {type: moris}"}),
               {"campaign.type: 'moris' is not a campaign type", "accepted: sweep, morris, calibrate or convergence",
                "did you mean 'morris'?"}});
  c.push_back({"MorrisWithoutParameters",
               lines({"schema: 1", "campaign: {type: morris}"}),
               {"morris.parameters: is missing", "accepted: a list of {name, lo, hi, log} maps"}});
  c.push_back({"BadCampaignName",
               lines({"schema: 1", "campaign: {name: my campaign}"}),
               {"campaign.name: 'my campaign' is not a valid campaign name", "accepted: 1 to 64 letters"}});
  c.push_back({"OutputFolderMissing",
               lines({"schema: 1", "campaign: {output: no/such/dir/s.h5}"}),
               {"campaign.yaml:2:20: campaign.output: the store's folder 'no/such/dir' does not exist"}});
  c.push_back({"OverrideFolderMissing",
               lines({"schema: 1"}),
               {"--output: the store's folder 'nodir' does not exist"},
               {},
               {},
               "check campaign.yaml --output nodir/x.h5"});

  // ---- cross-checks --------------------------------------------------------------------------------------------
  c.push_back({"TargetAboveInertialLimit",
               lines({"schema: 1", "test: {time_scaling: frequency, target_inertial_number: 0.01}"}),
               {"test.target_inertial_number: 0.01 is above the default numerics.inertial_limit 0.002 at CSA 0.1 %"}});
  c.push_back({"TargetAboveAGivenInertialLimit",
               lines({"schema: 1", "test: {csa_percent: [0.4], time_scaling: frequency, target_inertial_number: 2.0e-3}",
                      "numerics: {inertial_limit: 1.5e-3}"}),
               {"test.target_inertial_number: 0.002 is above numerics.inertial_limit 0.0015 at CSA 0.4 %"}});
  c.push_back({"CloudDenserThanTarget",
               lines({"schema: 1", "sample: {cloud_solid_fraction: 0.6}", "consolidation: {e0: 0.7}"}),
               {"sample.cloud_solid_fraction: 0.6 is not below the target solid fraction 1/(1 + e0) = 0.5882"}});
  c.push_back({"EMinAboveEMax",
               lines({"schema: 1", "material: {psd: [[0.1, 0], [0.2, 100]], e_max: 0.5, e_min: 0.7}"}),
               {"material.e_min: 0.7 is not below e_max 0.5"}});

  // ---- existing stores ------------------------------------------------------------------------------------------
  c.push_back({"StoreIsNotHdf5",
               lines({"schema: 1"}),
               {"campaign.h5: exists and is not an HDF5 file", "no store of campaign campaign.yaml"},
               {{"campaign.h5", "not a store\n"}}});
  c.push_back({"StoreOfADifferentCampaign",
               lines({"schema: 1"}),
               {"other.h5: the store of a different campaign", "differs from the text of campaign.yaml"},
               {},
               [](const TempDir& d) {
                 const std::string text = "schema: 1\n# another campaign\n";
                 test::writeStore(d.file("other.h5"), &text);
               },
               "check campaign.yaml --output other.h5"});
  c.push_back({"StoreWithoutCampaignText",
               lines({"schema: 1"}),
               {"campaign.h5: an HDF5 file without a string attribute 'campaign_yaml'"},
               {},
               [](const TempDir& d) { test::writeStore(d.file("campaign.h5"), nullptr); }});
  c.push_back({"StoreIsADirectory",
               lines({"schema: 1"}),
               {"campaign.h5: the store path of campaign campaign.yaml is a directory"},
               {},
               [](const TempDir& d) { std::filesystem::create_directory(d.path() / "campaign.h5"); }});

  // ---- messages stay one line and bounded, whatever the input --------------------------------------------------
  c.push_back({"MultiLineTextInAMessage",
               lines({"schema: 1", "campaign: {name: \"two\\nlines\"}"}),
               {"campaign.yaml:2:18: campaign.name: 'two\\nlines' is not a valid campaign name"}});
  c.push_back({"HugeUnknownKey",
               "schema: 1\n? " + std::string(100000, 'k') + "\n: 1\n",  // an explicit key: YAML caps implicit ones
               {"campaign.yaml:2:3: kkkk", "...: unknown key 'kkkk", "accepted: one of schema"}});

  // ---- the run verb validates the same way ---------------------------------------------------------------------
  c.push_back({"RunVerbUnknownKey",
               lines({"schema: 1", "numerics: {dampng: 0.1}"}),
               {"campaign.yaml:2:12: numerics.dampng: unknown key", "did you mean 'damping'?"},
               {},
               {},
               "campaign.yaml"});
  c.push_back({"RunVerbMissingFile", "", {"gone.yaml: cannot open the campaign file"}, {}, {}, "gone.yaml"});

  // ---- sample.packing: the user's own samples, each fault one line naming the file (and line) ----------------
  const std::string own = lines({"schema: 1", "sample: {packing: p.txt}", "campaign: {name: c}"});
  const auto packing = [](const std::string& text) { return std::map<std::string, std::string>{{"p.txt", text}}; };
  const std::vector<std::array<std::string, 3>> faults = {  // name, message, p.txt
      {"PackingEmpty", "p.txt: the packing file is empty", ""},
      {"PackingNaN", "p.txt:3: z is nan, not a finite number", "# cell 1 1 1\n0.5 0.5 0.5 0.1\n0.5 0.5 nan 0.1\n"},
      {"PackingNegativeRadius", "p.txt:2: radius -0.1 is not positive", "# cell 1 1 1\n0.5 0.5 0.5 -0.1\n"},
      {"PackingCellTooSmallForItsLargestGrain",
       "p.txt: periodic cell too small for its largest grain: width 0.1 m across cell axis 2",
       "# cell 1 1 0.1\n0.5 0.5 0.05 0.2\n"},
      {"PackingHeavyOverlap",
       "p.txt: grains overlap heavily: the largest overlap is 150 % of the smaller radius; accepted: at most 5 %",
       "# cell 1 1 1\n0.5 0.5 0.5 0.1\n0.55 0.5 0.5 0.1\n"},
      {"PackingYadeWithoutCell", "p.txt: YADE text without a '# hSize' (or '# cell') header line", "0.5 0.5 0.5 0.1\n"},
      {"PackingLammpsWrongAtomStyle", "p.txt:5: the Atoms section is '# atomic'; accepted: atom_style sphere",
       "t\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\nAtoms # atomic\n1 1 0.5 0.5 0.5\n"},
  };
  for (const auto& [name, message, text] : faults) c.push_back({name, own, {message}, packing(text)});
  c.push_back({"PackingWithGeneratorKeys", lines({"schema: 1", "sample: {packing: p.txt, particles: 300}"}),
               {"sample.particles: is set by the packing file (sample.packing)"}, packing("0.5 0.5 0.5 0.1\n")});
  c.push_back({"AsIsWithoutPacking", lines({"schema: 1", "consolidation: {mode: as_is}"}),
               {"consolidation.mode: as_is keeps an imported packing, and there is none"}});
  c.push_back({"TriaxialPackingMissing", lines({"schema: 1"}), {"gone.txt: cannot open packing file"}, {}, {},
               "triaxial campaign.yaml --packing gone.txt"});
  return c;
}

// gtest prints a parameter in failure messages and test names; the case's name is enough.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsWithCodeTwoAndChangesNothing) {
  const BadCase& c = GetParam();
  TempDir dir;
  if (!c.campaign.empty()) dir.write("campaign.yaml", c.campaign);
  for (const auto& [name, text] : c.files) dir.write(name, text);
  if (c.setup) c.setup(dir);
  const auto before = test::snapshot(dir.path());

  const test::RunResult r = test::run(dir.path(), c.args);

  EXPECT_EQ(r.code, 2) << r.err;
  for (const std::string& fragment : c.expected)
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "missing: " << fragment << "\nstderr: " << r.err;
  // One line, prefixed with the program's name.
  EXPECT_EQ(r.err.rfind("sgf-mc: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(test::snapshot(dir.path()), before) << "the folder changed";
}

INSTANTIATE_TEST_SUITE_P(Campaign, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(BadInputSuite, HasAtLeastTwentyFiveCases) { EXPECT_GE(cases().size(), 25u); }

TEST(BadInputUsage, NoCampaignFileIsAUsageError) {
  TempDir dir;
  const test::RunResult check = test::run(dir.path(), "check");
  EXPECT_EQ(check.code, 2);
  EXPECT_NE(check.err.find("campaign is required"), std::string::npos) << check.err;
  const test::RunResult run = test::run(dir.path(), "");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("no campaign file given"), std::string::npos) << run.err;
}

TEST(BadInputUsage, UnreadableFileNamesThePath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  TempDir dir;
  const std::string path = dir.write("locked.yaml", "schema: 1\n");
  ::chmod(path.c_str(), 0);
  const test::RunResult r = test::run(dir.path(), "check locked.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("locked.yaml: cannot read the campaign file"), std::string::npos) << r.err;
}

// The good paths of the same binary: check prints the plan, reads an existing store of the same
// campaign without touching it, and writes nothing.
TEST(GoodInput, CheckPrintsThePlanAndWritesNothing) {
  TempDir dir;
  dir.write("campaign.yaml",
            "schema: 1\ncampaign: {name: demo, seed: 7}\nsample: {cov: [0, 0.1], realizations: 4}\n"
            "test: {csa_percent: [0.1, 0.2, 0.4]}\n");
  const auto before = test::snapshot(dir.path());
  const test::RunResult r = test::run(dir.path(), "check campaign.yaml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("campaign demo (sweep, schema 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 COV levels (0, 0.1) x 4 realizations = 8 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 samples x 3 CSAs (0.1, 0.2, 0.4 %) = 24 tests"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("campaign seed 7, stream name, COV value, realization index"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("demo.h5 (does not exist"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("consolidation included"), std::string::npos) << r.out;
  EXPECT_EQ(test::snapshot(dir.path()), before);

  const test::RunResult j = test::run(dir.path(), "check campaign.yaml --json");
  EXPECT_EQ(j.code, 0) << j.err;
  EXPECT_NE(j.out.find("\"tests\": 24"), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"store_state\": \"absent\""), std::string::npos) << j.out;
  EXPECT_NE(r.out.find("measured on the reference machine; --rate prices at yours"), std::string::npos) << r.out;

  // Priced at this machine's rate: the line says where the rate came from; out of range is refused.
  const test::RunResult priced = test::run(dir.path(), "check campaign.yaml --rate 2e7");
  EXPECT_EQ(priced.code, 0) << priced.err;
  EXPECT_NE(priced.out.find("(at 2e7 particle-steps/s per core at this size, from --rate 2e7 at 3000 particles"),
            std::string::npos)
      << priced.out;
  const test::RunResult bad = test::run(dir.path(), "check campaign.yaml --rate 0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--rate"), std::string::npos) << bad.err;
  EXPECT_EQ(test::snapshot(dir.path()), before);
}

TEST(GoodInput, CheckDescribesAnImportedPackingWithoutRunning) {
  // 64 grains of r = 0.1 mm on a 4 × 4 × 4 lattice in a 1 mm cube: e = 1/(64·4/3·π·0.1³) − 1 = 2.7302.
  TempDir dir;
  std::string yade = "# x y z r [m], no cell header: the campaign gives it\n";
  for (int i = 0; i < 64; ++i)
    yade += std::to_string((i % 4 + 0.5) * 0.25e-3) + " " + std::to_string((i / 4 % 4 + 0.5) * 0.25e-3) + " " +
            std::to_string((i / 16 + 0.5) * 0.25e-3) + " 1e-4\n";
  dir.write("grains.txt", yade);
  dir.write("campaign.yaml", "schema: 1\ncampaign: {name: own}\nsample: {packing: grains.txt, packing_cell_mm: [1, 1, 1]}\n"
                             "consolidation: {mode: as_is}\n");
  const auto before = test::snapshot(dir.path());
  const test::RunResult r = test::run(dir.path(), "check campaign.yaml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("packing:       grains.txt (yade format, detected): 64 particles, e 2.73, "
                       "d50 0.2 mm, cell 1 x 1 x 1 mm from sample.packing_cell_mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("1 COV level (0) x 1 realization = 1 sample"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("consolidation: as_is: positions kept"), std::string::npos) << r.out;
  EXPECT_EQ(test::snapshot(dir.path()), before);
  const test::RunResult j = test::run(dir.path(), "check campaign.yaml --json");
  EXPECT_NE(j.out.find("\"format\": \"yade\""), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"void_ratio\": 2.730"), std::string::npos) << j.out;
}

TEST(GoodInput, ExistingStoreOfTheSameCampaignIsReadOnly) {
  TempDir dir;
  const std::string text = "schema: 1\ncampaign: {name: same}\n";
  dir.write("campaign.yaml", text);
  test::writeStore(dir.file("same.h5"), &text);
  const auto before = test::snapshot(dir.path());
  const test::RunResult r = test::run(dir.path(), "check campaign.yaml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("same.h5 (exists, same campaign: a run resumes it)"), std::string::npos) << r.out;
  EXPECT_EQ(test::snapshot(dir.path()), before);
}

}  // namespace
}  // namespace sgf
