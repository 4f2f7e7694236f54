// cipg_stats_coverage: the coverage of the suite's 95% intervals (experiments/stats.h), measured by
// simulation at the run counts the reproduction profiles use (5, 10 and 20 runs). For each
// distribution with a known mean, `trials` samples of n runs are drawn and each interval method is
// computed on each sample; coverage is the fraction of intervals that contain the true value.
//
//   cipg_stats_coverage [--trials N] [--out FOLDER]
//
// writes FOLDER/coverage.md (docs/generated/coverage.md: the table docs/statistics.md quotes) and
// FOLDER/coverage.csv. Deterministic: the samples come from pcg32 with fixed seeds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <pcg_random.hpp>

#include "core/version.h"
#include "experiments/stats.h"

namespace {

using cipg::Bounds;
using cipg::MeanInterval;

constexpr double kInf = std::numeric_limits<double>::infinity();

double uniform(pcg32& g) { return (static_cast<double>(g()) + 0.5) / 4294967296.0; }
double normal(pcg32& g) {  // Box-Muller, one value per pair of uniforms
  return std::sqrt(-2 * std::log(uniform(g))) * std::cos(2 * 3.14159265358979323846 * uniform(g));
}
double binomial_rate(pcg32& g, int trials, double p) {
  int k = 0;
  for (int i = 0; i < trials; ++i) k += uniform(g) < p ? 1 : 0;
  return static_cast<double>(k) / trials;
}
// Beta(8, 2): the 8th smallest of 9 uniforms, i.e. the second largest
double beta_8_2(pcg32& g) {
  double first = 0, second = 0;
  for (int i = 0; i < 9; ++i) {
    const double u = uniform(g);
    if (u > first) {
      second = first;
      first = u;
    } else if (u > second) {
      second = u;
    }
  }
  return second;
}

// A distribution of one run's score with its true mean and the values the score can take.
struct Distribution {
  std::string id, what;
  double mean;
  Bounds bounds;
  std::function<double(pcg32&)> draw;
};

std::vector<Distribution> distributions() {
  return {
      {"normal", "normal (0, 1)", 0.0, {}, [](pcg32& g) { return normal(g); }},
      {"exponential", "exponential (mean 1): skewed", 1.0, {0, kInf}, [](pcg32& g) { return -std::log(uniform(g)); }},
      {"lognormal", "log-normal (0, 1): strongly skewed, like MSEs", std::exp(0.5), {0, kInf},
       [](pcg32& g) { return std::exp(normal(g)); }},
      {"success", "success rate of 100 episodes, p ~ Beta(8, 2) per run", 0.8, {0, 1},
       [](pcg32& g) { return binomial_rate(g, 100, beta_8_2(g)); }},
      {"steps", "steps capped at 5000, min(5000, exponential (mean 2000))", 2000 * (1 - std::exp(-2.5)), {0, 5000},
       [](pcg32& g) { return std::min(5000.0, -2000 * std::log(uniform(g))); }},
      {"ceiling", "success piled at 1: 1 with p 0.85, else a rate of 100 episodes at p 0.6", 0.85 + 0.15 * 0.6, {0, 1},
       [](pcg32& g) { return uniform(g) < 0.85 ? 1.0 : binomial_rate(g, 100, 0.6); }},
  };
}

struct Cell {
  std::string family, method, distribution, what;
  int n;
  double coverage, median_width;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// coverage of `interval` over `trials` samples of n runs drawn by `sample`
Cell measure(const std::string& family, const std::string& method, const std::string& dist, const std::string& what,
             int n, int trials, double truth, uint64_t seed,
             const std::function<std::vector<double>(pcg32&, int)>& sample,
             const std::function<MeanInterval(const std::vector<double>&)>& interval) {
  pcg32 g(seed, static_cast<uint64_t>(n));
  int covered = 0;
  std::vector<double> widths;
  for (int t = 0; t < trials; ++t) {
    const MeanInterval m = interval(sample(g, n));
    covered += m.low <= truth && truth <= m.high ? 1 : 0;
    widths.push_back(m.high - m.low);
  }
  return {family, method, dist, what, n, static_cast<double>(covered) / trials, median(widths)};
}

std::string fixed(double x, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, x);
  return b;
}

std::string general(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 2000;
  std::filesystem::path out = ".";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: cipg_stats_coverage [--trials N] [--out FOLDER]\n";
      return 2;
    }
  }
  if (trials < 1) {
    std::cerr << "cipg_stats_coverage: --trials must be a positive integer\n";
    return 2;
  }
  const int sizes[] = {5, 10, 20};
  std::vector<Cell> cells;
  uint64_t seed = 2021;
  for (const Distribution& d : distributions()) {
    auto sample = [&d](pcg32& g, int n) {
      std::vector<double> x(static_cast<size_t>(n));
      for (double& v : x) v = d.draw(g);
      return x;
    };
    for (int n : sizes) {
      // both methods see the same samples (the same generator seed)
      cells.push_back(measure("mean", "percentile", d.id, d.what, n, trials, d.mean, seed, sample,
                              [](const std::vector<double>& x) { return cipg::mean_interval(x); }));
      cells.push_back(measure("mean", "studentized", d.id, d.what, n, trials, d.mean, seed, sample,
                              [&d](const std::vector<double>& x) { return cipg::studentized_mean_interval(x, d.bounds); }));
    }
    ++seed;
  }
  // paired runs: x = z + e, y = z + e' + 0.5 with a shared z (correlation 0.9, as the seeds of one
  // run make the algorithms' scores), the difference of the means is 0.5
  const double rho = 0.9, shift = 0.5;
  for (int n : sizes) {
    auto pairs = [&](pcg32& g, int runs) {
      std::vector<double> x, y;
      for (int i = 0; i < runs; ++i) {
        const double z = normal(g);
        x.push_back(std::sqrt(rho) * z + std::sqrt(1 - rho) * normal(g) + shift);
        y.push_back(std::sqrt(rho) * z + std::sqrt(1 - rho) * normal(g));
      }
      std::vector<double> both = x;
      both.insert(both.end(), y.begin(), y.end());
      return both;
    };
    auto split = [](const std::vector<double>& both, std::vector<double>& x, std::vector<double>& y) {
      const auto half = static_cast<std::ptrdiff_t>(both.size() / 2);
      x.assign(both.begin(), both.begin() + half);
      y.assign(both.begin() + half, both.end());
    };
    cells.push_back(measure("paired", "paired difference (studentized)", "correlated", "x - y, correlation 0.9, mean 0.5",
                            n, trials, shift, 77, pairs, [&](const std::vector<double>& both) {
                              std::vector<double> x, y;
                              split(both, x, y);
                              return cipg::paired_difference_interval(x, y);
                            }));
    // the same difference from the two means' percentile intervals taken apart (unpaired): the
    // interval of x's mean minus the interval of y's mean, [lx - hy, hx - ly]
    cells.push_back(measure("paired", "unpaired (two percentile intervals)", "correlated",
                            "x - y, correlation 0.9, mean 0.5", n, trials, shift, 77, pairs,
                            [&](const std::vector<double>& both) {
                              std::vector<double> x, y;
                              split(both, x, y);
                              const MeanInterval a = cipg::mean_interval(x), b = cipg::mean_interval(y);
                              return MeanInterval{a.n, a.mean - b.mean, a.low - b.high, a.high - b.low};
                            }));
    // probability of improvement on paired runs: x - y ~ normal (0.5, 1), so P(x > y) = Phi(0.5)
    const double phi_half = 0.5 * std::erfc(-0.5 / std::sqrt(2.0));
    cells.push_back(measure("paired", "probability of improvement (Wilson)", "correlated",
                            "P(x > y) on paired runs, x - y ~ normal (0.5, 1)", n, trials, phi_half, 78,
                            [](pcg32& g, int runs) {
                              std::vector<double> both(2 * static_cast<size_t>(runs), 0.0);
                              for (int i = 0; i < runs; ++i) both[static_cast<size_t>(i)] = normal(g) + 0.5;
                              return both;
                            },
                            [&](const std::vector<double>& both) {
                              std::vector<double> x, y;
                              split(both, x, y);
                              return cipg::paired_improvement_interval(x, y);
                            }));
  }

  std::ostringstream csv, md;
  csv << "family,method,distribution,n,coverage,median_width,trials\n";
  md << "# Coverage of the 95% intervals (generated)\n\n"
     << "Written by `cipg_stats_coverage --trials " << trials << "` (benchmarks/stats_coverage.cc), cipg "
     << cipg::version() << ", commit " << cipg::git_commit() << ". Each value: the fraction of " << trials
     << " simulated samples of n runs whose 95% interval contains the true value (standard error about "
     << fixed(std::sqrt(0.95 * 0.05 / trials), 3) << " near 0.95). Regenerate with `scripts/generate_docs.sh`.\n\n"
     << "| key | value | what |\n|---|---|---|\n";
  for (const Cell& c : cells) {
    const std::string method_key = c.method.substr(0, c.method.find(' '));
    const std::string key = "coverage-" + method_key + "-" + c.distribution + "-" + std::to_string(c.n);
    csv << c.family << ',' << c.method << ',' << c.distribution << ',' << c.n << ',' << fixed(c.coverage, 3) << ','
        << general(c.median_width) << ',' << trials << '\n';
    md << "| <a id=\"" << key << "\"></a>`" << key << "` | " << fixed(c.coverage, 3) << " | coverage of the " << c.method
       << " interval (" << c.family << "), " << c.what << ", n = " << c.n << " |\n";
    const std::string width_key = "width-" + key.substr(std::strlen("coverage-"));
    md << "| <a id=\"" << width_key << "\"></a>`" << width_key << "` | " << general(c.median_width)
       << " | median width of the same intervals |\n";
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  std::ofstream csv_file(out / "coverage.csv"), md_file(out / "coverage.md");
  csv_file << csv.str();
  md_file << md.str();
  if (!csv_file || !md_file) {
    std::cerr << "cipg_stats_coverage: cannot write coverage.csv and coverage.md into '" << out.string() << "'\n";
    return 1;
  }
  std::cout << md.str();
  return 0;
}
