// Statistics over runs (experiments/stats.h) against closed forms and invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include <pcg_random.hpp>

#include "experiments/stats.h"

namespace cipg {
namespace {

bool same_bits(const MeanInterval& a, const MeanInterval& b) {
  return a.n == b.n && std::memcmp(&a.mean, &b.mean, sizeof(double)) == 0 &&
         std::memcmp(&a.low, &b.low, sizeof(double)) == 0 && std::memcmp(&a.high, &b.high, sizeof(double)) == 0;
}

std::vector<double> normal_sample(pcg32& rng, int n, double mu, double sigma) {
  std::normal_distribution<double> d(mu, sigma);
  std::vector<double> x(static_cast<size_t>(n));
  for (double& v : x) v = d(rng);
  return x;
}

TEST(Stats, IqmOfKnownSamples) {
  // n = 8: the middle four of 1..8 (3, 4, 5, 6)
  EXPECT_DOUBLE_EQ(interquartile_mean({8, 1, 7, 2, 6, 3, 5, 4}), 4.5);
  // n = 4: the middle two
  EXPECT_DOUBLE_EQ(interquartile_mean({0, 10, 20, 1000}), 15);
  // n = 10, values 1..10: quantile function over [0.25, 0.75] covers x(3) for 0.05, x(4..7) for 0.1
  // each and x(8) for 0.05, so IQM = 2 (0.05*3 + 0.1*(4+5+6+7) + 0.05*8) = 5.5
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}), 5.5);
  // n = 5, values 0, 0, 0, 0, 100: the middle half ([1.25, 3.75] of 5 positions) holds only zeros
  EXPECT_DOUBLE_EQ(interquartile_mean({0, 100, 0, 0, 0}), 0);
  // n = 3: positions [0.75, 2.25]: x(1) 0.25, x(2) 1, x(3) 0.25 of 1.5 -> (0.25*1 + 2 + 0.25*9)/1.5
  EXPECT_NEAR(interquartile_mean({9, 1, 2}), (0.25 * 1 + 2 + 0.25 * 9) / 1.5, 1e-15);
  // an outlier does not move it, NaN is skipped
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 3, 4, 5, 6, 7, 1e9, std::nan("")}), 4.5);
  EXPECT_TRUE(std::isnan(interquartile_mean({})));
}

TEST(Stats, ProbabilityOfImprovementClosedForms) {
  const std::vector<double> low = {0.1, 0.2, 0.3}, high = {0.5, 0.6, 0.9, 1.0};
  EXPECT_DOUBLE_EQ(probability_of_improvement(high, low), 1.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, high), 0.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, low), 0.5);
  EXPECT_DOUBLE_EQ(probability_of_improvement({1, 1, 1}, {1, 1}), 0.5);  // ties count one half
  // {1, 3} vs {2, 3}: pairs (1,2)=0 (1,3)=0 (3,2)=1 (3,3)=1/2 -> 1.5 / 4
  EXPECT_DOUBLE_EQ(probability_of_improvement({1, 3}, {2, 3}), 0.375);
  // P(X > Y) + P(Y > X) = 1 for any two samples
  pcg32 rng(7);
  const auto x = normal_sample(rng, 20, 0, 1), y = normal_sample(rng, 17, 0.3, 1);
  EXPECT_NEAR(probability_of_improvement(x, y) + probability_of_improvement(y, x), 1.0, 1e-15);
  // disjoint samples: every resample is disjoint too, so the interval is the point
  const MeanInterval d = improvement_interval(high, low);
  EXPECT_EQ(d.low, 1.0);
  EXPECT_EQ(d.high, 1.0);
  const MeanInterval s = improvement_interval(x, y);
  EXPECT_LE(s.low, s.mean);
  EXPECT_GE(s.high, s.mean);
  EXPECT_GE(s.low, 0.0);
  EXPECT_LE(s.high, 1.0);
  EXPECT_LT(s.low, s.high);
}

// The stratified bootstrap of P(X > Y) against a brute-force recomputation of the same estimator.
TEST(Stats, ImprovementIntervalMatchesBruteForceOnDistinctValues) {
  pcg32 rng(11);
  const auto x = normal_sample(rng, 9, 0.5, 1), y = normal_sample(rng, 6, 0, 1);
  double wins = 0;
  for (double a : x)
    for (double b : y) wins += a > b ? 1 : (a == b ? 0.5 : 0);
  EXPECT_NEAR(probability_of_improvement(x, y), wins / 54, 1e-15);
}

