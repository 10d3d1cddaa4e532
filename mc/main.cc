// sgf-mc: the command line. Exit codes: 0 success, 1 runtime failure, 2 bad input or usage.
#include <CLI/CLI.hpp>
#include <string>

#include "Error.h"
#include "Log.h"
#include "Verbs.h"

namespace {

// --quiet and --verbose on the top level (the run verb) and on every verb, so they go anywhere on the
// line. A verb with a --quiet of its own (analyze: print only where the report went) keeps it: its
// count is read like ours.
void addLogFlags(CLI::App& app) {
  if (!app.get_option_no_throw("--quiet"))
    app.add_flag("--quiet")->description("print only warnings and errors on stderr");
  if (!app.get_option_no_throw("--verbose"))
    app.add_flag("--verbose")->description("also print debug messages on stderr");
  for (CLI::App* verb : app.get_subcommands(std::function<bool(CLI::App*)>{})) addLogFlags(*verb);
}

std::size_t countOf(const CLI::App& app, const std::string& flag) {
  std::size_t n = app.count(flag);
  for (const CLI::App* verb : app.get_subcommands()) n += countOf(*verb, flag);
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sgf-mc: random soil fatigue parameters from Monte Carlo DEM cyclic triaxial tests.\n"
               "Run or resume a campaign:  mpirun -n 2 sgf-mc CAMPAIGN.yaml",
               "sgf-mc"};
  app.set_version_flag("--version", [] { return sgf::cli::versionText(); });
  app.require_subcommand(0, 1);

  const sgf::cli::Action run = sgf::cli::addRunVerb(app);
  const sgf::cli::Action check = sgf::cli::addCheckVerb(app);
  const sgf::cli::Action bench = sgf::cli::addBenchVerb(app);
  const sgf::cli::Action triaxial = sgf::cli::addTriaxialVerb(app);
  const sgf::cli::Action status = sgf::cli::addStatusVerb(app);
  const sgf::cli::Action analyze = sgf::cli::addAnalyzeVerb(app);
  const sgf::cli::Action seismic = sgf::cli::addSeismicVerb(app);
  addLogFlags(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    sgf::log::error("{} (see sgf-mc --help)", e.what());
    return 2;
  }
  const bool quiet = countOf(app, "--quiet") > 0, verbose = countOf(app, "--verbose") > 0;
  if (quiet && verbose) {
    sgf::log::error("--quiet and --verbose exclude each other (see sgf-mc --help)");
    return 2;
  }
  if (quiet) sgf::log::setThreshold(sgf::log::Level::warn);
  if (verbose) sgf::log::setThreshold(sgf::log::Level::debug);

  if (sgf::log::enabled(sgf::log::Level::debug)) {
    const std::string version = sgf::cli::versionText();
    const std::vector<CLI::App*> verbs = app.get_subcommands();
    sgf::log::debug("{}, verb {}", version.substr(0, version.find('\n')), verbs.empty() ? "run" : verbs[0]->get_name());
  }
  try {
    for (const CLI::App* sub : app.get_subcommands()) {
      const std::string name = sub->get_name();
      if (name == "check") return check();
      if (name == "bench") return bench();
      if (name == "triaxial") return triaxial();
      if (name == "status") return status();
      if (name == "analyze") return analyze();
      if (name == "seismic") return seismic();
    }
    return run();
  } catch (const sgf::Error& e) {
    sgf::log::error("{}", e.what());
    return e.exitCode();
  } catch (const std::exception& e) {
    sgf::log::error("internal error: {}", e.what());
    return 1;
  }
}
