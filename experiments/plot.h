#pragma once
// Figures drawn by gnuplot (pngcairo and svg terminals): each figure is written as a data file,
// a gnuplot script that reads it (kept, so a figure can be restyled and redrawn by hand), and
// the PNG and SVG the script produces.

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
  bool log_y = false;
  bool log_x = false;
  std::optional<std::pair<double, double>> y_range;
  std::vector<std::pair<double, std::string>> x_tics;  ///< labelled x positions (categorical axes); empty = automatic
};

/// Writes stem.dat, stem.gp, stem.png and stem.svg; returns false (and fills `error`) if gnuplot
/// is missing or fails, leaving the data and script in place.
bool write_figure(const Figure& figure, const std::filesystem::path& stem, std::string* error = nullptr);

}  // namespace cipg