TEST(Stats, MeanIntervalContainsTheMeanAndStaysInsideTheData) {
  pcg32 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 30;
    std::vector<double> x;
    if (trial % 3 == 0) {  // success rates: values in [0, 1], mostly at the ends
      std::uniform_real_distribution<double> u(0, 1);
      for (int i = 0; i < n; ++i) x.push_back(u(rng) < 0.7 ? 1.0 : (u(rng) < 0.5 ? 0.0 : u(rng)));
    } else if (trial % 3 == 1) {  // steps: skewed, capped at 5000
      std::exponential_distribution<double> e(1.0 / 800);
      for (int i = 0; i < n; ++i) x.push_back(std::min(5000.0, std::round(e(rng))));
    } else {
      x = normal_sample(rng, n, 0, 1);
    }
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    for (const MeanInterval& m : {mean_interval(x), iqm_interval(x)}) {
      EXPECT_EQ(m.n, n);
      EXPECT_LE(m.low, m.mean) << trial;
      EXPECT_GE(m.high, m.mean) << trial;
      EXPECT_GE(m.low, *lo) << trial;
      EXPECT_LE(m.high, *hi) << trial;
    }
  }
  // the case Student's t got wrong: 0.633 [-0.541, 1.81] for a success rate
  const MeanInterval s = mean_interval({1, 1, 0});
  EXPECT_NEAR(s.mean, 2.0 / 3, 1e-15);
  EXPECT_GE(s.low, 0.0);
  EXPECT_LE(s.high, 1.0);
  EXPECT_LT(s.low, s.high);
}

TEST(Stats, AllEqualDataGivesAPoint) {
  for (double v : {0.0, 1.0, 0.1, 5000.0}) {
    const MeanInterval m = mean_interval(std::vector<double>(20, v));
    EXPECT_EQ(m.mean, v);
    EXPECT_EQ(m.low, v);
    EXPECT_EQ(m.high, v);
    const MeanInterval q = iqm_interval(std::vector<double>(20, v));
    EXPECT_EQ(q.low, v);
    EXPECT_EQ(q.high, v);
  }
  const MeanInterval one = mean_interval({0.25, std::nan("")});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.low, 0.25);
  EXPECT_EQ(one.high, 0.25);
  const MeanInterval none = mean_interval({std::nan("")});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.low) && std::isnan(none.high));
}

TEST(Stats, SameInputSameBitsOnAnyThread) {
  pcg32 rng(5);
  const auto x = normal_sample(rng, 20, 10, 3), y = normal_sample(rng, 20, 11, 3);
  const MeanInterval m = mean_interval(x), q = iqm_interval(x), p = improvement_interval(x, y);
  const auto profile = performance_profile(x, {5, 10, 15});
  // a call in between (other data, other sizes) does not change the next result
  mean_interval(normal_sample(rng, 7, 0, 1));
  EXPECT_TRUE(same_bits(mean_interval(x), m));
  // nor does the order of the runs
  std::vector<double> reversed(x.rbegin(), x.rend()), y_reversed(y.rbegin(), y.rend());
  EXPECT_TRUE(same_bits(mean_interval(reversed), m));
  EXPECT_TRUE(same_bits(iqm_interval(reversed), q));
  EXPECT_TRUE(same_bits(improvement_interval(reversed, y_reversed), p));
  MeanInterval on_thread[4];
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      on_thread[2 * t] = mean_interval(x);
      on_thread[2 * t + 1] = improvement_interval(x, y);
    });
  for (auto& t : threads) t.join();
  EXPECT_TRUE(same_bits(on_thread[0], m) && same_bits(on_thread[2], m));
  EXPECT_TRUE(same_bits(on_thread[1], p) && same_bits(on_thread[3], p));
  EXPECT_TRUE(same_bits(iqm_interval(x), q));
  const auto again = performance_profile(x, {5, 10, 15});
  for (size_t t = 0; t < profile.size(); ++t) EXPECT_TRUE(same_bits(again[t], profile[t]));
}

