#pragma once
// The farm's task list: the COV list × realizations, one task per realization (the task runs
// every CSA on its sample). Task index = row in the store, cov-major: index = (tasks of the levels before
// covIndex) + realization; a level may have its own count. A task's seeds come from (campaign seed, stream name, COV value, realization index)
// only, through streamSeed (core/README.md §6): never from the rank, the time or the order.
// Tasks run longest expected first (ties by index), so the long ones do not end the campaign alone.
#include <cstdint>
#include <functional>
#include <vector>

#include "Campaign.h"
#include "Store.h"
#include "Task.h"

namespace sgf {

struct TaskEntry {
  TaskKey key;
  double cov = 0;                    // the COV level's value (its seed key)
  std::uint64_t seedPsd = 0, seedRadii = 0, seedPlacement = 0;
  double expectedCost = 0;           // particle-steps
};

struct TaskList {
  std::vector<TaskEntry> tasks;    // by index
  std::vector<std::size_t> order;    // indices, longest expected first, then by index
};

/// Expected cost of a task in particle-steps; the default is CostEstimate's typical cost of one
/// sample's tests (N × steps per cycle × 20 cycles × CSAs), the same for every task of a sweep.
using CostModel = std::function<double(const CampaignSpec&, const TaskKey&)>;

TaskList makeTaskList(const CampaignSpec& spec, const CostModel& cost = {});

/// The task of a (COV level, realization) pair.
std::size_t taskIndex(const CampaignSpec& spec, std::size_t covIndex, std::int64_t realization);

/// What the store keeps of the plan (layout, attributes, plan rows).
StoreCreateInfo storeCreateInfo(const CampaignSpec& spec, const TaskList& plan);

}  // namespace sgf
