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
};

class Error : public std::runtime_error {
public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  int exitCode() const noexcept { return kind_ == ErrorKind::BadInput ? 2 : 1; }

private:
  ErrorKind kind_;
};

[[noreturn]] inline void badInput(const std::string& what) { throw Error(ErrorKind::BadInput, what); }

}  // namespace sgf
