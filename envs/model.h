#pragma once
// A problem's rules, written once, and a backend's dynamics make an environment.
//
// A problem (envs/<problem>/) describes itself in a `Rules` struct of static functions over its
// parameter struct `Params` and a state value type `State`:
//   static EnvSpec spec(const Params&, std::string backend);   spaces, actions, limits; validates
//   static void start_state(const Params&, Rng&, std::span<double> state);   evaluation episodes
//   static void sample_state(const Params&, Rng&, std::span<double> state);  training distribution
//   static double input(const Params&, int action, Rng&);       the force/thrust/torque an action applies
//   static State read(std::span<const double> state);           state array -> State
//   static void write(const State&, std::span<double> state);   State -> state array
//   static void observe(const Params&, const State&, std::span<double> observation);
//   static bool terminal(const Params&, const State&);          after a step
//   static double reward(const Params&, bool terminated);       of a step
//   static void describe(const Params&, const State&, double input, Scene&);
// and optionally
//   static void post_step(const Params&, State&);               a map every backend applies after its step
//                                                               (Gymnasium's angle wrap of the acrobot)
//   static std::string check_state(const Params&, std::span<const double> state);  beyond the box
// A backend's `Dynamics` supplies only how the state advances in its engine:
//   using Params = ...;   the problem's Params, or a struct derived from it with the engine's own fields
//   static constexpr const char* kBackend = "analytic";   ("bullet", "box2d", ...)
//   explicit Dynamics(const Params&);                       builds the engine's world (throws InputError)
//   void write(const Params&, const State&);                places the world in a state
//   State advance(const Params&, const State&, double input);  one control step
// and optionally
//   static EnvSpec spec(const Params&);  when the backend's spec is not Rules::spec(p, kBackend)
// ModelEnvironment<Rules, Dynamics> is the Environment of any such pair; a problem's SIMD kernel
// (envs/simd_batch.h) and the batch engine (envs/batch_env.h) use the same Rules.

#include <span>
#include <string>
#include <utility>

#include "envs/environment.h"
#include "envs/registry.h"

namespace cipg {

/// The environment of problem `Rules` on the backend `Dynamics` (see the file comment).
template <class Rules, class Dynamics>
class ModelEnvironment final : public Environment {
 public:
  using Params = typename Dynamics::Params;
  using State = typename Rules::State;

  /// Validates `params` (the spec's rules, then the engine's), builds the engine's world and places it
  /// in the default State.
  explicit ModelEnvironment(const Params& params = {})
      : params_(params), spec_(make_spec(params_)), dynamics_(params_) {
    dynamics_.write(params_, state_);
  }

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override { Rules::write(state_, state); }
  void observe(std::span<double> observation) const override { Rules::observe(params_, state_, observation); }
  void sample_state(Rng& rng, std::span<double> state) const override { Rules::sample_state(params_, rng, state); }
  void describe(Scene& scene) const override { Rules::describe(params_, state_, input_, scene); }

  /// The parameters this instance was built with.
  const Params& params() const { return params_; }
  /// The backend's engine (diagnostics such as the Box2D car's airborne substeps).
  const Dynamics& dynamics() const { return dynamics_; }

  /// The spec of a pair built with `p`: Dynamics::spec(p) where the backend has its own, else Rules::spec(p, kBackend).
  static EnvSpec make_spec(const Params& p) {
    if constexpr (requires { Dynamics::spec(p); })
      return Dynamics::spec(p);
    else
      return Rules::spec(p, Dynamics::kBackend);
  }

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override { Rules::start_state(params_, rng, state); }
  void write_state(std::span<const double> state) override {
    state_ = Rules::read(state);
    input_ = 0;
    dynamics_.write(params_, state_);
  }
  StepResult advance(int action) override {
    input_ = Rules::input(params_, action, rng());
    state_ = dynamics_.advance(params_, state_, input_);
    if constexpr (requires(State s) { Rules::post_step(params_, s); }) {
      Rules::post_step(params_, state_);
      dynamics_.write(params_, state_);  // the engine continues from the mapped state
    }
    StepResult r;
    r.terminated = Rules::terminal(params_, state_);
    r.reward = Rules::reward(params_, r.terminated);
    r.applied_input = input_;
    return r;
  }
  std::string check_state(std::span<const double> state) const override {
    if constexpr (requires { Rules::check_state(params_, state); })
      return Rules::check_state(params_, state);
    else
      return "";
  }

 private:
  Params params_;
  EnvSpec spec_;
  Dynamics dynamics_;
  State state_;
  double input_ = 0;  // the input of the last step (0 after a reset or set_state), for describe()
};

/// The registry entry of ModelEnvironment<Rules, Dynamics>: make, params and resolve filled in.
template <class Rules, class Dynamics>
EnvironmentEntry model_entry(std::string id, std::string summary, ParamMap noise_off = {}) {
  return environment_entry<typename Dynamics::Params, ModelEnvironment<Rules, Dynamics>>(
      std::move(id), Dynamics::kBackend, std::move(summary), std::move(noise_off));
}

}  // namespace cipg
