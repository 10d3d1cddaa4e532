#pragma once
// The stop contract of a run (README, "The command line"): SIGTERM, SIGINT and SIGUSR1 set a flag that
// every rank reads between slices (and long unsplittable loops poll, core/Error.h pollStop); the run
// checkpoints, prints interruptedLine() on rank 0 and exits Error::kInterruptedExitCode. A rank whose
// launcher (mpirun, orted) is gone ends at once instead of holding the store's lock.
#include <functional>
#include <string>

namespace sgf {

/// Installs the SIGTERM, SIGINT and SIGUSR1 handlers (runFarm does it); interruptRequested() reads the flag.
void installInterruptHandlers();
bool interruptRequested();
void clearInterrupt();

/// A second source of the flag, polled by interruptPending(): a worker's look for the master's
/// INTERRUPT message while it runs a loop that cannot serve messages. Empty: none.
void setInterruptProbe(std::function<bool()> probe);
/// The flag, or the probe (which then sets the flag): what long loops poll.
bool interruptPending();

/// The command line that started this process, shell-quoted; under an MPI launcher, the launcher's
/// own command line when it is this process's parent, else `mpirun -n <ranks>` before it.
std::string resumeCommand(int ranks);

/// "interrupted by SIGTERM, resume with `<resumeCommand>`" followed by `details` (no "sgf-mc: ").
std::string interruptedLine(int ranks, const std::string& details);

/// Under an MPI launcher (Open MPI's or a PMI/PMIx one), starts a thread that ends this process with
/// SIGKILL once its parent is gone: a killed mpirun must not leave ranks behind that still hold the
/// store's lock. A no-op otherwise (a plain `sgf-mc ...` may outlive its shell, e.g. under nohup).
void watchLauncher();

}  // namespace sgf
