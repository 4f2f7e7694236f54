#pragma once
// The four actor-critic methods of the paper (SPEC.md section 4), driving any environment through
// the one interface with the paper's i.i.d. samples: draw s from the training distribution, set
// it, take a ~ pi(.|s), step once, read r and s'.
//
//   CIPG-RRC / CIPG-FRRC (Alg. 1): per iteration reset the critic, freeze the behaviour policy u_b,
//     draw m samples with a ~ pi_{u_b}; update the critic, then the actor on each; u_b <- u at the end.
//   RLSTD-PG: RLSTD critic never reset, actions from the live policy u.
//   c-PG: TD(0) critic, actions from the live policy u.
// Actor (all four): delta = r + g theta^T phi' - theta^T phi with the critic just updated on the
// sample, u += beta_t delta psi(s, a), beta_t = beta0 beta_c / (beta_c + t), t a global sample count
// (or, with beta_clock = iteration, the number of completed iterations).

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "algorithms/critic.h"
#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

/// The four algorithms compared by the paper.
enum class AlgorithmKind { kCipgRrc, kCipgFrrc, kRlstdPg, kCpg };

/// Parses "cipg-rrc", "cipg-frrc", "rlstd-pg", "c-pg"; throws InputError listing them.
AlgorithmKind parse_algorithm_kind(const std::string& name);
/// The name of an algorithm.
const char* algorithm_name(AlgorithmKind kind);
/// All four, in the paper's order of presentation.
inline constexpr AlgorithmKind kAllAlgorithms[] = {AlgorithmKind::kCpg, AlgorithmKind::kRlstdPg, AlgorithmKind::kCipgRrc,
                                                   AlgorithmKind::kCipgFrrc};
/// The critic an algorithm uses.
CriticKind algorithm_critic(AlgorithmKind kind);

/// Parameters of an actor-critic run; paper_algorithm_params() gives the paper's values.
struct AlgorithmParams {
  enum class PsiPolicy { kCurrent, kBehaviour };
  enum class BetaClock { kSample, kIteration };
  int samples_per_iteration = 1000;  ///< m [paper: chain 1000, pendulum 3000, car 1000]
  double gamma = 0.9;                ///< discount [paper: chain 0.9, pendulum 0.96; car OPEN 0.99]
  double beta0 = 0.1;                ///< actor step-size scale [paper]
  double beta_c = 100;               ///< actor step-size constant [paper: chain 100, others 1000]
  PsiPolicy psi_policy = PsiPolicy::kCurrent;  ///< OPEN (psi policy): psi at u (Alg. 1) or at u_b
  /// What t counts in beta_t: samples (SPEC.md default, never reset) or completed iterations (the
  /// step size is then constant within an iteration). Eq. 30 is garbled; see docs/reproduction.md.
  BetaClock beta_clock = BetaClock::kSample;
  CriticParams critic;               ///< xi: 1e-4 for CIPG, 1 for RLSTD-PG [paper]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// The paper's parameters of `kind` on environment `env_id` (SPEC.md sections 3-5).
AlgorithmParams paper_algorithm_params(AlgorithmKind kind, const std::string& env_id);

/// Where a run failed numerically.
struct RunFault {
  NumericalFault fault;    ///< kind, sample within the iteration, step, value
  int iteration = -1;      ///< 1-based iteration in which the fault happened
  std::string source;      ///< "critic" or "actor"

  /// True if a fault was recorded.
  explicit operator bool() const { return static_cast<bool>(fault); }
  /// One line: source, iteration and the fault's description.
  std::string describe() const;
};

/// One actor-critic learner bound to an environment and a feature map.
class ActorCritic {
 public:
  /// Seeds its own training RNG (states, actions) and the environment's RNG from `seed`.
  ActorCritic(AlgorithmKind kind, const AlgorithmParams& params, Environment& env, const FeatureMap& features,
              uint64_t seed);

  /// Runs one iteration of m samples; returns false (and records fault()) on a numerical fault.
  bool run_iteration();

  /// The algorithm.
  AlgorithmKind kind() const { return kind_; }
  /// The actor.
  const GibbsPolicy& policy() const { return policy_; }
  /// The critic.
  const Critic& critic() const { return *critic_; }
  /// Iterations completed.
  int iterations() const { return iterations_; }
  /// Samples consumed in total (the actor's t).
  long long total_samples() const { return t_; }
  /// The recorded fault, if any.
  const RunFault& fault() const { return fault_; }

 private:
  AlgorithmKind kind_;
  AlgorithmParams params_;
  Environment& env_;
  const FeatureMap& features_;
  std::unique_ptr<Critic> critic_;
  GibbsPolicy policy_;
  GibbsPolicy behaviour_;  // u_b, frozen per iteration (CIPG only)
  Rng rng_;
  long long t_ = 0;
  int iterations_ = 0;
  RunFault fault_;
  // per-sample work buffers
  Eigen::VectorXd phi_, phi_next_, probs_, behaviour_probs_, logits_;
  std::vector<double> state_, obs_;
};

}  // namespace cipg
