#include "algorithms/actor_critic.h"

#include <cmath>

#include "core/error.h"
#include "core/interrupt.h"

namespace cipg {
namespace {

bool is_cipg(ActorCriticVariant v) { return v == ActorCriticVariant::kCipgRrc || v == ActorCriticVariant::kCipgFrrc; }

CriticKind variant_critic(ActorCriticVariant v) {
  switch (v) {
    case ActorCriticVariant::kCipgRrc:
      return CriticKind::kRrc;
    case ActorCriticVariant::kCipgFrrc:
      return CriticKind::kFrrc;
    case ActorCriticVariant::kRlstdPg:
      return CriticKind::kRlstd;
    case ActorCriticVariant::kCpg:
      return CriticKind::kTd0;
  }
  return CriticKind::kTd0;
}

AlgorithmEntry entry(std::string name, std::string summary, double xi, ActorCriticVariant v, double cost = 0) {
  ActorCriticParams defaults;
  defaults.critic.xi = xi;
  AlgorithmEntry e = algorithm_entry<ActorCriticParams>(
      std::move(name), std::move(summary),
      [v](const AlgorithmSetup& setup, const ActorCriticParams& params) {
        return std::make_unique<ActorCritic>(v, setup.protocol, params, setup.shape, setup.features);
      },
      defaults);
  e.cost_per_feature = cost;
  return e;
}

}  // namespace

void ActorCriticParams::bind(ParamList& p) {
  p.real("beta0", beta0, "", "actor step size beta_t = beta0 beta_c / (beta_c + t)", {0, 1e6});
  p.real("beta_c", beta_c, "samples", "actor step-size constant", {1e-9, 1e12});
  p.enumeration("psi_policy", psi_policy, {"current", "behaviour"},
                "compatible features at the actor's u (Alg. 1) or at the behaviour u_b (OPEN)");
  p.enumeration("beta_clock", beta_clock, {"sample", "iteration", "restart"},
                "t of beta_t counts samples (never reset), completed iterations, or samples since the iteration "
                "began (restart; eq. 30 is garbled, OPEN)");
  p.enumeration("sampling", sampling, {"iid", "trajectory"},
                "sample states i.i.d. from the training distribution (the paper's) or along episodes from the start "
                "distribution");
  p.integer("trajectory_length", trajectory_length, "steps",
            "sampling = trajectory: a new episode after this many steps (0: at termination or the step limit only)",
            {0, 1e9});
  critic.bind(p);
}

std::vector<AlgorithmEntry> actor_critic_entries() {
  return {entry("c-pg", "TD(0) critic, actions from the live policy", 1e-4, ActorCriticVariant::kCpg),
          entry("rlstd-pg", "RLSTD critic never reset, actions from the live policy", 1.0, ActorCriticVariant::kRlstdPg),
          entry("cipg-rrc", "critic-iteration PG (Alg. 1) with the RRC critic", 1e-4, ActorCriticVariant::kCipgRrc,
                1.0 / 3),  // RRC's n regularisation steps per sample
          entry("cipg-frrc", "critic-iteration PG (Alg. 1) with the FRRC critic", 1e-4, ActorCriticVariant::kCipgFrrc)};
}

ActorCritic::ActorCritic(ActorCriticVariant variant, const ProtocolParams& protocol, const ActorCriticParams& params,
                         const AlgorithmShape& shape, std::shared_ptr<const FeatureMap> features)
    : variant_(variant),
      protocol_(protocol),
      params_(params),
      critic_(make_critic(variant_critic(variant), shape.num_features, params.critic)),
      actor_(std::move(features), shape.num_actions),
      behaviour_(shape.num_features, shape.num_actions),
      phi_(shape.num_features),
      phi_next_(shape.num_features),
      probs_(shape.num_actions),
      behaviour_probs_(shape.num_actions),
      state_(static_cast<size_t>(shape.state_dim)),
      obs_(static_cast<size_t>(shape.observation_dim)) {}

bool ActorCritic::train_iteration(Environment& env, const FeatureMap& features, Rng& rng) {
  if (fault_) return false;
  const bool cipg = is_cipg(variant_);
  if (cipg) {
    critic_->reset();                                // Alg. 1 lines 2-3: rho = 0, b = 0, P = I / xi
    behaviour_.parameters() = actor_.gibbs().parameters();  // u_b frozen for the iteration
  }
  const double g = protocol_.gamma;
  const bool trajectory = params_.sampling == ActorCriticParams::Sampling::kTrajectory;
  bool in_episode = false;  // trajectory sampling: every iteration starts a new episode
  for (int k = 0; k < protocol_.samples_per_iteration; ++k) {
    // every 1024 samples: an interrupt abandons the iteration (false without a fault; the run
    // engine drops the run). A relaxed load: no allocation, no effect on the samples.
    if ((k & 1023) == 1023 && interrupt_requested()) return false;
    if (!trajectory) {
      env.sample_state(rng, state_);  // the paper's i.i.d. samples
      env.set_state(state_);
      env.observe(obs_);
    } else if (!in_episode) {
      env.reset(obs_);  // a start state from the environment's own stream
      in_episode = true;
    } else {
      env.observe(obs_);  // s <- s' of the previous sample
    }
    features.compute(obs_, phi_);
    actor_.gibbs().probabilities(phi_, probs_);  // pi_u(.|s)
    int action;
    if (cipg) {
      behaviour_.probabilities(phi_, behaviour_probs_);
      action = GibbsPolicy::sample(behaviour_probs_, rng);
    } else {
      action = GibbsPolicy::sample(probs_, rng);
    }
    const StepResult r = env.step(action, obs_);
    if (r.fault) {  // the model overflowed (envs/environment.h): the run stops with the fault recorded
      NumericalFault f;
      f.kind = NumericalFault::Kind::kNonFinite;
      f.sample = k;
      f.step = "environment state after the step";
      for (const double v : obs_)
        if (!std::isfinite(v)) {
          f.value = v;
          break;
        }
      fault_ = {f, iterations_ + 1, "environment"};
      return false;
    }
    features.compute(obs_, phi_next_);
    const double discount = g * r.discount();
    if (trajectory && (r.done() || (params_.trajectory_length > 0 && env.elapsed_steps() >= params_.trajectory_length)))
      in_episode = false;
    if (!critic_->update(phi_, r.reward, discount, phi_next_)) {
      fault_ = {critic_->fault(), iterations_ + 1, "critic"};
      fault_.fault.sample = k;  // the critic counts since its last reset, which RLSTD and TD(0) never do
      return false;
    }
    const double delta = r.reward + discount * critic_->value(phi_next_) - critic_->value(phi_);
    const double clock = params_.beta_clock == ActorCriticParams::BetaClock::kSample    ? static_cast<double>(t_)
                         : params_.beta_clock == ActorCriticParams::BetaClock::kIteration ? static_cast<double>(iterations_)
                                                                                        : static_cast<double>(k);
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
    const bool psi_at_behaviour = cipg && params_.psi_policy == ActorCriticParams::PsiPolicy::kBehaviour;
    actor_.gibbs().ascend(phi_, action, psi_at_behaviour ? behaviour_probs_ : probs_, beta * delta);
    ++t_;
  }
  if (!actor_.gibbs().parameters().allFinite()) {
    NumericalFault f;
    f.kind = NumericalFault::Kind::kNonFinite;
    f.sample = protocol_.samples_per_iteration - 1;
    f.step = "actor parameters";
    f.value = actor_.gibbs().parameters().sum();
    fault_ = {f, iterations_ + 1, "actor"};
    return false;
  }
  ++iterations_;
  return true;
}

}  // namespace cipg
