// The farm's plan: one task per realization, cov-major indices, seeds from (campaign seed, COV value,
// realization) only, longest expected first.
#include <gtest/gtest.h>

#include <algorithm>

#include "Campaign.h"
#include "FarmTestSupport.h"
#include "TaskList.h"
#include "RandomStream.h"

namespace sgf {
namespace {

CampaignSpec campaign(const std::string& text) { return parseCampaign("/tmp/plan-test.yaml", text); }

TEST(TaskList, OneTaskPerRealizationCovMajor) {
  const CampaignSpec spec = campaign(test::fakeCampaign());
  const TaskList plan = makeTaskList(spec);
  ASSERT_EQ(plan.tasks.size(), 12u);
  ASSERT_EQ(plan.tasks.size(), spec.samples());
  for (std::size_t i = 0; i < plan.tasks.size(); ++i) {
    const TaskEntry& t = plan.tasks[i];
    EXPECT_EQ(t.key.index, i);
    EXPECT_EQ(t.key.covIndex, i / 4);
    EXPECT_EQ(t.key.realization, static_cast<std::int64_t>(i % 4));
    EXPECT_EQ(taskIndex(spec, t.key.covIndex, t.key.realization), i);
    EXPECT_EQ(t.cov, spec.sample.cov[i / 4].seedKey());
    EXPECT_GT(t.expectedCost, 0);
  }
}

TEST(TaskList, SeedsComeFromSeedCovValueAndRealizationOnly) {
  const CampaignSpec spec = campaign(test::fakeCampaign(99));
  const TaskList plan = makeTaskList(spec);
  for (const TaskEntry& t : plan.tasks) {
    const auto r = static_cast<std::uint64_t>(t.key.realization);
    EXPECT_EQ(t.seedPsd, streamSeed(99, stream::kPsd, t.cov, r));
    EXPECT_EQ(t.seedRadii, streamSeed(99, stream::kRadii, t.cov, r));
    EXPECT_EQ(t.seedPlacement, streamSeed(99, stream::kPlacement, t.cov, r));
  }
  // Editing the COV list (a level removed, one added in front) changes no other realization's seeds.
  std::string edited = test::fakeCampaign(99);
  edited.replace(edited.find("[0, 0.05, 0.1]"), 14, "[0.2, 0.1, 0]");
  const TaskList other = makeTaskList(campaign(edited));
  for (const TaskEntry& a : plan.tasks)
    for (const TaskEntry& b : other.tasks)
      if (a.cov == b.cov && a.key.realization == b.key.realization) {
        EXPECT_EQ(a.seedPsd, b.seedPsd);
        EXPECT_EQ(a.seedRadii, b.seedRadii);
        EXPECT_EQ(a.seedPlacement, b.seedPlacement);
      }
  // Every seed differs from every other.
  std::vector<std::uint64_t> all;
  for (const TaskEntry& t : plan.tasks) all.insert(all.end(), {t.seedPsd, t.seedRadii, t.seedPlacement});
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end());
}

TEST(TaskList, LongestExpectedFirstThenByIndex) {
  const CampaignSpec spec = campaign(test::fakeCampaign());
  const TaskList plan = makeTaskList(spec, [](const CampaignSpec&, const TaskKey& k) {
    return static_cast<double>(k.index % 3);  // 2, 1, 0 repeating
  });
  ASSERT_EQ(plan.order.size(), 12u);
  const std::vector<std::size_t> expected = {2, 5, 8, 11, 1, 4, 7, 10, 0, 3, 6, 9};
  EXPECT_EQ(plan.order, expected);
  // The default model: every task of a sweep costs the same, so the order is the index order.
  const TaskList uniform = makeTaskList(spec);
  for (std::size_t i = 0; i < uniform.order.size(); ++i) EXPECT_EQ(uniform.order[i], i);
}

TEST(TaskList, StoreInfoCarriesThePlan) {
  const CampaignSpec spec = campaign(test::fakeCampaign());
  const StoreCreateInfo info = storeCreateInfo(spec, makeTaskList(spec));
  EXPECT_EQ(info.layout.tasks, 12u);
  EXPECT_EQ(info.layout.csaCount, 2u);
  EXPECT_EQ(info.layout.cycleCap, 12u);
  EXPECT_EQ(info.layout.sieveCount, spec.material.sieveSize.size());
  EXPECT_EQ(info.campaignYaml, spec.sourceText);
  EXPECT_EQ(info.rows.size(), 12u);
  EXPECT_EQ(info.covPerSieve.size(), 3u);
}

}  // namespace
}  // namespace sgf
