// Figures (experiments/plot.h): complete or absent images, clipping, log floors, paper style.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/plot.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cipg_test_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The gnuplot executable on PATH, or empty.
fs::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "gnuplot").c_str(), X_OK) == 0) return fs::path(d) / "gnuplot";
  return {};
}

// Replaces PATH for the lifetime of the object (write_figure finds gnuplot on PATH).
struct PathOverride {
  std::string saved;
  explicit PathOverride(const std::string& path) : saved(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~PathOverride() { ::setenv("PATH", saved.c_str(), 1); }
};

// A folder holding a fake `gnuplot` shell script with the given body.
fs::path fake_gnuplot(const fs::path& dir, const std::string& body) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\n" << body << "\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  return bin;
}

size_t temporaries_in(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

Figure success_figure() {
  Figure f;
  f.title = "Fig. 7: success rate";
  f.xlabel = "iteration";
  f.ylabel = "success rate";
  f.feasible = std::make_pair(0.0, 1.0);
  f.caption = band_caption(20);
  f.paper_style = true;
  f.paper_key = "bottom right";
  for (int s = 0; s < 3; ++s) {
    Series ser;
    ser.title = "algorithm " + std::to_string(s);
    for (int i = 0; i <= 10; ++i) {
      ser.x.push_back(i);
      ser.y.push_back(0.1 * i);
      ser.lo.push_back(0.1 * i - 0.3);  // a Student-t band would leave [0, 1] at both ends
      ser.hi.push_back(0.1 * i + 0.3);
    }
    f.series.push_back(ser);
  }
  return f;
}

// The rows "x y lo hi" of series `index` in a figure's data file.
std::vector<std::vector<double>> data_rows(const fs::path& dat, size_t index) {
  std::ifstream in(dat);
  std::vector<std::vector<double>> rows;
  size_t block = 0;
  int blank = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (++blank == 2) ++block;
      continue;
    }
    blank = 0;
    if (line[0] == '#' || block != index) continue;
    std::istringstream s(line);
    std::vector<double> row(4);
    for (double& v : row) s >> v;
    rows.push_back(row);
  }
  return rows;
}

