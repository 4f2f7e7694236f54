// Critics against the batch solutions of their linear systems (docs/algorithms.md).
//
// Tolerance rule. A recursive inverse carries the rounding of every earlier step, so its error is
// bounded by the worst conditioning it went through, not by the final one: with P0 = I / xi and
// xi = 1e-4 the first few G_j have condition numbers near 1e8 even though G_5000's is 1.2.
// The relative error ||x_recursive - x_batch|| / ||x_batch|| was measured on every stream and
// checkpoint below as a multiple of eps * max_{j<=k} cond(G_j): the largest multiple seen was 14
// (all critics, n = 5..20, xi = 1e-4..1, k = 1..5000). The bound is kOracleFactor = 200 times it.
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/critic.h"
#include "tests/critic_oracles.h"

namespace cipg {
namespace {

using testing::FeatureSample;
using testing::gc_system;
using testing::random_stream;
using testing::rlstd_batch;
using testing::solve;

double rel_error(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) { return (x - ref).norm() / ref.norm(); }

constexpr double kEps = 2.220446049250313e-16;
constexpr double kOracleFactor = 200;

double condition(const Eigen::MatrixXd& m) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  return svd.singularValues()(0) / svd.singularValues()(svd.singularValues().size() - 1);
}

// Tracks max_{j <= k} cond(G_j) for a system builder G(j); the maximum is reached in the first
// few samples (while G is dominated by the tiny ridge), so j = 1..4n plus the checkpoints suffices.
template <class Builder>
class ConditionHistory {
 public:
  ConditionHistory(Builder build, int n) : build_(build), n_(n) {}
  double up_to(int k) {
    for (int j = next_; j <= k; ++j)
      if (j <= 4 * n_ || j == k) worst_ = std::max(worst_, condition(build_(j)));
    next_ = k + 1;
    return worst_;
  }

