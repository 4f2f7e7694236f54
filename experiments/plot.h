#pragma once
// Figures drawn by gnuplot (pngcairo, svg and, for the paper style, pdfcairo terminals): each
// figure is written as a data file, a gnuplot script that reads it (kept, so a figure can be
// restyled and redrawn by hand), and the images the script produces. gnuplot draws into
// temporary siblings (".NAME.tmp.PID.N"); only when it succeeded and every image is non-empty are
// they written to their final paths by the rule of core/io.h, so a failure (a full disk) leaves
// the previous figure, or none, never a partial one. Curves differ by colour, dash type and
// marker, so they stay apart in grey and where they overlap (docs/statistics.md, "Figures").

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cipg {

/// One curve with an optional confidence band (lo/hi empty for none).
struct Series {
  /// How the curve and its interval are drawn.
  enum class Style {
    kBand,       ///< line (with points when short) and a shaded lo-hi band
    kErrorBars,  ///< line through points with lo-hi error bars (few x values, e.g. a sweep's grid axis)
    kPoints,     ///< points with lo-hi error bars, no line (scattered x, e.g. random samples)
  };
  std::string title;
  std::vector<double> x, y, lo, hi;
  Style style = Style::kBand;
};

/// A 2-D line figure.
struct Figure {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  bool log_y = false;  ///< band lows <= 0 are drawn at the smallest positive value of the figure (never dropped)
  bool log_x = false;
  std::optional<std::pair<double, double>> y_range;   ///< the drawn y range; empty = automatic
  std::optional<std::pair<double, double>> feasible;  ///< the values the metric can take (success [0, 1], steps [0, cap]): curves and bands are clipped to it
  std::string caption;  ///< one line under the plot saying what the band is (band_caption); empty = none
  bool paper_style = false;   ///< also write stem.pdf (pdfcairo): no title, legend inside the plot
  std::string paper_key;  ///< where the legend sits inside the paper-style plot ("top left", a gnuplot key position); empty = the corner covering the fewest drawn values
  std::vector<std::pair<double, std::string>> x_tics;  ///< labelled x positions (categorical axes); empty = automatic
};

/// The caption of a band of 95% percentile bootstrap intervals of `statistic` over `runs` runs:
/// "shaded: 95% bootstrap CI of the mean over 20 runs (2000 resamples)".
std::string band_caption(int runs, const std::string& statistic = "mean");

/// Writes stem.dat, stem.gp, stem.png, stem.svg and, for a paper-style figure, stem.pdf; returns
/// false (and fills `error`) if gnuplot is missing or fails, leaving the data and script in place
/// and the images as they were.
bool write_figure(const Figure& figure, const std::filesystem::path& stem, std::string* error = nullptr);

}  // namespace cipg
