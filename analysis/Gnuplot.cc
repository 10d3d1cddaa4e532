#include "Gnuplot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "Error.h"
#include "Histogram.h"
#include "NumberText.h"

extern char** environ;

namespace sgf {
namespace {

namespace fs = std::filesystem;

// Okabe–Ito colours (distinguishable with the common colour-vision deficiencies), then black.
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#999999"};
// Filled circle, square, triangle up, triangle down, diamond, pentagon, open circle, open square.
const int kPointTypes[] = {7, 5, 9, 11, 13, 15, 6, 4};
constexpr int kStyles = 8;

// A gnuplot single-quoted string: '' is the only escape; newlines would end the command.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "'";
}

// A data-file string column: double quotes delimit it, so an inner one becomes a single quote.
std::string dataString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? '\'' : (c == '\n' || c == '\r') ? ' ' : c;
  return out + "\"";
}

std::string number(double v) { return std::isfinite(v) ? significant(v, 12) : "NaN"; }

void validate(const Plot& plot, const std::string& stem) {
  if (stem.empty()) badInput("writePlot: empty file stem");
  for (char c : stem)
    if (c == '/' || c == '\'' || c == '"' || c == '\\' || std::isspace(static_cast<unsigned char>(c)))
      badInput("writePlot: file stem '" + stem + "' may not contain '/', quotes, backslashes or whitespace");
  if (plot.widthPx < 16 || plot.heightPx < 16) badInput("writePlot: image size below 16 pixels");
  for (const PlotSeries& s : plot.series) {
    const std::string who = "writePlot: series '" + s.label + "': ";
    if (s.x.size() != s.y.size())
      badInput(who + std::to_string(s.x.size()) + " x values but " + std::to_string(s.y.size()) + " y values");
    if (!s.yerr.empty() && s.yerr.size() != s.y.size()) badInput(who + "error bars and y values differ in number");
    if (!s.width.empty() && s.width.size() != s.x.size()) badInput(who + "box widths and x values differ in number");
    if (!s.width.empty() && s.style != PlotStyle::Boxes) badInput(who + "box widths given for a series not drawn as boxes");
    if (!s.pointLabels.empty() && s.pointLabels.size() != s.x.size())
      badInput(who + "point labels and x values differ in number");
  }
}

// Columns of every block: 1 x, 2 y, 3 yerr (0 when none), 4 width (0 when none), 5 label ("-" when none).
void writeData(const Plot& plot, const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw Error(ErrorKind::Runtime, "writePlot: cannot write " + file.string());
  out << "# sgf-mc plot data: one block per series (gnuplot `index`), columns x y yerr width label\n";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    out << "# series " << i << ": " << s.label << "\n";
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      out << number(s.x[k]) << ' ' << number(s.y[k]) << ' ' << (s.yerr.empty() ? "0" : number(s.yerr[k])) << ' '
          << (s.width.empty() ? "0" : number(s.width[k])) << ' '
          << (s.pointLabels.empty() ? std::string("-") : dataString(s.pointLabels[k])) << '\n';
    }
    out << "\n\n";
  }
  if (!out.flush()) throw Error(ErrorKind::Runtime, "writePlot: cannot write " + file.string());
}

std::string plotElements(const Plot& plot, const std::string& data) {
  std::ostringstream p;
  bool first = true;
  const auto element = [&](std::size_t i, const std::string& rest) {
    p << (first ? "plot " : ", \\\n     ") << quoted(data) << " index " << i << ' ' << rest;
    first = false;
  };
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (s.x.empty()) continue;
    const int ls = static_cast<int>(i % kStyles) + 1;
    const std::string title =
        s.label.empty() ? "notitle" : "title " + quoted(s.label) + (plot.enhanced ? "" : " noenhanced");
    const std::string style = " ls " + std::to_string(ls) + ' ';
    const bool err = !s.yerr.empty();
    switch (s.style) {
      case PlotStyle::Points:
        element(i, err ? "using 1:2:3 with yerrorbars" + style + title : "using 1:2 with points" + style + title);
        break;
      case PlotStyle::Lines:
        element(i, err ? "using 1:2:3 with yerrorlines" + style + "pt -1 " + title
                       : "using 1:2 with lines" + style + title);
        break;
      case PlotStyle::LinesPoints:
        element(i, (err ? "using 1:2:3 with yerrorlines" : "using 1:2 with linespoints") + style + title);
        break;
      case PlotStyle::Boxes:
        element(i, (s.width.empty() ? "using 1:2 with boxes" : "using 1:2:4 with boxes") + style + title);
        if (err) element(i, "using 1:2:3 with yerrorbars" + style + "ps 0 notitle");
        break;
    }
    if (!s.pointLabels.empty())
      element(i, "using 1:2:5 with labels left offset char 0.6,0.4 font ',10' textcolor ls " + std::to_string(ls) +
                     " noenhanced notitle");
  }
  return p.str();
}

