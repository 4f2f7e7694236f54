#include "paper/counts.h"

#include <algorithm>
#include <atomic>
#include <map>

#include "core/rng.h"
#include "core/thread_pool.h"
#include "experiments/runner.h"
#include "paper/readings.h"

namespace cipg::report {

void VerdictCounts::add(Verdict v) {
  switch (v) {
    case Verdict::reproduced:
      ++reproduced;
      break;
    case Verdict::inconclusive:
      ++inconclusive;
      break;
    case Verdict::not_reproduced:
      ++not_reproduced;
      break;
    case Verdict::not_comparable:
      ++not_comparable;
      break;
  }
}

ReadingCounts count_readings(const std::vector<EvaluatedClaim>& claims) {
  const size_t nr = paper_readings().size();
  ReadingCounts c{std::vector<VerdictCounts>(nr), std::vector<VerdictCounts>(nr), {}};
  for (const auto& e : claims) {
    if (e.claim->kind != ClaimKind::learning_curve) continue;
    bool everywhere = true;
    for (const auto& o : e.outcomes) everywhere = everywhere && o.has_value();
    for (size_t r = 0; r < nr && r < e.outcomes.size(); ++r) {
      if (!e.outcomes[r]) continue;
      c.all[r].add(e.outcomes[r]->verdict);
      if (everywhere) c.common[r].add(e.outcomes[r]->verdict);
    }
  }
  int best = -1;
  for (size_t r = 0; r < nr; ++r) best = std::max(best, c.common[r].reproduced);
  for (size_t r = 0; r < nr; ++r)
    if (c.common[r].reproduced == best) c.most.push_back(r);
  return c;
}

CountUncertainty resample_counts(const ReportContext& ctx, const std::vector<Claim>& table,
                                 const std::vector<EvaluatedClaim>& observed, int resamples, std::uint64_t seed,
                                 int threads) {
  const size_t nr = paper_readings().size();
  std::vector<std::string> variants;
  for (const Reading& r : paper_readings()) variants.push_back(reading_variant(r));
  std::vector<Claim> curves;  // the learning-curve claims, re-judged on every resample
  for (const Claim& c : table)
    if (c.kind == ClaimKind::learning_curve) curves.push_back(c);
  // run counts of the main experiments (the readings' jobs)
  std::vector<size_t> sizes;
  for (const ReportJob& j : *ctx.jobs) {
    bool main = false;
    for (const std::string& v : variants) main = main || j.variant == v;
    if (main && std::find(sizes.begin(), sizes.end(), j.runs.size()) == sizes.end()) sizes.push_back(j.runs.size());
  }
  CountUncertainty u;
  u.resamples = resamples;
  u.reproduced.assign(nr, std::vector<int>(static_cast<size_t>(resamples), 0));
  // [claim][reading][resample] verdicts
  std::vector<std::vector<std::vector<Verdict>>> verdicts(
      curves.size(), std::vector<std::vector<Verdict>>(nr, std::vector<Verdict>(static_cast<size_t>(resamples))));
  std::atomic<int> next{0};
  run_workers(std::min(resolve_threads(threads), std::max(1, resamples)), [&] {
    ReportContext local = ctx;
    std::map<size_t, std::vector<int>> order;
    local.resample = &order;
    for (int b = next++; b < resamples; b = next++) {
      Rng rng(derive_seed(seed, 0xC0D7, static_cast<uint64_t>(b)));
      order.clear();
      for (size_t n : sizes) {
        std::vector<int>& idx = order[n];
        for (size_t i = 0; i < n; ++i) idx.push_back(rng.uniform_int(static_cast<int>(n)));
      }
      const std::vector<EvaluatedClaim> judged = evaluate_claims(curves, local, variants);
      for (const EvaluatedClaim& e : judged) {
        const size_t c = static_cast<size_t>(e.claim - curves.data());
        for (size_t r = 0; r < nr; ++r)
          if (e.outcomes[r]) verdicts[c][r][static_cast<size_t>(b)] = e.outcomes[r]->verdict;
      }
      const ReadingCounts counts = count_readings(judged);
      for (size_t r = 0; r < nr; ++r) u.reproduced[r][static_cast<size_t>(b)] = counts.common[r].reproduced;
    }
  });
  for (const EvaluatedClaim& e : observed) {
    if (e.claim->kind != ClaimKind::learning_curve) continue;
    size_t c = 0;
    while (c < curves.size() && curves[c].id != e.claim->id) ++c;
    if (c == curves.size()) continue;
    for (size_t r = 0; r < nr && r < e.outcomes.size(); ++r) {
      // a claim runs under a reading on every resample exactly when it ran on the runs themselves
      if (!e.outcomes[r] || resamples == 0) continue;
      CountUncertainty::Flip f{e.claim, r, e.outcomes[r]->verdict, {0, 0, 0, 0}};
      for (Verdict v : verdicts[c][r]) f.fraction[static_cast<int>(v)] += 1.0 / resamples;
      if (f.fraction[static_cast<int>(f.observed)] < 0.9) u.flips.push_back(f);
    }
  }
  return u;
}

}  // namespace cipg::report
