#include "TaskList.h"

#include <algorithm>

#include "BuildInfo.h"
#include "CostEstimate.h"
#include "CampaignTypes.h"
#include "RandomStream.h"

namespace sgf {

std::size_t taskIndex(const CampaignSpec& spec, std::size_t covIndex, std::int64_t realization) {
  std::size_t first = 0;
  for (std::size_t c = 0; c < covIndex; ++c) first += static_cast<std::size_t>(spec.sample.realizationsOf(c));
  return first + static_cast<std::size_t>(realization);
}

TaskList makeTaskList(const CampaignSpec& spec, const CostModel& cost) {
  TaskList plan;
  double uniform = 0;
  if (!cost) {
    const CostEstimate p = estimateCost(spec);
    uniform = p.particles * p.stepsPerCycle * p.typicalCycles * static_cast<double>(spec.test.csa.size());
  }
  if (const auto pointsOf = campaignTypeActions(spec.type).points) {
    // Parameter points × seeds, on the campaign's one COV level: every point gets the same samples
    // (the same PSD and cloud seeds; a particle-count ladder draws more grains from the same streams).
    const std::size_t seeds = spec.seedsPerPoint();
    const std::vector<std::vector<double>> points = pointsOf(spec);
    // A point's own cost (a particle or time-step ladder spans an order of magnitude).
    std::vector<double> pointCost(points.size(), uniform);
    for (std::size_t i = 0; i < points.size() && !cost; ++i)
      if (!points[i].empty()) {
        const CostEstimate p = estimateCost(withPoint(spec, points[i]));
        pointCost[i] = p.particles * p.stepsPerCycle * p.typicalCycles * static_cast<double>(spec.test.csa.size());
      }
    const double cov = spec.sample.cov[0].seedKey();
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t r = 0; r < seeds; ++r) {
        TaskEntry t;
        t.key.index = i * seeds + r;
        t.key.covIndex = 0;
        t.key.realization = static_cast<std::int64_t>(r);
        t.key.point = points[i];
        t.cov = cov;
        t.seedPsd = streamSeed(spec.seed, stream::kPsd, cov, r);
        t.seedRadii = streamSeed(spec.seed, stream::kRadii, cov, r);
        t.seedPlacement = streamSeed(spec.seed, stream::kPlacement, cov, r);
        t.expectedCost = cost ? cost(spec, t.key) : pointCost[i];
        plan.tasks.push_back(t);
      }
  }
  for (std::size_t c = 0; !campaignTypeActions(spec.type).points && c < spec.sample.cov.size(); ++c) {
    const double cov = spec.sample.cov[c].seedKey();
    for (std::int64_t r = 0; r < spec.sample.realizationsOf(c); ++r) {
      TaskEntry t;
      t.key.index = taskIndex(spec, c, r);
      t.key.covIndex = c;
      t.key.realization = r;
      t.cov = cov;
      const auto ru = static_cast<std::uint64_t>(r);
      t.seedPsd = streamSeed(spec.seed, stream::kPsd, cov, ru);
      t.seedRadii = streamSeed(spec.seed, stream::kRadii, cov, ru);
      t.seedPlacement = streamSeed(spec.seed, stream::kPlacement, cov, ru);
      t.expectedCost = cost ? cost(spec, t.key) : uniform;
      plan.tasks.push_back(t);
    }
  }
  plan.order.resize(plan.tasks.size());
  for (std::size_t i = 0; i < plan.order.size(); ++i) plan.order[i] = i;
  std::stable_sort(plan.order.begin(), plan.order.end(), [&](std::size_t a, std::size_t b) {
    return plan.tasks[a].expectedCost > plan.tasks[b].expectedCost;
  });
  return plan;
}

StoreCreateInfo storeCreateInfo(const CampaignSpec& spec, const TaskList& plan) {
  StoreCreateInfo info;
  info.layout = storeLayout(spec);
  info.campaignYaml = spec.sourceText;
  info.campaignName = spec.name;
  info.version = SGF_VERSION;
  info.gitRevision = SGF_GIT_REVISION;
  info.nuCriterion = spec.test.nuCriterion;
  info.campaignType = toString(spec.type);
  info.packingFingerprints = packingFingerprints(spec);
  info.settings = settingsRecord(spec, estimateCost(spec));
  for (const PointParameter& p : spec.pointParameters()) info.parameterNames.push_back(p.name);
  const std::size_t S = spec.material.sieveSize.size();
  for (const CovLevel& level : spec.sample.cov) {
    info.cov.push_back(level.value);
    std::vector<double> perSieve(S);
    for (std::size_t s = 0; s < S; ++s) perSieve[s] = level.at(s);
    info.covPerSieve.push_back(perSieve);
  }
  info.csa = spec.test.csa;
  info.sieveSize = spec.material.sieveSize;
  info.targetPercentFiner = spec.material.percentFiner;
  for (const TaskEntry& t : plan.tasks) {
    StorePlanRow row;
    row.covIndex = t.key.covIndex;
    row.realization = t.key.realization;
    row.cov = t.cov;
    row.seedPsd = t.seedPsd;
    row.seedRadii = t.seedRadii;
    row.seedPlacement = t.seedPlacement;
    row.expectedCost = t.expectedCost;
    row.parameters = t.key.point;
    info.rows.push_back(row);
  }
  return info;
}

}  // namespace sgf
