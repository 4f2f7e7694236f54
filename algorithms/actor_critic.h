#pragma once
// The four actor-critic methods of the paper (docs/algorithms.md), driving any environment through
// the one interface. Samples are the paper's i.i.d. ones by default (draw s from the training
// distribution, set it, take a ~ pi(.|s), step once, read r and s'), or with sampling = trajectory
// consecutive steps of episodes from the start distribution (s <- s').
//
//   CIPG-RRC / CIPG-FRRC (Alg. 1): per iteration reset the critic, freeze the behaviour policy u_b,
//     draw m samples with a ~ pi_{u_b}; update the critic, then the actor on each; u_b <- u at the end.
//   RLSTD-PG: RLSTD critic never reset, actions from the live policy u.
//   c-PG: TD(0) critic, actions from the live policy u.
// Actor (all four): delta = r + g theta^T phi' - theta^T phi with the critic just updated on the
// sample, u += beta_t delta psi(s, a), beta_t = beta0 beta_c / (beta_c + t), t a global sample count
// (or, with beta_clock = iteration, the number of completed iterations; with beta_clock = restart,
// the samples since the iteration began).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "algorithms/algorithm.h"

namespace cipg {

/// The paper's four methods, which share one learner and differ in critic and sampling policy.
enum class ActorCriticVariant { kCipgRrc, kCipgFrrc, kRlstdPg, kCpg };

/// The registry entries of the four, in the paper's order of presentation: c-pg, rlstd-pg,
/// cipg-rrc, cipg-frrc (xi defaults: 1 for RLSTD-PG, 1e-4 for the others [paper on the chain, OPEN elsewhere]).
std::vector<AlgorithmEntry> actor_critic_entries();

/// One of the paper's actor-critic learners (see the file comment).
class ActorCritic final : public Algorithm {
 public:
  /// A learner of `variant` for `shape`; the run engine seeds the environment and the training RNG.
  ActorCritic(ActorCriticVariant variant, const AlgorithmParams& params, const AlgorithmShape& shape);

  bool train_iteration(Environment& env, const FeatureMap& features, Rng& rng) override;
  const GibbsPolicy& policy() const override { return policy_; }
  const Critic* critic() const override { return critic_.get(); }
  long long total_samples() const override { return t_; }

  /// Iterations completed.
  int iterations() const { return iterations_; }

 private:
  ActorCriticVariant variant_;
  AlgorithmParams params_;
  std::unique_ptr<Critic> critic_;
  GibbsPolicy policy_;
  GibbsPolicy behaviour_;  // u_b, frozen per iteration (CIPG only)
  long long t_ = 0;
  int iterations_ = 0;
  // per-sample work buffers
  Eigen::VectorXd phi_, phi_next_, probs_, behaviour_probs_;
  std::vector<double> state_, obs_;
};

}  // namespace cipg
