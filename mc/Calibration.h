#pragma once
// campaign.type: calibrate (analysis/README.md §8): Nelder–Mead (GSL nmsimplex2, analysis/
// SimplexCalibration) over the free contact parameters, minimising Σ w_j (ln N_U,j − ln target_j)².
//
// GSL asks for one point at a time, so the parallelism is inside an evaluation: its tests (every
// target CSA on each of `seeds` samples, the same samples for every point: common random numbers) go
// to the farm at once, as one batch of tasks. The store is sized by the evaluation budget: slot e holds
// tasks e·seeds … e·seeds + seeds − 1, and its parameter point is written with its rows.
//
// Resume by replay: the optimiser is deterministic, so a rerun starts it again from the start with a
// cache of the points the store already holds; those are not recomputed, and the first point that is
// not complete (an interrupted evaluation) finds its slot by its parameters and finishes only its
// missing tasks. The end state is the same as an uninterrupted run's.
//
// A point's result per target: the geometric mean of N_U over its seeds, a censored seed counting at
// the cycles it ran (a lower bound); liquefied when every seed liquefied, else censored (the campaign's
// `censored` policy decides); failed when every seed failed. The history, the best point and N_U against the targets go to <store>-calibration/.
#include "Campaign.h"
#include "Farm.h"
#include "Task.h"

namespace sgf {

/// Collective over MPI_COMM_WORLD; returns the exit code (0 also when interrupted: rerun to resume).
int runCalibration(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options);

}  // namespace sgf
