#pragma once
// The one error type of sgf-mc (one exception type with context, so every message carries where it
// came from).
// `kind` decides the exit code and whether a campaign task fails or the whole run stops.
#include <stdexcept>
#include <string>

namespace sgf {

enum class ErrorKind {
  BadInput,   // the user's input is wrong: exit code 2, nothing written
  Numerical,  // a simulation blew up or produced non-finite values: the task fails, the campaign goes on
  Physical,   // a target cannot be reached (e.g. a void ratio out of reach): the task fails
  Runtime,    // I/O, MPI or anything else at run time: exit code 1
  Interrupted,  // a signal asked the run to stop: the task is dropped (it resumes), the run exits 3
};

class Error : public std::runtime_error {
public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  int exitCode() const noexcept {
    return kind_ == ErrorKind::BadInput ? 2 : kind_ == ErrorKind::Interrupted ? kInterruptedExitCode : 1;
  }
  /// The exit code of a run stopped by a signal whose store resumes (README, "The command line").
  static constexpr int kInterruptedExitCode = 3;

private:
  ErrorKind kind_;
};

/// Throws Error(Interrupted) when `stopRequested` says so: long loops that cannot be split into the
/// farm's slices (consolidation, re-stabilisation) call it, so a signal takes effect within a slice.
template <class F>
inline void pollStop(const F& stopRequested) {
  if (stopRequested && stopRequested()) throw Error(ErrorKind::Interrupted, "interrupted");
}

[[noreturn]] inline void badInput(const std::string& what) { throw Error(ErrorKind::BadInput, what); }

}  // namespace sgf
