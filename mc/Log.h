#pragma once
// Messages to the user on stderr, one line each, "sgf-mc: " first. Four levels: --quiet keeps warnings
// and errors, --verbose adds debug. Rank 0 speaks for the job: another rank's info and debug lines are
// dropped, but its warnings and errors are printed, since only that rank knows them (its task's
// checkpoint, its failure before an abort). stdout (tables, reports, JSON) never passes through here.
#include <fmt/format.h>

#include <string_view>
#include <utility>

namespace sgf::log {

enum class Level { debug, info, warn, error };

/// Which rank may print an info or debug line: rank 0, or the rank that calls (a worker that
/// describes the workers, where rank 0 cannot see them).
enum class From { RankZero, ThisRank };

/// The rule: at or above the threshold, and from rank 0, a warning or error, or a line `from` ThisRank.
bool prints(Level level, Level threshold, int rank, From from = From::RankZero);

/// The threshold of this process: info by default, warn for --quiet, debug for --verbose.
void setThreshold(Level threshold);
Level threshold();

/// Whether a line of `level` would be printed by this rank (MPI's rank once MPI is up, else 0).
bool enabled(Level level, From from = From::RankZero);

/// Lines under a name of their own ("sgf-mc analyze: ..."); the default channel is "sgf-mc".
class Channel {
 public:
  explicit constexpr Channel(std::string_view name) : name_(name) {}
  /// One line, "NAME: text" (text has no newline).
  void write(Level level, std::string_view text, From from = From::RankZero) const;

  template <class... A>
  void debug(fmt::format_string<A...> f, A&&... a) const {
    emit(Level::debug, From::RankZero, f, std::forward<A>(a)...);
  }
  template <class... A>
  void info(fmt::format_string<A...> f, A&&... a) const {
    emit(Level::info, From::RankZero, f, std::forward<A>(a)...);
  }
  template <class... A>
  void warn(fmt::format_string<A...> f, A&&... a) const {
    emit(Level::warn, From::RankZero, f, std::forward<A>(a)...);
  }
  template <class... A>
  void error(fmt::format_string<A...> f, A&&... a) const {
    emit(Level::error, From::RankZero, f, std::forward<A>(a)...);
  }

 private:
  template <class... A>
  void emit(Level level, From from, fmt::format_string<A...> f, A&&... a) const {
    if (enabled(level, from)) write(level, fmt::format(f, std::forward<A>(a)...), from);
  }
  std::string_view name_;
};

inline constexpr Channel sgfmc{"sgf-mc"};

template <class... A>
void debug(fmt::format_string<A...> f, A&&... a) {
  sgfmc.debug(f, std::forward<A>(a)...);
}
template <class... A>
void info(fmt::format_string<A...> f, A&&... a) {
  sgfmc.info(f, std::forward<A>(a)...);
}
template <class... A>
void warn(fmt::format_string<A...> f, A&&... a) {
  sgfmc.warn(f, std::forward<A>(a)...);
}
template <class... A>
void error(fmt::format_string<A...> f, A&&... a) {
  sgfmc.error(f, std::forward<A>(a)...);
}

}  // namespace sgf::log
