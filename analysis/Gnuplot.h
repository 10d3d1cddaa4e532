#pragma once
// Plots for the analysis stage (fatigue curves CSR–N_U, histograms of N_U and θ, scatter of ensembles)
// written as gnuplot input: one data file and one script per plot, kept next to the images so a user
// can restyle and re-render a figure with `gnuplot STEM.gp` in that directory. The script renders a
// PNG (pngcairo) and an SVG. gnuplot is looked up on PATH at each call; when it is absent, or fails,
// the data and script stay, nothing is thrown, and the result says the images were skipped.
//
// Text: title, axis labels and legend entries use gnuplot's enhanced text when Plot::enhanced is set
// (N_U, k_s, log_{10} and 10^3 render with sub- and superscripts); wrap text that must print as is
// (file names, store keys) in gnuplotLiteral(). Point labels are always literal. UTF-8 (θ, σ, ε) is fine.
#include <optional>
#include <string>
#include <vector>

namespace sgf {

struct Histogram;

enum class PlotStyle { Points, Lines, LinesPoints, Boxes };

struct PlotSeries {
  std::string label;                     // legend entry; empty: none
  std::vector<double> x, y;              // same size; non-finite values are written as NaN (gaps)
  std::vector<double> yerr;              // empty, or symmetric error bars (same size as y)
  std::vector<double> width;             // Boxes only: empty (adjacent boxes), or each box's width
  std::vector<std::string> pointLabels;  // empty, or a text printed beside each point
  PlotStyle style = PlotStyle::Points;
};

struct Plot {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;        // decimal log axes (gnuplot skips points ≤ 0 on them)
  std::optional<double> xmin, xmax, ymin, ymax;  // axis range; default: automatic
  std::string legend = "top right";      // gnuplot `set key` position words; "off" hides the legend
  bool enhanced = true;                  // enhanced text in title, axis labels and legend
  int widthPx = 1000, heightPx = 700;    // image size (PNG pixels; SVG the same in its own units)
  std::vector<PlotSeries> series;
  std::vector<std::string> extra;        // raw gnuplot commands inserted before `plot` (arrows, fits)
};

struct PlotFiles {
  std::vector<std::string> files;  // paths written, in dir: STEM.dat, STEM.gp, and STEM.png, STEM.svg when rendered (STEM.log when gnuplot said something)
  bool rendered = false;           // both images were produced
  std::string message;             // empty on success; else why the images are missing (or gnuplot's warnings)
};

/// Writes DIR/STEM.dat and DIR/STEM.gp (creating DIR), then runs gnuplot in DIR to make STEM.png and
/// STEM.svg. BadInput: a stem that is empty or holds '/', quotes or whitespace; a series whose sizes
/// disagree. Runtime: DIR cannot be created or written. A plot without any data point writes nothing
/// and says so in `message`.
PlotFiles writePlot(const Plot& plot, const std::string& dir, const std::string& stem);

/// Runs gnuplot on DIR/SCRIPT with DIR as its working directory (no shell: paths are never quoted into a
/// command line), its output into DIR/SCRIPT.log when it said anything. Returns "" on success, else why not.
std::string runGnuplotScript(const std::string& dir, const std::string& script);

/// The first executable `program` in the directories of $PATH, or "" (also when PATH is unset).
std::string findOnPath(const std::string& program);

/// `text` with gnuplot's enhanced-text specials (^ _ @ & ~ { } and backslash) escaped, to print it unchanged.
std::string gnuplotLiteral(const std::string& text);

/// A Boxes series of a histogram: bin centres, counts (or densities) and bin widths.
PlotSeries histogramSeries(const Histogram& h, const std::string& label, bool density = false);

}  // namespace sgf
