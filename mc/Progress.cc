#include "Progress.h"

#include <cmath>
#include <cstdio>

#include "Log.h"

namespace sgf {

Progress::Progress(std::ostream& out, bool terminal, std::size_t total, std::size_t done, std::size_t failed,
                   double interval)
    : out_(out), terminal_(terminal), total_(total), done_(done), failed_(failed), interval_(interval),
      start_(std::chrono::steady_clock::now()), lastDraw_(start_) {}

std::string Progress::duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const auto t = static_cast<long long>(std::llround(s));
  if (t < 60) std::snprintf(buf, sizeof buf, "%llds", t);
  else if (t < 3600) std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  else if (t < 86400) std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%lldd%02lldh", t / 86400, (t % 86400) / 3600);
  return buf;
}

std::string Progress::line() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t finished = done_ + failed_;
  const std::size_t ranThisRun = doneThisRun_ + failedThisRun_;
  char buf[256];
  std::string text;
  std::snprintf(buf, sizeof buf, "%zu/%zu done, %zu failed", done_, total_, failed_);
  text = buf;
  if (ranThisRun > 0 && elapsed > 0) {
    const double rate = ranThisRun / elapsed;  // tasks per second
    if (rate * 60 >= 1) std::snprintf(buf, sizeof buf, ", %.3g tasks/min", rate * 60);
    else std::snprintf(buf, sizeof buf, ", %.3g tasks/h", rate * 3600);
    text += buf;
    const std::size_t left = total_ > finished ? total_ - finished : 0;
    text += ", ETA " + duration(left / rate);
  }
  text += ", elapsed " + duration(elapsed);
  return text;
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - lastDraw_).count();
  if (!force && since < (terminal_ ? 0.2 : interval_)) return;
  if (!log::enabled(log::Level::info)) return;
  lastDraw_ = now;
  if (terminal_) {
    // Redrawn in place, so without the newline the logger ends each line with.
    out_ << "\r\033[K" << "sgf-mc: " << line() << std::flush;
    drawnInPlace_ = true;
  } else {
    log::info("{}", line());
  }
}

void Progress::taskDone(double) {
  ++done_;
  ++doneThisRun_;
  draw(false);
}

void Progress::taskFailed(const std::string& what) {
  ++failed_;
  ++failedThisRun_;
  if (drawnInPlace_) out_ << "\r\033[K" << std::flush;
  log::warn("{}", what);
}

void Progress::note(const std::string& what) {
  if (drawnInPlace_) out_ << "\r\033[K" << std::flush;
  log::info("{}", what);
  drawnInPlace_ = false;
  draw(terminal_);
}

void Progress::tick() { draw(false); }

void Progress::finish(const std::string& closing) {
  draw(true);
  if (drawnInPlace_) out_ << "\n" << std::flush;
  if (!closing.empty()) log::info("{}", closing);
  drawnInPlace_ = false;
}

}  // namespace sgf
