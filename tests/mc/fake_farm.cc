// sgf-mc-fake: the run verb of sgf-mc with FakeTask instead of the DEM task, for farm tests (kill,
// resume, rank counts) and the scheduling benchmark. Same validation, store, farm and messages, plus the
// SGF_TEST_* faults of EnvironmentFaults.h.
//   sgf-mc-fake CAMPAIGN.yaml [--output PATH] [--retry-failed] [--slice-steps N]
//               [--fake-steps N] [--fake-throw I,J] [--fake-fail I,J] [--fake-step-us N] [--cost-spread]
//               [--fake-stress]   (stress-controlled tests: N_U by criterion (a′))
//               [--bench]   (print the farm's summary as JSON on rank 0: wall, compute and write seconds)
//               [--quiet | --verbose]   (as sgf-mc's)
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "Campaign.h"
#include "EnvironmentFaults.h"
#include "Error.h"
#include "FakeTask.h"
#include "Farm.h"
#include "Log.h"

int main(int argc, char** argv) {
  CLI::App app{"sgf-mc-fake: the farm with fake tasks (tests)", "sgf-mc-fake"};
  sgf::RunRequest request;
  sgf::test::FakeConfig fake;
  std::vector<std::size_t> throwIn, failIn;
  bool bench = false, quiet = false, verbose = false;
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a later option wins
  app.add_option("campaign", request.campaignFile)->required();
  app.add_option("--output", request.output);
  app.add_flag("--retry-failed", request.farm.retryFailed);
  app.add_option("--slice-steps", request.farm.sliceSteps);
  app.add_option("--progress-interval", request.farm.progressInterval);
  app.add_option("--prefetch", request.farm.prefetch);
  app.add_option("--fake-steps", fake.steps);
  app.add_option("--fake-throw", throwIn)->delimiter(',')->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--fake-fail", failIn)->delimiter(',')->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--fake-step-us", fake.stepMicros);
  app.add_flag("--cost-spread", fake.costSpread);
  app.add_flag("--fake-stress", fake.stressControl);
  app.add_flag("--bench", bench);
  app.add_flag("--quiet", quiet);
  app.add_flag("--verbose", verbose);
  CLI11_PARSE(app, argc, argv);
  if (quiet) sgf::log::setThreshold(sgf::log::Level::warn);
  if (verbose) sgf::log::setThreshold(sgf::log::Level::debug);
  sgf::test::installEnvironmentFaults();  // the SGF_TEST_* kills and signals of the farm tests
  fake.throwIn = {throwIn.begin(), throwIn.end()};
  fake.failResultIn = {failIn.begin(), failIn.end()};
  const bool spread = fake.costSpread;
  request.farm.cost = [spread](const sgf::CampaignSpec& spec, const sgf::TaskKey& key) {
    return sgf::test::fakeCost(spec, key, spread);
  };
  if (!bench) return sgf::runVerb(request, [&] { return sgf::test::fakeTaskFactory(fake); });

  MPI_Init(&argc, &argv);
  int rank = 0, code = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  try {
    const sgf::CampaignSpec spec = sgf::loadCampaign(request.campaignFile, sgf::LoadOptions{request.output});
    request.farm.progress = false;
    const sgf::FarmSummary s = sgf::runFarm(spec, sgf::test::fakeTaskFactory(fake), request.farm);
    if (rank == 0) {
      const double tasks = static_cast<double>(s.ranThisRun);
      nlohmann::json j = {{"ranks", s.ranks},         {"tasks", s.ranThisRun},         {"wall_seconds", s.wallSeconds}, {"loop_seconds", s.loopSeconds},
                          {"compute_seconds", s.computeSeconds}, {"write_seconds", s.writeSeconds},
                          {"done", s.done},           {"failed", s.failed},            {"pending", s.pending}};
      // Per task, with every rank busy: wall·ranks/tasks is the rank-time one task costs; minus its
      // compute and write shares, what the farm itself costs (scheduling, messages, waiting).
      if (tasks > 0) {
        j["rank_ms_per_task"] = 1e3 * s.loopSeconds * s.ranks / tasks;
        j["write_ms_per_task"] = 1e3 * s.writeSeconds / tasks;
        j["compute_ms_per_task"] = 1e3 * s.computeSeconds / tasks;
        j["overhead_ms_per_task"] = 1e3 * (s.loopSeconds * s.ranks - s.computeSeconds - s.writeSeconds) / tasks;
      }
      std::cout << j.dump() << std::endl;
    }
  } catch (const sgf::Error& e) {
    if (rank == 0) std::cerr << "sgf-mc-fake: " << e.what() << std::endl;
    code = e.exitCode();
  }
  MPI_Finalize();
  return code;
}
