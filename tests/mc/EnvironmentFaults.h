#pragma once
// The test farm binary's faults (mc/FaultInjection.h), read from its environment; every rank counts
// for itself, across every runFarm of the process (a calibration runs one per evaluation), and kills
// itself with SIGKILL:
//   SGF_TEST_KILL_AFTER_TASKS=k        after its k-th task is completely written
//   SGF_TEST_KILL_DURING_WRITE=k       in its k-th task write, after the results, before outcome/status
//   SGF_TEST_KILL_MID_TASK=s           once a task has run s steps (slices × slice size): checkpoint, kill
//   SGF_TEST_KILL_DURING_CHECKPOINT=k  in its k-th checkpoint write, half-way through the temporary file
//   SGF_TEST_INTERRUPT_AFTER_TASKS=k   raise SIGUSR1 on itself after its k-th task (the clean path)
namespace sgf::test {

/// Installs them for the rest of the process (none set: the farm runs as in sgf-mc).
void installEnvironmentFaults();

}  // namespace sgf::test