 private:
  Builder build_;
  int n_;
  int next_ = 1;
  double worst_ = 1;
};

template <class Builder>
ConditionHistory<Builder> history(Builder b, int n) {
  return ConditionHistory<Builder>(b, n);
}

void feed(Critic& c, const std::vector<FeatureSample>& s, int from, int to) {
  for (int i = from; i < to; ++i) ASSERT_TRUE(c.update(s[i].phi, s[i].reward, s[i].discount, s[i].phi_next)) << i;
}

struct OracleCase {
  int n;
  double xi;
};

class CriticOracle : public ::testing::TestWithParam<OracleCase> {};

const std::vector<int> kCheckpoints = {1, 10, 100, 1000, 5000};

// RLSTD: A = xi I + sum phi d^T.
TEST_P(CriticOracle, RlstdEqualsItsBatchSolution) {
  const auto [n, xi] = GetParam();
  const auto s = random_stream(n, kCheckpoints.back(), 0.9, 100 + n);
  CriticParams p;
  p.xi = xi;
  RlstdCritic c(n, p);
  auto hist = history(
      [&](int j) {
        Eigen::MatrixXd a = xi * Eigen::MatrixXd::Identity(n, n);
        for (int i = 0; i < j; ++i) a += s[i].phi * (s[i].phi - s[i].discount * s[i].phi_next).transpose();
        return a;
      },
      n);
  int done = 0;
  for (int k : kCheckpoints) {
    feed(c, s, done, k);
    done = k;
    EXPECT_LT(rel_error(c.theta(), rlstd_batch(s, k, xi)), kOracleFactor * kEps * hist.up_to(k)) << "k = " << k;
  }
}

// RC: G_k = xi I + sum samples.
TEST_P(CriticOracle, RcEqualsItsBatchSolution) {
  const auto [n, xi] = GetParam();
  const auto s = random_stream(n, kCheckpoints.back(), 0.9, 200 + n);
  CriticParams p;
  p.xi = xi;
  auto c = make_critic(CriticKind::kRc, n, p);
  auto build = [&](int k) { return gc_system(s, k, xi * Eigen::MatrixXd::Identity(2 * n, 2 * n)); };
  auto hist = history([&](int j) { return build(j).g; }, n);
  int done = 0;
  for (int k : kCheckpoints) {
    feed(*c, s, done, k);
    done = k;
    EXPECT_LT(rel_error(c->weights(), solve(build(k))), kOracleFactor * kEps * hist.up_to(k)) << "k = " << k;
  }
}

// RRC: G_k = xi (k + 1) I + sum samples.
TEST_P(CriticOracle, RrcEqualsItsBatchSolution) {
  const auto [n, xi] = GetParam();
  const auto s = random_stream(n, kCheckpoints.back(), 0.9, 300 + n);
  CriticParams p;
  p.xi = xi;
  auto c = make_critic(CriticKind::kRrc, n, p);
  auto build = [&](int k) { return gc_system(s, k, xi * (k + 1) * Eigen::MatrixXd::Identity(2 * n, 2 * n)); };
  auto hist = history([&](int j) { return build(j).g; }, n);
  int done = 0;
  for (int k : kCheckpoints) {
    feed(*c, s, done, k);
    done = k;
    EXPECT_LT(rel_error(c->weights(), solve(build(k))), kOracleFactor * kEps * hist.up_to(k)) << "k = " << k;
  }
}

// FRRC: G_k = xi I + sum samples + w sum_i e_{p_i} e_{p_i}^T, p_i = i mod 2n, w = xi or 2n xi.
TEST_P(CriticOracle, FrrcEqualsItsBatchSolutionForBothWeights) {
  const auto [n, xi] = GetParam();
  for (auto weight : {CriticParams::FrrcWeight::kLiteral, CriticParams::FrrcWeight::kTwoN}) {
    const auto s = random_stream(n, kCheckpoints.back(), 0.9, 400 + n);
    CriticParams p;
    p.xi = xi;
    p.frrc_weight = weight;
    GradientCorrectionCritic c(n, GradientCorrectionCritic::Regularization::kCyclicCoordinate, p);
    const double w = weight == CriticParams::FrrcWeight::kTwoN ? 2.0 * n * xi : xi;
    EXPECT_EQ(c.regularization_weight(), w);
    auto build = [&](int k) {
      Eigen::MatrixXd reg = xi * Eigen::MatrixXd::Identity(2 * n, 2 * n);
      for (int i = 0; i < k; ++i) reg(i % (2 * n), i % (2 * n)) += w;
      return gc_system(s, k, reg);
    };
    auto hist = history([&](int j) { return build(j).g; }, n);
    int done = 0;
    for (int k : kCheckpoints) {
      feed(c, s, done, k);
      done = k;
      EXPECT_LT(rel_error(c.weights(), solve(build(k))), kOracleFactor * kEps * hist.up_to(k)) << "k = " << k;
      EXPECT_EQ(c.next_coordinate(), k % (2 * n));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Streams, CriticOracle,
                         ::testing::Values(OracleCase{5, 1.0}, OracleCase{12, 0.2}, OracleCase{12, 1e-4},
                                           OracleCase{20, 1e-2}),
                         [](const ::testing::TestParamInfo<OracleCase>& param_info) {
                           return "n" + std::to_string(param_info.param.n) + "_xi" +
                                  std::to_string(static_cast<int>(-std::log10(param_info.param.xi)));
                         });

// Unregularised limit: as xi -> 0, RC's theta tends to the LSTD solution (sum phi d^T)^{-1} sum r phi
// and its w to 0 (the TDC fixed point), linearly in xi. Measured at n = 8, k = 2000: relative theta
// error 1.57e-7, 1.57e-8, 1.57e-9, 1.62e-10 for xi = 1e-4 .. 1e-7 (||w|| / ||theta|| alike); below
// xi = 1e-8 rounding from P0 = I / xi takes over (8.6e-10). Checked: the error shrinks 10x per
// decade of xi, and at xi = 1e-7 it is below 2e-9 (10x the measured value).
TEST(RcCritic, UnregularisedLimitIsLstdWithZeroGradientCorrection) {
  const int n = 8, k = 2000;
  const auto s = random_stream(n, k, 0.9, 7);
  const Eigen::VectorXd lstd = rlstd_batch(s, k, 0.0);
  std::vector<double> theta_err, w_size;
  for (double xi : {1e-4, 1e-5, 1e-6, 1e-7}) {
    CriticParams p;
    p.xi = xi;
    auto c = make_critic(CriticKind::kRc, n, p);
    feed(*c, s, 0, k);
    theta_err.push_back(rel_error(c->theta(), lstd));
    w_size.push_back(c->weights().tail(n).norm() / lstd.norm());
  }
  for (size_t i = 1; i < theta_err.size(); ++i) {
    EXPECT_NEAR(theta_err[i] / theta_err[i - 1], 0.1, 0.02) << i;
    EXPECT_NEAR(w_size[i] / w_size[i - 1], 0.1, 0.02) << i;
  }
  EXPECT_LT(theta_err.back(), 2e-9);
  EXPECT_LT(w_size.back(), 2e-9);
}

// With xi_RC = xi_RRC (k + 1) the two batch systems are the same matrix, so the recursions must agree
// to rounding: measured 4.1e-14 relative at k = 2000 (xi_RRC = 1e-4, xi_RC = 0.2001); bound 1e-12.
// This is why the paper's Fig. 2 curves of RC (xi 0.2) and RRC (xi 1e-4) cross near k = 2000.
TEST(RrcCritic, MatchesRcWhereTheirTotalRidgesAreEqual) {
  const int n = 12, k = 2000;
  const auto s = random_stream(n, k, 0.9, 8);
  CriticParams rc_p, rrc_p;
  rc_p.xi = 1e-4 * (k + 1);
  rrc_p.xi = 1e-4;
  auto rc = make_critic(CriticKind::kRc, n, rc_p);
  auto rrc = make_critic(CriticKind::kRrc, n, rrc_p);
  feed(*rc, s, 0, k);
  feed(*rrc, s, 0, k);
  EXPECT_LT(rel_error(rrc->weights(), rc->weights()), 1e-12);
}

TEST(Critics, ResetRestoresTheInitialState) {
  const int n = 6;
  const auto s = random_stream(n, 50, 0.9, 9);
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0}) {
    auto c = make_critic(kind, n, {});
    feed(*c, s, 0, 50);
    EXPECT_GT(c->theta().norm(), 0) << c->name();
    c->reset();
    EXPECT_EQ(c->theta().norm(), 0) << c->name();
    EXPECT_EQ(c->samples(), 0);
    feed(*c, s, 0, 50);
    auto fresh = make_critic(kind, n, {});
    feed(*fresh, s, 0, 50);
    EXPECT_EQ(c->weights(), fresh->weights()) << c->name();  // bit-identical after reset
  }
}

// A stream constructed so that 1 + v^T P u = 0 exactly at the first sample: with P0 = I / xi,
// phi = e_1 and phi'_1 = (1 + xi) / g, d^T P phi = (1 - g phi'_1) / xi = -1.
TEST(Critics, ZeroDenominatorIsReportedNotDividedBy) {
  const int n = 3;
  const double xi = 1.0, g = 0.5;
  Eigen::VectorXd phi = Eigen::VectorXd::Unit(n, 0), phi_next = Eigen::VectorXd::Zero(n);
  phi_next(0) = (1 + xi) / g;
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc}) {
    CriticParams p;
    p.xi = xi;
    auto c = make_critic(kind, n, p);
    const auto ok = random_stream(n, 3, 0.9, 10);
    c->reset();
    EXPECT_FALSE(c->update(phi, 1.0, g, phi_next)) << c->name();
    const NumericalFault& f = c->fault();
    EXPECT_EQ(f.kind, NumericalFault::Kind::kSmallDenominator) << c->name();
    EXPECT_EQ(f.sample, 0);
    EXPECT_LT(std::fabs(f.value), 1e-12);
    EXPECT_NE(f.describe().find("near-zero Sherman-Morrison denominator"), std::string::npos);
    EXPECT_NE(f.describe().find("at sample 0"), std::string::npos);
    EXPECT_TRUE(c->theta().allFinite());
    // a faulted critic refuses further updates until reset
    EXPECT_FALSE(c->update(ok[0].phi, ok[0].reward, ok[0].discount, ok[0].phi_next));
    c->reset();
    EXPECT_TRUE(c->update(ok[0].phi, ok[0].reward, ok[0].discount, ok[0].phi_next));
  }
}

