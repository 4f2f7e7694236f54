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
#include "algorithms/gibbs_kind.h"

namespace cipg {

/// The paper's four methods, which share one learner and differ in critic and sampling policy.
enum class ActorCriticVariant { kCipgRrc, kCipgFrrc, kRlstdPg, kCpg };

/// The actor-critic's own parameters (beside the protocol's m and gamma); the task protocol
/// supplies beta_c and critic_xi (tasks/task.h).
struct ActorCriticParams {
  enum class PsiPolicy { kCurrent, kBehaviour };
  enum class BetaClock { kSample, kIteration, kRestart };
  enum class Sampling { kIid, kTrajectory };
  double beta0 = 0.1;                ///< actor step-size scale [paper]
  double beta_c = 100;               ///< actor step-size constant (task protocol)
  PsiPolicy psi_policy = PsiPolicy::kCurrent;  ///< OPEN (psi policy): psi at u (Alg. 1) or at u_b
  /// What t counts in beta_t: samples (the default, never reset), completed iterations (the step
  /// size is then constant within an iteration) or samples since the iteration began (restarted
  /// with the critic at every iteration). Eq. 30 is garbled; OPEN (docs/reading.md).
  BetaClock beta_clock = BetaClock::kSample;
  /// Where the samples' states come from: i.i.d. draws from the environment's training
  /// distribution (the paper's, default: sample_state, set_state, one step), or consecutive steps
  /// of episodes from the start distribution (reset, then s <- s' after each step; a new episode
  /// after termination, truncation at the environment's step limit, trajectory_length steps, and
  /// at the start of every iteration).
  Sampling sampling = Sampling::kIid;
  /// With sampling = trajectory: steps after which a trajectory is cut and a new episode starts
  /// (0: only termination or the environment's own step limit end it). Ignored for i.i.d. samples.
  int trajectory_length = 0;
  CriticParams critic;               ///< xi and the critics' options (xi from the task protocol)

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// The registry entries of the four, in the paper's order of presentation: c-pg, rlstd-pg,
/// cipg-rrc, cipg-frrc (critic_xi defaults: 1 for RLSTD-PG, 1e-4 for the others [paper on the
/// chain, OPEN elsewhere]; a task's protocol overrides them).
std::vector<AlgorithmEntry> actor_critic_entries();

/// One of the paper's actor-critic learners (see the file comment).
class ActorCritic final : public Algorithm {
 public:
  /// A learner of `variant` for `shape` over `features` (the task's, shape.num_features of them);
  /// the run engine seeds the environment and the training RNG.
  ActorCritic(ActorCriticVariant variant, const ProtocolParams& protocol, const ActorCriticParams& params,
              const AlgorithmShape& shape, std::shared_ptr<const FeatureMap> features);

  bool train_iteration(Environment& env, const FeatureMap& features, Rng& rng) override;
  const Policy& policy() const override { return actor_; }
  const Critic* critic() const override { return critic_.get(); }
  long long total_samples() const override { return t_; }

  /// Iterations completed.
  int iterations() const { return iterations_; }

 private:
  ActorCriticVariant variant_;
  ProtocolParams protocol_;
  ActorCriticParams params_;
  std::unique_ptr<Critic> critic_;
  FeatureGibbsPolicy actor_;  // the learned policy; actor_.gibbs() is u
  GibbsPolicy behaviour_;  // u_b, frozen per iteration (CIPG only)
  long long t_ = 0;
  int iterations_ = 0;
  // per-sample work buffers
  Eigen::VectorXd phi_, phi_next_, probs_, behaviour_probs_;
  std::vector<double> state_, obs_;
};

}  // namespace cipg