// Coverage of the 95% percentile bootstrap interval of the mean, n = 20 normal runs. To first order
// the bootstrap distribution of the mean is N(xbar, s_n^2 / n) with s_n^2 = sum (x - xbar)^2 / n, so
// the interval is xbar -+ 1.96 s_n / sqrt(n) and covers mu with probability
// P(|T_19| < 1.96 sqrt(19/20)) = P(|T_19| < 1.9103) = 0.9287: the method under-covers at n = 20.
// Over 2000 independent samples the observed coverage has binomial sd sqrt(0.9287 * 0.0713 / 2000)
// = 0.0058; the window is 4 sd either side, widened by 0.005 below for the O(1/n) terms and the
// 2000-resample noise of the quantiles (both lower coverage).
// Small run counts use a cached table of resamples, others (more than 64 runs, or once a thread
// holds 16 tables) draw each resample when it is needed, so memory does not grow with the run
// count. Both draw the generator in the same order: the same runs give the same bits either way.
TEST(Stats, DrawnResamplesEqualTheCachedTable) {
  pcg32 rng(9);
  const auto x = normal_sample(rng, 20, 10, 3), y = normal_sample(rng, 20, 11, 3);
  const MeanInterval m = mean_interval(x), q = iqm_interval(x), p = improvement_interval(x, y);
  const auto profile = performance_profile(x, {8, 10, 12});
  MeanInterval dm, dq, dp;
  std::vector<MeanInterval> dprofile;
  std::thread fresh([&] {
    pcg32 local(3);
    for (int n = 2; n < 18; ++n) mean_interval(normal_sample(local, n, 0, 1));  // 16 tables: the cache is full
    dm = mean_interval(x);
    dq = iqm_interval(x);
    dp = improvement_interval(x, y);
    dprofile = performance_profile(x, {8, 10, 12});
  });
  fresh.join();
  EXPECT_TRUE(same_bits(dm, m));
  EXPECT_TRUE(same_bits(dq, q));
  EXPECT_TRUE(same_bits(dp, p));
  ASSERT_EQ(dprofile.size(), profile.size());
  for (size_t t = 0; t < profile.size(); ++t) EXPECT_TRUE(same_bits(dprofile[t], profile[t]));
  // and a large run count is drawn resample by resample, still inside the data
  const auto big = normal_sample(rng, 500, 0, 1);
  const MeanInterval mb = mean_interval(big);
  EXPECT_LT(mb.low, mb.mean);
  EXPECT_GT(mb.high, mb.mean);
  EXPECT_NEAR(mb.high - mb.low, 2 * 1.96 / std::sqrt(500.0), 0.03);
  EXPECT_TRUE(same_bits(mean_interval(big), mb));
}

TEST(Stats, BootstrapCoverageAtTwentyRuns) {
  pcg32 rng(2021);
  const int trials = 2000;
  int covered = 0;
  for (int t = 0; t < trials; ++t) {
    const MeanInterval m = mean_interval(normal_sample(rng, 20, 3.0, 2.0));
    covered += m.low <= 3.0 && 3.0 <= m.high;
  }
  const double coverage = static_cast<double>(covered) / trials, expected = 0.9287, sd = 0.0058;
  RecordProperty("coverage", std::to_string(coverage));
  EXPECT_GE(coverage, expected - 4 * sd - 0.005) << coverage;
  EXPECT_LE(coverage, expected + 4 * sd) << coverage;
}

TEST(Stats, PerformanceProfileCountsRunsAboveEachThreshold) {
  const std::vector<double> steps = {100, 200, 300, 400, 3000};
  const auto above = performance_profile(steps, {0, 100, 250, 400, 5000});
  const double expected_above[] = {1.0, 0.8, 0.6, 0.2, 0.0};  // strictly above tau
  for (size_t t = 0; t < above.size(); ++t) {
    EXPECT_DOUBLE_EQ(above[t].mean, expected_above[t]) << t;
    EXPECT_LE(above[t].low, above[t].mean);
    EXPECT_GE(above[t].high, above[t].mean);
    EXPECT_GE(above[t].low, 0.0);
    EXPECT_LE(above[t].high, 1.0);
  }
  // a threshold below every run (or above every run) is 1 (0) on every resample
  EXPECT_EQ(above[0].low, 1.0);
  EXPECT_EQ(above[4].high, 0.0);
  const auto below = performance_profile(steps, {100, 250, 3001}, ProfileSide::kBelow);
  EXPECT_DOUBLE_EQ(below[0].mean, 0.0);
  EXPECT_DOUBLE_EQ(below[1].mean, 0.4);
  EXPECT_DOUBLE_EQ(below[2].mean, 1.0);
  // the profile is non-increasing in tau, and its mean equals mean_interval of the indicators
  pcg32 rng(9);
  const auto x = normal_sample(rng, 20, 0, 1);
  std::vector<double> taus;
  for (int i = -30; i <= 30; ++i) taus.push_back(i / 10.0);
  const auto profile = performance_profile(x, taus);
  for (size_t t = 1; t < profile.size(); ++t) EXPECT_LE(profile[t].mean, profile[t - 1].mean);
  std::vector<double> indicator;
  for (double v : x) indicator.push_back(v > 0.0 ? 1.0 : 0.0);
  const MeanInterval direct = mean_interval(indicator);
  EXPECT_DOUBLE_EQ(profile[30].mean, direct.mean);
  // the band at tau = 0 bootstraps that indicator mean (other index draws, same distribution)
  EXPECT_NEAR(profile[30].low, direct.low, 0.1);
  EXPECT_NEAR(profile[30].high, direct.high, 0.1);
}