TEST(Critics, NonFiniteInputIsReported) {
  const int n = 4;
  Eigen::VectorXd phi = Eigen::VectorXd::Ones(n), next = Eigen::VectorXd::Ones(n);
  next(2) = std::nan("");
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0}) {
    auto c = make_critic(kind, n, {});
    EXPECT_FALSE(c->update(phi, 0.0, 0.9, next)) << c->name();
    EXPECT_EQ(c->fault().kind, NumericalFault::Kind::kNonFinite) << c->name();
  }
}

// The fault names the 0-based index of the sample that failed: two good samples, then a NaN
// reward, is sample 2, and the failed sample is not counted.
TEST(Critics, NonFiniteFaultNamesTheFailingSamplesIndex) {
  const int n = 3;
  const auto ok = random_stream(n, 2, 0.9, 11);
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0}) {
    auto c = make_critic(kind, n, {});
    for (const auto& s : ok) ASSERT_TRUE(c->update(s.phi, s.reward, s.discount, s.phi_next)) << c->name();
    EXPECT_FALSE(c->update(ok[0].phi, std::nan(""), ok[0].discount, ok[0].phi_next)) << c->name();
    EXPECT_EQ(c->fault().kind, NumericalFault::Kind::kNonFinite) << c->name();
    EXPECT_EQ(c->fault().sample, 2) << c->name();
    EXPECT_EQ(c->samples(), 2) << c->name();
    EXPECT_NE(c->fault().describe().find("at sample 2"), std::string::npos) << c->fault().describe();
  }
}

TEST(Td0Critic, StepSizeFollowsTheSchedule) {
  CriticParams p;
  Td0Critic c(2, p);
  EXPECT_DOUBLE_EQ(c.next_step_size(), 0.1);
  Eigen::VectorXd phi = Eigen::VectorXd::Ones(2);
  for (int i = 0; i < 1000; ++i) c.update(phi, 0.0, 0.0, phi);
  EXPECT_DOUBLE_EQ(c.next_step_size(), 0.1 * 1000 / (1000 + std::pow(1000.0, 2.0 / 3.0)));
}

TEST(Critics, NamesParseBack) {
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0})
    EXPECT_EQ(parse_critic_kind(critic_kind_name(kind)), kind);
  EXPECT_THROW(parse_critic_kind("lstd"), std::exception);
}

}  // namespace
}  // namespace cipg
