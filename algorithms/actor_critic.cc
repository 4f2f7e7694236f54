#include "algorithms/actor_critic.h"

#include <cmath>

#include "core/error.h"

namespace cipg {
namespace {
// RNG stream ids derived from a run seed
constexpr uint64_t kTrainStream = 1;
constexpr uint64_t kEnvStream = 2;

bool is_cipg(AlgorithmKind k) { return k == AlgorithmKind::kCipgRrc || k == AlgorithmKind::kCipgFrrc; }
}  // namespace

AlgorithmKind parse_algorithm_kind(const std::string& name) {
  for (AlgorithmKind k : kAllAlgorithms)
    if (name == algorithm_name(k)) return k;
  throw InputError("unknown algorithm '" + name + "'; valid algorithms: cipg-rrc, cipg-frrc, rlstd-pg, c-pg");
}

const char* algorithm_name(AlgorithmKind kind) {
  switch (kind) {
    case AlgorithmKind::kCipgRrc:
      return "cipg-rrc";
    case AlgorithmKind::kCipgFrrc:
      return "cipg-frrc";
    case AlgorithmKind::kRlstdPg:
      return "rlstd-pg";
    case AlgorithmKind::kCpg:
      return "c-pg";
  }
  return "?";
}

CriticKind algorithm_critic(AlgorithmKind kind) {
  switch (kind) {
    case AlgorithmKind::kCipgRrc:
      return CriticKind::kRrc;
    case AlgorithmKind::kCipgFrrc:
      return CriticKind::kFrrc;
    case AlgorithmKind::kRlstdPg:
      return CriticKind::kRlstd;
    case AlgorithmKind::kCpg:
      return CriticKind::kTd0;
  }
  return CriticKind::kTd0;
}

void AlgorithmParams::bind(ParamList& p) {
  p.integer("samples_per_iteration", samples_per_iteration, "samples", "m: i.i.d. samples per iteration", {1, 1e9});
  p.real("gamma", gamma, "", "discount factor", {0, 1});
  p.real("beta0", beta0, "", "actor step size beta_t = beta0 beta_c / (beta_c + t)", {0, 1e6});
  p.real("beta_c", beta_c, "samples", "actor step-size constant", {1e-9, 1e12});
  p.enumeration("psi_policy", psi_policy, {"current", "behaviour"},
                "compatible features at the actor's u (Alg. 1) or at the behaviour u_b (OPEN)");
  p.enumeration("beta_clock", beta_clock, {"sample", "iteration"},
                "t of beta_t counts samples (never reset) or completed iterations (eq. 30 is garbled)");
  critic.bind(p);
}

AlgorithmParams paper_algorithm_params(AlgorithmKind kind, const std::string& env_id) {
  AlgorithmParams p;
  if (env_id == "chain") {
    p.samples_per_iteration = 1000;
    p.gamma = 0.9;
    p.beta_c = 100;
  } else if (env_id == "pendulum") {
    p.samples_per_iteration = 3000;
    p.gamma = 0.96;
    p.beta_c = 1000;
  } else if (env_id == "mountain_car") {
    p.samples_per_iteration = 1000;
    p.gamma = 0.99;
    p.beta_c = 1000;
  }
  p.critic.xi = kind == AlgorithmKind::kRlstdPg ? 1.0 : 1e-4;
  return p;
}

std::string RunFault::describe() const {
  return source + " fault in iteration " + std::to_string(iteration) + ": " + fault.describe();
}

ActorCritic::ActorCritic(AlgorithmKind kind, const AlgorithmParams& params, Environment& env,
                         const FeatureMap& features, uint64_t seed)
    : kind_(kind),
      params_(params),
      env_(env),
      features_(features),
      critic_(make_critic(algorithm_critic(kind), features.dim(), params.critic)),
      policy_(features.dim(), env.spec().num_actions()),
      behaviour_(features.dim(), env.spec().num_actions()),
      rng_(derive_seed(seed, kTrainStream)),
      phi_(features.dim()),
      phi_next_(features.dim()),
      probs_(env.spec().num_actions()),
      behaviour_probs_(env.spec().num_actions()),
      logits_(env.spec().num_actions()),
      state_(static_cast<size_t>(env.spec().state.dim())),
      obs_(static_cast<size_t>(env.spec().observation.dim())) {
  env_.seed(derive_seed(seed, kEnvStream));
}

bool ActorCritic::run_iteration() {
  if (fault_) return false;
  const bool cipg = is_cipg(kind_);
  if (cipg) {
    critic_->reset();                                // Alg. 1 lines 2-3: rho = 0, b = 0, P = I / xi
    behaviour_.parameters() = policy_.parameters();  // u_b frozen for the iteration
  }
  const double g = params_.gamma;
  for (int k = 0; k < params_.samples_per_iteration; ++k) {
    env_.sample_state(rng_, state_);
    env_.set_state(state_);
    env_.observe(obs_);
    features_.compute(obs_, phi_);
    policy_.probabilities(phi_, probs_);  // pi_u(.|s)
    int action;
    if (cipg) {
      behaviour_.probabilities(phi_, behaviour_probs_);
      action = GibbsPolicy::sample(behaviour_probs_, rng_);
    } else {
      action = GibbsPolicy::sample(probs_, rng_);
    }
    const StepResult r = env_.step(action, obs_);
    features_.compute(obs_, phi_next_);
    const double discount = g * r.discount();
    if (!critic_->update(phi_, r.reward, discount, phi_next_)) {
      fault_ = {critic_->fault(), iterations_ + 1, "critic"};
      fault_.fault.sample = k;  // the critic counts since its last reset, which RLSTD and TD(0) never do
      return false;
    }
    const double delta = r.reward + discount * critic_->value(phi_next_) - critic_->value(phi_);
    const double clock = params_.beta_clock == AlgorithmParams::BetaClock::kSample ? static_cast<double>(t_)
                                                                                   : static_cast<double>(iterations_);
    const double beta = params_.beta0 * params_.beta_c / (params_.beta_c + clock);
    if (!std::isfinite(delta)) {
      NumericalFault f;
      f.kind = NumericalFault::Kind::kNonFinite;
      f.sample = k;
      f.step = "td error";
      f.value = delta;
      fault_ = {f, iterations_ + 1, "actor"};
      return false;
    }
    const bool psi_at_behaviour = cipg && params_.psi_policy == AlgorithmParams::PsiPolicy::kBehaviour;
    policy_.ascend(phi_, action, psi_at_behaviour ? behaviour_probs_ : probs_, beta * delta);
    ++t_;
  }
  if (!policy_.parameters().allFinite()) {
    NumericalFault f;
    f.kind = NumericalFault::Kind::kNonFinite;
    f.sample = params_.samples_per_iteration - 1;
    f.step = "actor parameters";
    f.value = policy_.parameters().sum();
    fault_ = {f, iterations_ + 1, "actor"};
    return false;
  }
  ++iterations_;
  return true;
}

}  // namespace cipg