// --- the intervals that decide verdicts -----------------------------------------------------------

// Pairs x = {10, 21, 35}, y = {10, 20, 30}: the differences d = {0, 1, 5}, mean 2, s = sqrt(7),
// se = s / sqrt(3) = 1.5275. A paired bootstrap resamples the three pairs together, so its
// distribution is that of the mean of 3 draws from d: 27 equally likely ordered resamples. By hand:
// - the percentile interval of the mean: P(mean* = 0) = P(mean* = 5) = 1/27 > 2.5%, so the 2.5% and
//   97.5% quantiles are 0 and 5 exactly;
// - the studentized interval: t* = (mean* - 2) / se*, se* the resample's own (the sample's se when
//   the resample repeats one pair). Its atoms and their mass: -5 (3/27: the resamples {0,0,1}),
//   -4, ..., 1.25, and (5 - 2) / se = 1.964 (1/27: {5,5,5}) at the top. The 2.5% quantile is -5,
//   the 97.5% quantile the top atom (its mass covers 96.3%..100%), so the interval is
//   [2 - 1.964 se, 2 + 5 se] = [-1, 2 + 5 se] = [-1, 9.638].
TEST(Stats, PairedBootstrapOfAHandComputedCase) {
  const std::vector<double> x = {10, 21, 35}, y = {10, 20, 30};
  EXPECT_EQ(paired_differences(x, y), (std::vector<double>{0, 1, 5}));
  const MeanInterval pct = percentile_bootstrap(3, [&](const std::vector<double>& w) {
    const std::vector<double> d = paired_differences(x, y);
    double sum = 0, weight = 0;
    for (size_t i = 0; i < d.size(); ++i) {
      sum += w[i] * d[i];
      weight += w[i];
    }
    return sum / weight;
  });
  EXPECT_DOUBLE_EQ(pct.mean, 2);
  EXPECT_DOUBLE_EQ(pct.low, 0);
  EXPECT_DOUBLE_EQ(pct.high, 5);
  const MeanInterval st = paired_difference_interval(x, y);
  const double se = std::sqrt(7.0) / std::sqrt(3.0);
  EXPECT_EQ(st.n, 3);
  EXPECT_DOUBLE_EQ(st.mean, 2);
  EXPECT_NEAR(st.low, -1, 1e-12);
  EXPECT_NEAR(st.high, 2 + 5 * se, 1e-12);
  // the unpaired view of the same runs: the two means' intervals taken apart are far wider
  const MeanInterval mx = mean_interval(x), my = mean_interval(y);
  EXPECT_GT((mx.high - my.low) - (mx.low - my.high), 2 * (pct.high - pct.low));
}

// Runs that share a seed move together: x = y + 1 + small noise with y spread over [0, 100]. The
// paired difference sees the 1; the spread of y, which the unpaired comparison carries, cancels.
TEST(Stats, PairedDifferencesCancelWhatTheRunsShare) {
  pcg32 rng(31);
  std::vector<double> y = normal_sample(rng, 20, 50, 30), noise = normal_sample(rng, 20, 0, 0.1), x;
  for (size_t i = 0; i < y.size(); ++i) x.push_back(y[i] + 1 + noise[i]);
  const MeanInterval d = paired_difference_interval(x, y);
  EXPECT_GT(d.low, 0.9);
  EXPECT_LT(d.high, 1.1);
  // a NaN in either run drops that pair only, keeping the others paired by index
  x[3] = std::nan("");
  y[7] = std::nan("");
  EXPECT_EQ(paired_differences(x, y).size(), 18u);
  EXPECT_EQ(paired_difference_interval(x, y).n, 18);
  // exact ties in every pair: the difference is 0 with no spread
  const MeanInterval tie = paired_difference_interval(y, y);
  EXPECT_EQ(tie.low, 0);
  EXPECT_EQ(tie.high, 0);
}