std::string script(const Plot& plot, const std::string& stem) {
  std::ostringstream g;
  const std::string enh = plot.enhanced ? "" : " noenhanced";
  const std::string size = " size " + std::to_string(plot.widthPx) + ',' + std::to_string(plot.heightPx);
  g << "# Written by sgf-mc. Re-render in this directory with: gnuplot " << stem << ".gp\n"
    << "set encoding utf8\n"
    << "set terminal pngcairo" << size << " enhanced font 'DejaVu Sans,13' linewidth 1.5 background '#ffffff'\n"
    << "set output " << quoted(stem + ".png") << "\n";
  for (int k = 0; k < kStyles; ++k)
    g << "set style line " << k + 1 << " linecolor rgb '" << kColours[k] << "' linewidth 2 pointtype "
      << kPointTypes[k] << " pointsize 1.3\n";
  g << "set style line 101 linecolor rgb '#c4c4c4' linewidth 0.7 dashtype solid\n"
    << "set style line 102 linecolor rgb '#e6e6e6' linewidth 0.5 dashtype solid\n"
    << "set grid xtics ytics" << (plot.logx ? " mxtics" : "") << (plot.logy ? " mytics" : "")
    << " linestyle 101, linestyle 102 back\n"
    << "set style fill transparent solid 0.45 border\n"
    << "set border linewidth 1.2\n"
    << "set tics out nomirror\n"
    << "set mxtics\nset mytics\n"
    << "set bars small\n";
  if (plot.legend == "off") g << "unset key\n";
  else g << "set key " << plot.legend << " box opaque samplen 2.5 spacing 1.2 width 1\n";
  if (!plot.title.empty()) g << "set title " << quoted(plot.title) << " font ',15'" << enh << "\n";
  if (!plot.xlabel.empty()) g << "set xlabel " << quoted(plot.xlabel) << enh << "\n";
  if (!plot.ylabel.empty()) g << "set ylabel " << quoted(plot.ylabel) << enh << "\n";
  if (plot.logx) g << "set logscale x 10\nset mxtics 10\n";
  if (plot.logy) g << "set logscale y 10\nset mytics 10\n";
  const auto range = [&](char axis, const std::optional<double>& lo, const std::optional<double>& hi) {
    if (lo || hi) g << "set " << axis << "range [" << (lo ? number(*lo) : "*") << ':' << (hi ? number(*hi) : "*") << "]\n";
  };
  // Autoscaled ends get a 4 % margin so no point sits on the frame; boxes stand on y = 0.
  bool boxes = false;
  for (const PlotSeries& s : plot.series) boxes = boxes || (s.style == PlotStyle::Boxes && !s.x.empty());
  g << "set offsets graph 0.04, graph 0.04, graph 0.04, graph " << (boxes && !plot.logy ? "0" : "0.04") << "\n";
  range('x', plot.xmin, plot.xmax);
  if (boxes && !plot.logy && !plot.ymin) range('y', 0.0, plot.ymax);
  else range('y', plot.ymin, plot.ymax);
  for (const std::string& e : plot.extra) g << e << "\n";
  g << plotElements(plot, stem + ".dat") << "\n"
    << "set terminal svg" << size << " dynamic enhanced font 'DejaVu Sans,13' linewidth 1.5 background '#ffffff'\n"
    << "set output " << quoted(stem + ".svg") << "\n"
    << "replot\n"
    << "unset output\n";
  return g.str();
}

