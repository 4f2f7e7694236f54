#include "envs/environment.h"

#include <cmath>

#include "core/error.h"
#include "core/params.h"

namespace cipg {

std::string check_in_box(const SpaceSpec& box, std::span<const double> values, std::string_view what) {
  if (static_cast<int>(values.size()) != box.dim())
    return std::string(what) + " has " + std::to_string(values.size()) + " components; expected " +
           std::to_string(box.dim());
  for (int i = 0; i < box.dim(); ++i) {
    const double v = values[static_cast<size_t>(i)];
    if (!std::isfinite(v))
      return std::string(what) + " component '" + box.names[i] + "' is " + format_double(v) +
             "; expected a finite number";
    if (v < box.low[i] || v > box.high[i])
      return std::string(what) + " component '" + box.names[i] + "' = " + format_double(v) +
             " is outside [" + format_double(box.low[i]) + ", " + format_double(box.high[i]) + "]";
  }
  return "";
}

std::string Environment::check_state(std::span<const double>) const { return ""; }

void Environment::reset(uint64_t seed, std::span<double> observation) {
  rng_.reseed(seed);
  reset(observation);
}

void Environment::reset(std::span<double> observation) {
  double state[16];
  const int n = spec().state.dim();
  sample_start_state(rng_, std::span<double>(state, static_cast<size_t>(n)));
  write_state(std::span<const double>(state, static_cast<size_t>(n)));
  elapsed_steps_ = 0;
  observe(observation);
}

StepResult Environment::step(int action, std::span<double> observation) {
  if (num_actions_ < 0) {
    num_actions_ = spec().num_actions();
    max_episode_steps_ = spec().max_episode_steps;
  }
  if (action < 0 || action >= num_actions_)
    throw InputError(spec().id + ": action " + std::to_string(action) + " is out of range; expected 0.." +
                     std::to_string(num_actions_ - 1));
  StepResult result = advance(action);
  ++elapsed_steps_;
  result.truncated = !result.terminated && elapsed_steps_ >= max_episode_steps_;
  observe(observation);
  return result;
}

void Environment::set_state(std::span<const double> state) {
  // the message names the environment only when there is one: set_state is on the training hot
  // path and must not allocate
  std::string error = check_in_box(spec().state, state, "state");
  if (!error.empty()) throw InputError(spec().id + " " + error);
  error = check_state(state);
  if (!error.empty()) throw InputError(error);
  write_state(state);
  elapsed_steps_ = 0;
}

}  // namespace cipg