TEST(Plot, WritesCompleteImagesClippedToTheFeasibleRange) {
  if (find_gnuplot().empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_dir("ok");
  std::string error;
  ASSERT_TRUE(write_figure(success_figure(), dir / "fig7", &error)) << error;
  for (const char* ext : {".png", ".svg", ".pdf", ".dat", ".gp"}) {
    ASSERT_TRUE(fs::exists(dir / ("fig7" + std::string(ext)))) << ext;
    EXPECT_GT(fs::file_size(dir / ("fig7" + std::string(ext))), 100u) << ext;
  }
  EXPECT_FALSE(fs::exists(dir / "fig7.log"));
  EXPECT_EQ(temporaries_in(dir), 0u);
  EXPECT_EQ(slurp(dir / "fig7.pdf").substr(0, 5), "%PDF-");
  EXPECT_EQ(slurp(dir / "fig7.png").substr(1, 3), "PNG");
  // cairo's time stamp is replaced by a fixed date (the figure depends on its data only)
  EXPECT_NE(slurp(dir / "fig7.pdf").find("/CreationDate (D:19700101000000"), std::string::npos);
  for (size_t s = 0; s < 3; ++s)
    for (const auto& row : data_rows(dir / "fig7.dat", s)) {
      EXPECT_GE(row[2], 0.0);
      EXPECT_LE(row[3], 1.0);
      EXPECT_LE(row[2], row[1]);
      EXPECT_GE(row[3], row[1]);
    }
  EXPECT_EQ(data_rows(dir / "fig7.dat", 0).size(), 11u);
  const std::string gp = slurp(dir / "fig7.gp");
  EXPECT_NE(gp.find("shaded: 95% bootstrap CI of the mean over 20 runs (2000 resamples)"), std::string::npos);
  EXPECT_NE(gp.find("set key inside bottom right"), std::string::npos);
  EXPECT_NE(gp.find("unset title"), std::string::npos);
  // three curves, three dash types and three markers
  for (const char* style : {"dt 1 pt 7", "dt 2 pt 5", "dt 3 pt 9"}) EXPECT_NE(gp.find(style), std::string::npos) << style;
  // the kept script redraws the final images by hand
  EXPECT_NE(gp.find("out_png = 'fig7.png'"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Plot, LogAxisBandLowsStayPositive) {
  if (find_gnuplot().empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_dir("log");
  Figure f;
  f.log_y = true;
  Series s;
  s.title = "mse";
  s.x = {0, 1, 2};
  s.y = {1.0, 0.1, 0.01};
  s.lo = {0.5, -0.2, 0.0};  // lows a symmetric interval gives; gnuplot would drop them on a log axis
  s.hi = {2.0, 0.3, 0.05};
  f.series.push_back(s);
  std::string error;
  ASSERT_TRUE(write_figure(f, dir / "mse", &error)) << error;
  const auto rows = data_rows(dir / "mse.dat", 0);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[0][2], 0.5);
  EXPECT_DOUBLE_EQ(rows[1][2], 0.01);  // the smallest positive value of the figure
  EXPECT_DOUBLE_EQ(rows[2][2], 0.01);
  EXPECT_FALSE(fs::exists(dir / "mse.pdf"));  // not paper style
  fs::remove_all(dir);
}

// gnuplot draws its images, then fails: the previous figure stays, byte for byte, and no
// temporary or partial image is left.
TEST(Plot, FailedGnuplotLeavesThePreviousFigureAndNoPartialOne) {
  const fs::path real = find_gnuplot();
  if (real.empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_dir("fail");
  std::string error;
  ASSERT_TRUE(write_figure(success_figure(), dir / "fig7", &error)) << error;
  const std::string png = slurp(dir / "fig7.png"), pdf = slurp(dir / "fig7.pdf");
  Figure changed = success_figure();
  changed.series.pop_back();
  {
    PathOverride path(
        fake_gnuplot(dir, "'" + real.string() + "' \"$@\"\necho 'simulated gnuplot error' >&2\nexit 1").string());
    EXPECT_FALSE(write_figure(changed, dir / "fig7", &error));
    EXPECT_NE(error.find("gnuplot failed"), std::string::npos) << error;
    EXPECT_NE(error.find("fig7.log"), std::string::npos) << error;
  }
  EXPECT_EQ(slurp(dir / "fig7.png"), png);
  EXPECT_EQ(slurp(dir / "fig7.pdf"), pdf);
  EXPECT_EQ(temporaries_in(dir), 0u);
  // gnuplot's messages are kept for the user
  EXPECT_NE(slurp(dir / "fig7.log").find("simulated gnuplot error"), std::string::npos);
  // a new figure that fails is absent, not empty
  {
    PathOverride path(fake_gnuplot(dir, "'" + real.string() + "' \"$@\"\nexit 1").string());
    EXPECT_FALSE(write_figure(changed, dir / "other", &error));
  }
  for (const char* ext : {".png", ".svg", ".pdf"}) EXPECT_FALSE(fs::exists(dir / ("other" + std::string(ext)))) << ext;
  EXPECT_FALSE(fs::exists(dir / "other.log"));  // gnuplot said nothing: no empty log is left (a full disk)
  EXPECT_TRUE(fs::exists(dir / "other.gp"));
  EXPECT_EQ(temporaries_in(dir), 0u);
  fs::remove_all(dir);
}

// A full disk: gnuplot (cairo) reports success but its images are empty. No 0-byte figure results.
TEST(Plot, EmptyImagesFromGnuplotAreNotInstalled) {
  const fs::path real = find_gnuplot();
  if (real.empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_dir("empty");
  const std::string truncate = "'" + real.string() + "' \"$@\" || exit 1\ncd '" + dir.string() +
                               "' && for f in .*.tmp.*; do : > \"$f\"; done\nexit 0";
  std::string error;
  {
    PathOverride path(fake_gnuplot(dir, truncate).string());
    EXPECT_FALSE(write_figure(success_figure(), dir / "fig7", &error));
  }
  EXPECT_NE(error.find("empty image"), std::string::npos) << error;
  for (const char* ext : {".png", ".svg", ".pdf"}) EXPECT_FALSE(fs::exists(dir / ("fig7" + std::string(ext)))) << ext;
  EXPECT_EQ(temporaries_in(dir), 0u);
  fs::remove_all(dir);
}

TEST(Plot, MissingGnuplotIsNamedAndWritesNoImage) {
  const fs::path dir = fresh_dir("missing");
  fs::create_directories(dir / "empty_bin");
  std::string error;
  {
    PathOverride path((dir / "empty_bin").string());
    EXPECT_FALSE(write_figure(success_figure(), dir / "fig7", &error));
  }
  EXPECT_NE(error.find("gnuplot is not installed"), std::string::npos) << error;
  EXPECT_TRUE(fs::exists(dir / "fig7.dat"));
  EXPECT_TRUE(fs::exists(dir / "fig7.gp"));
  EXPECT_FALSE(fs::exists(dir / "fig7.png"));
  EXPECT_EQ(temporaries_in(dir), 0u);
  fs::remove_all(dir);
}

// The paper-style legend goes to the corner the curves leave free.
TEST(Plot, PaperLegendAvoidsTheCurves) {
  if (find_gnuplot().empty()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fresh_dir("key");
  const auto key_of = [&](double level) {
    Figure f = success_figure();
    f.paper_key.clear();
    f.y_range = std::make_pair(-0.02, 1.02);
    for (Series& s : f.series) {
      s.y.assign(s.x.size(), level);
      s.lo.assign(s.x.size(), level);
      s.hi.assign(s.x.size(), level);
    }
    std::string error;
    EXPECT_TRUE(write_figure(f, dir / "key", &error)) << error;
    const std::string gp = slurp(dir / "key.gp");
    const size_t at = gp.find("set key inside ");
    return at == std::string::npos ? std::string() : gp.substr(at + 15, gp.find(" opaque", at) - at - 15);
  };
  EXPECT_EQ(key_of(0.0), "top right");     // every run fails: the curves lie along the bottom
  EXPECT_EQ(key_of(1.0), "bottom right");  // every run succeeds: along the top
  fs::remove_all(dir);
}

TEST(Plot, BandCaptionNamesTheIntervalAndTheRuns) {
  EXPECT_EQ(band_caption(20), "shaded: 95% bootstrap CI of the mean over 20 runs (2000 resamples)");
  EXPECT_EQ(band_caption(1, "IQM"), "shaded: 95% bootstrap CI of the IQM over 1 run (2000 resamples)");
}

}  // namespace
}  // namespace cipg
