#pragma once
// The one episodic, discrete-action environment interface of the suite.
//
// Every environment (analytic reference models and physics backends) implements it; every
// algorithm, test, benchmark and renderer uses it. The contract:
//   - reset(seed) reseeds the environment's own RNG and draws a start state; reset() continues it.
//   - step(a) advances one control step and reports reward, `terminated` (a true terminal state:
//     the critic bootstraps with discount 0) and `truncated` (the time limit of max_episode_steps:
//     the state is not terminal) separately; they are never both true.
//   - a step whose observation is not finite (the model overflowed: NaN or infinity) is a fault:
//     `terminated` and `fault` are set, so the episode ends as a failure, never as a success and
//     never by running on to its step limit; callers record the fault (docs/determinism.md).
//   - a terminal observation beyond the spec's observation box (a failed state at extreme
//     parameters, e.g. theta past pi) is reported at the box's edge, so every observation step()
//     and reset() give lies in the box; the termination it caused stands.
//   - reset() and step() check that the caller's observation buffer has spec().observation.dim()
//     values (std::invalid_argument otherwise).
//   - set_state(s) places the system in any valid state (the i.i.d. training samples of the paper:
//     draw s, set it, apply one action, read s'); it restarts the episode step counter.
//   - sample_state(rng) draws from the training-state distribution with the caller's RNG.
//   - describe(scene) lists what is to be drawn.
// State is everything needed to continue the simulation (e.g. the cart position of the cart-pole);
// the observation is what features are computed from. Both are plain arrays of doubles.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "envs/scene.h"

namespace cipg {

/// A box of named real components; bounds may be infinite.
struct SpaceSpec {
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<double> low;
  std::vector<double> high;

  /// Number of components.
  int dim() const { return static_cast<int>(names.size()); }
};

/// Static description of an environment instance.
struct EnvSpec {
  /// What makes an episode successful: nothing (chain), surviving to the step limit (pendulum),
  /// reaching a terminal goal (mountain car).
  enum class Goal { kNone, kSurvive, kReach };

  std::string id;       ///< "chain", "pendulum", "mountain_car"
  std::string backend;  ///< "analytic", "bullet", "box2d"
  SpaceSpec state;      ///< valid states for set_state
  SpaceSpec observation;  ///< every observation step() or reset() can produce lies in this box
  std::vector<std::string> action_names;
  std::string input_name;  ///< what an action applies ("force", "thrust", "move")
  std::string input_unit;
  int max_episode_steps = 0;  ///< truncation limit
  Goal goal = Goal::kNone;

  /// Number of discrete actions.
  int num_actions() const { return static_cast<int>(action_names.size()); }
};

/// Outcome of one step.
struct StepResult {
  double reward = 0;
  bool terminated = false;  ///< reached a terminal state (failure or goal)
  bool truncated = false;   ///< hit the step limit in a non-terminal state
  bool fault = false;       ///< the observation became non-finite: terminated, and a failure (numerical fault)
  double applied_input = 0;  ///< the force/thrust actually applied, noise included

  /// Discount multiplier for bootstrapping: 0 on termination, 1 otherwise.
  double discount() const { return terminated ? 0.0 : 1.0; }
  /// True when the episode is over for either reason.
  bool done() const { return terminated || truncated; }
};

/// The environment interface (non-virtual public API over protected model hooks).
class Environment {
 public:
  virtual ~Environment() = default;

  /// Static description: ids, state and observation boxes, actions, limits.
  virtual const EnvSpec& spec() const = 0;

  /// Reseeds the environment RNG with `seed`, draws a start state, writes the observation.
  void reset(uint64_t seed, std::span<double> observation);
  /// Draws the next start state from the current RNG stream, writes the observation.
  void reset(std::span<double> observation);
  /// Reseeds the environment RNG (action noise, start states) without touching the state.
  void seed(uint64_t seed) { rng_.reseed(seed); }

  /// Applies action `action` in [0, num_actions) for one control step; writes the next observation.
  StepResult step(int action, std::span<double> observation);

  /// Sets the full state after validating it (finite, inside spec().state); throws InputError.
  void set_state(std::span<const double> state);
  /// Writes the full state (spec().state.dim() values).
  virtual void get_state(std::span<double> state) const = 0;
  /// Writes the observation of the current state (spec().observation.dim() values).
  virtual void observe(std::span<double> observation) const = 0;

  /// Draws a state from the i.i.d. training distribution with the caller's RNG.
  virtual void sample_state(Rng& rng, std::span<double> state) const = 0;

  /// Appends the primitives that draw the current state.
  virtual void describe(Scene& scene) const = 0;

  /// Steps taken since the last reset or set_state.
  int elapsed_steps() const { return elapsed_steps_; }
  /// The environment's own RNG (noise, start states).
  Rng& rng() { return rng_; }

 protected:
  /// Draws a start state of an evaluation episode.
  virtual void sample_start_state(Rng& rng, std::span<double> state) const = 0;
  /// Writes a state that has passed validation.
  virtual void write_state(std::span<const double> state) = 0;
  /// Advances the model one control step under `action` (already range-checked).
  virtual StepResult advance(int action) = 0;
  /// Extra validity rule beyond finiteness and bounds (e.g. integrality); returns an error text or "".
  virtual std::string check_state(std::span<const double> state) const;

 private:
  Rng rng_;
  int elapsed_steps_ = 0;
  int num_actions_ = -1;        // spec().num_actions(), cached on the first step
  int max_episode_steps_ = 0;   // spec().max_episode_steps, cached with it
  size_t observation_dim_ = 0;  // spec().observation.dim(), cached with it
  void cache_spec();
};

/// Validates `state` against `spec` (size, finiteness, bounds); returns an error text or "".
std::string check_in_box(const SpaceSpec& box, std::span<const double> values, std::string_view what);

}  // namespace cipg
