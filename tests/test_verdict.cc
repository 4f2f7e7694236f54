// The three-way verdict rule of REPORT.md (paper/verdict.h): an interval inside, straddling and
// outside a claim's region, open and closed ends, claims of several parts, and the claim table's
// regions as REPORT.md prints them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "paper/claims.h"
#include "paper/counts.h"
#include "paper/readings.h"
#include "paper/verdict.h"

namespace cipg::report {
namespace {

MeanInterval interval(double low, double mean, double high, int n = 20) { return {n, mean, low, high}; }

TEST(Verdict, AnIntervalInsideTheRegionIsReproducedOutsideNotAndAcrossItsEdgeInconclusive) {
  const Region about = Region::about(0.2, 1.5);  // [0.1333, 0.3]
  EXPECT_EQ(judge(interval(0.15, 0.2, 0.25), about), Verdict::reproduced);
  EXPECT_EQ(judge(interval(0.25, 0.28, 0.35), about), Verdict::inconclusive);  // straddles 0.3
  EXPECT_EQ(judge(interval(0.10, 0.14, 0.16), about), Verdict::inconclusive);  // straddles 0.133
  EXPECT_EQ(judge(interval(0.05, 0.1, 0.5), about), Verdict::inconclusive);    // covers the whole region
  EXPECT_EQ(judge(interval(0.31, 0.4, 0.6), about), Verdict::not_reproduced);
  EXPECT_EQ(judge(interval(0.01, 0.05, 0.13), about), Verdict::not_reproduced);
  // the point estimate alone decides nothing: the same mean 0.2 inside, straddling
  EXPECT_EQ(judge(interval(0.19, 0.2, 0.21), about), Verdict::reproduced);
  EXPECT_EQ(judge(interval(0.05, 0.2, 0.35), about), Verdict::inconclusive);
}

TEST(Verdict, OpenAndClosedEndsDecideAtTheBoundary) {
  const Region positive = Region::above(0);  // (0, inf)
  EXPECT_EQ(judge(interval(0, 0.5, 1), positive), Verdict::inconclusive);  // 0 is not in (0, inf)
  EXPECT_EQ(judge(interval(1e-12, 0.5, 1), positive), Verdict::reproduced);
  EXPECT_EQ(judge(interval(0, 0, 0), positive), Verdict::not_reproduced);  // every run tied: no value above 0
  EXPECT_EQ(judge(interval(-2, -1, 0), positive), Verdict::not_reproduced);
  EXPECT_EQ(judge(interval(-1, 0, 1e-9), positive), Verdict::inconclusive);
  const Region under = Region::below(800);  // (-inf, 800)
  EXPECT_EQ(judge(interval(700, 750, 799.9), under), Verdict::reproduced);
  EXPECT_EQ(judge(interval(700, 750, 800), under), Verdict::inconclusive);
  EXPECT_EQ(judge(interval(800, 850, 900), under), Verdict::not_reproduced);
  const Region all_succeed = Region::between(0.99, 1);  // [0.99, 1]
  EXPECT_EQ(judge(interval(1, 1, 1), all_succeed), Verdict::reproduced);
  EXPECT_EQ(judge(interval(0.99, 0.995, 1), all_succeed), Verdict::reproduced);
  EXPECT_EQ(judge(interval(0.98, 0.995, 1), all_succeed), Verdict::inconclusive);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(judge(interval(-inf, 0.5, inf), all_succeed), Verdict::inconclusive);
}

TEST(Verdict, NoRunsIsNotComparable) {
  EXPECT_EQ(judge(MeanInterval{}, Region::above(0)), Verdict::not_comparable);
  const double nan = std::nan("");
  EXPECT_EQ(judge(interval(nan, nan, nan), Region::above(0)), Verdict::not_comparable);
}

TEST(Verdict, ClaimsOfSeveralPartsCombineInThreeValuedLogic) {
  using V = Verdict;
  const V r = V::reproduced, i = V::inconclusive, n = V::not_reproduced, c = V::not_comparable;
  EXPECT_EQ(all_of(std::vector<V>{r, r, r}), r);
  EXPECT_EQ(all_of(std::vector<V>{r, i, r}), i);
  EXPECT_EQ(all_of(std::vector<V>{r, i, n}), n);
  EXPECT_EQ(all_of(std::vector<V>{r, c}), c);
  EXPECT_EQ(all_of(std::vector<V>{}), c);
  // at least 18 of 20 (Fig. 4's "90% of the states")
  std::vector<V> states(20, r);
  EXPECT_EQ(at_least(states, 18), r);
  states[0] = states[1] = n;
  EXPECT_EQ(at_least(states, 18), r);
  states[2] = i;
  EXPECT_EQ(at_least(states, 18), i);  // 17 inside, one may still be
  states[2] = n;
  EXPECT_EQ(at_least(states, 18), n);  // 3 outside: at most 17 can be inside
  EXPECT_EQ(at_least(std::vector<V>{}, 1), c);
}

TEST(Verdict, RegionsPrintAsTheyDecide) {
  EXPECT_EQ(Region::about(0.2, 1.5).text(), "[0.1333, 0.3]");
  EXPECT_EQ(Region::above(0).text(), "> 0");
  EXPECT_EQ(Region::below(800).text(), "< 800");
  EXPECT_EQ(Region::between(0.99, 1).text(), "[0.99, 1]");
  EXPECT_EQ(Region{}.text(), "any value");
  EXPECT_TRUE(Region::about(2800, 1.5).contains(1866.7));
  EXPECT_FALSE(Region::about(2800, 1.5).contains(1866.6));
  EXPECT_FALSE(Region::above(0).contains(std::nan("")));
}

// Every learning-curve claim and check names the regions it decides with, REPORT.md's region column
// prints exactly those, and the stable ids are unique.
TEST(Verdict, TheClaimTablePrintsTheRegionsItDecidesWith) {
  const std::vector<Claim> table = paper_claims();
  std::vector<std::string> ids;
  int curves = 0, checks = 0, diagnostics = 0;
  for (const Claim& c : table) {
    ASSERT_FALSE(c.regions.empty()) << c.id;
    const std::string text = regions_text(c);
    for (const ClaimRegion& r : c.regions) EXPECT_NE(text.find(r.region.text()), std::string::npos) << c.id;
    EXPECT_EQ(std::count(ids.begin(), ids.end(), c.id), 0) << c.id;
    ids.push_back(c.id);
    curves += c.kind == ClaimKind::learning_curve && c.backend == "analytic";
    checks += c.kind == ClaimKind::check && (c.backend == "analytic" || c.backend.empty());
    diagnostics += c.kind == ClaimKind::diagnostic;
  }
  EXPECT_EQ(curves, 12);      // Figs. 3-4 (5), 6-7 (4), 9-10 (3) on the analytic models
  EXPECT_EQ(checks, 6);       // Fig. 2 (3) and Table I (3)
  EXPECT_EQ(diagnostics, 1);  // the literal FRRC weight
}

// The counts per reading: learning-curve claims only, "not comparable" in no denominator, claims
// not run under every reading only in that reading's "all" count, a tie reported as a tie.
TEST(Verdict, CountsLeaveChecksAndNotComparableOutAndStateTies) {
  const size_t nr = paper_readings().size();
  ASSERT_GE(nr, 2u);
  auto claim = [](const char* id, ClaimKind kind) {
    return Claim(id, "Fig. x", id, "", kind, {{"s", Region::above(0)}}, "", nullptr);
  };
  const Claim a = claim("a", ClaimKind::learning_curve), b = claim("b", ClaimKind::learning_curve),
              c = claim("c", ClaimKind::learning_curve), d = claim("d", ClaimKind::check),
              e = claim("e", ClaimKind::learning_curve);
  auto outcome = [](Verdict v) {
    ClaimOutcome o;
    o.verdict = v;
    return std::optional<ClaimOutcome>(o);
  };
  // a: reproduced under reading 0, not under the others; b: reproduced under reading 1 only;
  // c: not comparable everywhere; d: a check, reproduced everywhere; e: run under reading 0 only
  std::vector<EvaluatedClaim> claims = {{&a, {}}, {&b, {}}, {&c, {}}, {&d, {}}, {&e, {}}};
  for (size_t r = 0; r < nr; ++r) {
    claims[0].outcomes.push_back(outcome(r == 0 ? Verdict::reproduced : Verdict::not_reproduced));
    claims[1].outcomes.push_back(outcome(r == 1 ? Verdict::reproduced : Verdict::inconclusive));
    claims[2].outcomes.push_back(outcome(Verdict::not_comparable));
    claims[3].outcomes.push_back(outcome(Verdict::reproduced));
    claims[4].outcomes.push_back(r == 0 ? outcome(Verdict::reproduced) : std::nullopt);
  }
  const ReadingCounts counts = count_readings(claims);
  ASSERT_EQ(counts.common.size(), nr);
  // reading 0: a reproduced, b inconclusive, c not comparable (left out of the denominator)
  EXPECT_EQ(counts.common[0].reproduced, 1);
  EXPECT_EQ(counts.common[0].inconclusive, 1);
  EXPECT_EQ(counts.common[0].not_reproduced, 0);
  EXPECT_EQ(counts.common[0].not_comparable, 1);
  EXPECT_EQ(counts.common[0].comparable(), 2);
  // e counts only in reading 0's count over every claim it ran
  EXPECT_EQ(counts.all[0].reproduced, 2);
  EXPECT_EQ(counts.all[0].comparable(), 3);
  EXPECT_EQ(counts.all[1].comparable(), 2);
  EXPECT_EQ(counts.common[1].reproduced, 1);
  EXPECT_EQ(counts.common[1].not_reproduced, 1);
  // readings 0 and 1 tie with one reproduced claim each; the check d is not counted anywhere
  EXPECT_EQ(counts.most, (std::vector<size_t>{0, 1}));
  for (size_t r = 2; r < nr; ++r) EXPECT_EQ(counts.common[r].reproduced, 0);
}

}  // namespace
}  // namespace cipg::report