// x - y = {2, 0, 2, -3, 4}: 3 wins, 1 tie (half), 1 loss: k = 3.5 of n = 5, p = 0.7; the Wilson
// score interval (k + z^2/2) / (n + z^2) -+ z sqrt(k (n - k) / n + z^2 / 4) / (n + z^2) with
// z = 1.959964 is [0.29879, 0.92742] (computed by hand).
TEST(Stats, PairedProbabilityOfImprovementIsAWilsonIntervalOfTheWins) {
  const MeanInterval p = paired_improvement_interval({3, 2, 5, 1, 4}, {1, 2, 3, 4, 0});
  EXPECT_EQ(p.n, 5);
  EXPECT_DOUBLE_EQ(p.mean, 0.7);
  EXPECT_NEAR(p.low, 0.29879105, 1e-8);
  EXPECT_NEAR(p.high, 0.92741596, 1e-8);
  const MeanInterval all = paired_improvement_interval({2, 3, 4, 5, 6}, {1, 2, 3, 4, 5});
  EXPECT_EQ(all.mean, 1);
  EXPECT_EQ(all.high, 1);
  EXPECT_NEAR(all.low, 5 / (5 + 1.959964 * 1.959964), 1e-12);  // k = n: centre - half = n / (n + z^2)
  EXPECT_TRUE(std::isnan(paired_improvement_interval({}, {}).mean));
}

TEST(Stats, StudentizedIntervalOfTheMean) {
  pcg32 rng(12);
  // large n: close to mean -+ 1.96 s / sqrt(n)
  const auto big = normal_sample(rng, 400, 0, 1);
  const MeanInterval b = studentized_mean_interval(big);
  EXPECT_NEAR(b.high - b.low, 2 * 1.96 / 20, 0.02);
  EXPECT_LT(b.low, b.mean);
  EXPECT_GT(b.high, b.mean);
  // order does not matter, bit for bit
  auto x = normal_sample(rng, 7, 3, 1);
  const MeanInterval m = studentized_mean_interval(x);
  std::reverse(x.begin(), x.end());
  EXPECT_TRUE(same_bits(studentized_mean_interval(x), m));
  // wider than the percentile interval at 5 runs (the percentile one is too narrow there)
  const auto five = normal_sample(rng, 5, 0, 1);
  const MeanInterval s5 = studentized_mean_interval(five), p5 = mean_interval(five);
  EXPECT_GT(s5.high - s5.low, p5.high - p5.low);
  // clamped to the values the statistic can take
  const MeanInterval rate = studentized_mean_interval({1, 1, 0.2, 1, 0.9}, {0, 1});
  EXPECT_GE(rate.low, 0);
  EXPECT_LE(rate.high, 1);
  EXPECT_EQ(rate.high, 1);
  // 19 failures and one success: resamples without the success repeat one value; their variance
  // is rounding, and they are studentized by the sample's se (t = -1), so the interval is
  // [0, 0.05 + 0.05] by hand (the upper end from t*_2.5% = -1, P(no success drawn) = 0.95^20 = 36%)
  std::vector<double> one(20, 0.0);
  one[4] = 1;
  const MeanInterval rare = studentized_mean_interval(one, {0, 1});
  EXPECT_DOUBLE_EQ(rare.mean, 0.05);
  EXPECT_EQ(rare.low, 0);
  EXPECT_NEAR(rare.high, 0.1, 1e-12);
  // one value, or all equal: the point
  const MeanInterval same = studentized_mean_interval(std::vector<double>(5, 0.25));
  EXPECT_EQ(same.low, 0.25);
  EXPECT_EQ(same.high, 0.25);
  EXPECT_EQ(studentized_mean_interval({3.0}).low, 3.0);
  EXPECT_EQ(studentized_mean_interval({std::nan("")}).n, 0);
}

// The studentized interval keeps its 95% at 5 runs, where the percentile one covers about 84%
// (docs/statistics.md; docs/generated/coverage.md has every distribution and size). 2000 samples
// of 5 normal runs: the studentized coverage is measured 0.95 (sd 0.005); the bound 0.93 sits 4 sd
// below; the percentile interval's is about 0.84, far below it.
TEST(Stats, StudentizedCoverageAtFiveRuns) {
  pcg32 rng(2022);
  int studentized = 0, percentile = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    const auto x = normal_sample(rng, 5, 1.0, 2.0);
    const MeanInterval s = studentized_mean_interval(x), p = mean_interval(x);
    studentized += s.low <= 1.0 && 1.0 <= s.high;
    percentile += p.low <= 1.0 && 1.0 <= p.high;
  }
  EXPECT_GE(studentized, 0.93 * trials);
  EXPECT_LE(studentized, 0.97 * trials);
  EXPECT_LE(percentile, 0.88 * trials);
}

}  // namespace
}  // namespace cipg