bool isExecutableFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// Runs `program script` with DIR as working directory and stdout + stderr into DIR/log; exit status
// or −1 when it could not be started.
int runIn(const std::string& program, const fs::path& dir, const std::string& scriptName, const std::string& logName) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, logName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string arg0 = program, arg1 = scriptName;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string firstLines(const fs::path& file, int lines) {
  std::ifstream in(file);
  std::string line, out;
  for (int k = 0; k < lines && std::getline(in, line);) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;  // gnuplot's caret lines
    out += (out.empty() ? "" : " | ") + line;
    ++k;
  }
  return out;
}

}  // namespace

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path || program.empty()) return "";
  if (program.find('/') != std::string::npos) return isExecutableFile(program) ? program : "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (isExecutableFile(candidate)) return candidate;
  }
  return "";
}

std::string runGnuplotScript(const std::string& dir, const std::string& script) {
  const std::string gnuplot = findOnPath("gnuplot");
  if (gnuplot.empty()) return "gnuplot not found on PATH (install gnuplot-nox): " + script + " kept";
  const fs::path d = fs::absolute(dir.empty() ? "." : dir);
  const std::string logName = script + ".log";
  const int rc = runIn(gnuplot, d, script, logName);
  std::error_code ec;
  const bool hasLog = fs::exists(d / logName, ec) && fs::file_size(d / logName, ec) > 0;
  const std::string said = hasLog ? firstLines(d / logName, 3) : "";
  if (!hasLog) fs::remove(d / logName, ec);
  if (rc != 0) return "gnuplot failed on " + (d / script).string() + (said.empty() ? "" : ": " + said);
  return "";
}

std::string gnuplotLiteral(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '^' || c == '_' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

PlotSeries histogramSeries(const Histogram& h, const std::string& label, bool density) {
  PlotSeries s;
  s.label = label;
  s.style = PlotStyle::Boxes;
  s.x = h.centers();
  s.y = density ? h.density : h.counts;
  s.width.resize(h.bins());
  for (std::size_t k = 0; k < h.bins(); ++k) s.width[k] = h.width(k);
  return s;
}

PlotFiles writePlot(const Plot& plot, const std::string& dir, const std::string& stem) {
  validate(plot, stem);
  PlotFiles result;
  bool anyData = false;
  for (const PlotSeries& s : plot.series) anyData = anyData || !s.x.empty();
  if (!anyData) {
    result.message = "plot " + stem + " has no data points: nothing written";
    return result;
  }
  const fs::path d(dir.empty() ? "." : dir);
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec || !fs::is_directory(d)) throw Error(ErrorKind::Runtime, "writePlot: cannot create directory " + d.string());

  const fs::path data = d / (stem + ".dat"), gp = d / (stem + ".gp"), png = d / (stem + ".png"),
                 svg = d / (stem + ".svg"), log = d / (stem + ".log");
  writeData(plot, data);
  {
    std::ofstream out(gp);
    out << script(plot, stem);
    if (!out.flush()) throw Error(ErrorKind::Runtime, "writePlot: cannot write " + gp.string());
  }
  result.files = {data.string(), gp.string()};
  fs::remove(png, ec);
  fs::remove(svg, ec);
  fs::remove(log, ec);

  const std::string gnuplot = findOnPath("gnuplot");
  if (gnuplot.empty()) {
    result.message = "gnuplot not found on PATH: images skipped, data and script kept (" + gp.string() + ")";
    return result;
  }
  const int rc = runIn(gnuplot, fs::absolute(d), stem + ".gp", stem + ".log");
  const bool hasLog = fs::exists(log, ec) && fs::file_size(log, ec) > 0;
  const std::string said = hasLog ? firstLines(log, 3) : "";
  if (!hasLog) fs::remove(log, ec);
  for (const fs::path& image : {png, svg})
    if (fs::exists(image, ec) && fs::file_size(image, ec) > 0) result.files.push_back(image.string());
  if (hasLog) result.files.push_back(log.string());
  result.rendered = rc == 0 && result.files.size() >= 4 && fs::exists(png, ec) && fs::exists(svg, ec);
  if (rc != 0)
    result.message = "gnuplot failed on " + gp.string() + (rc < 0 ? " (could not start it)" : "") +
                     (said.empty() ? "" : ": " + said);
  else if (!result.rendered)
    result.message = "gnuplot produced no images from " + gp.string();
  else if (!said.empty())
    result.message = "gnuplot warnings: " + said;
  return result;
}

}  // namespace sgf
