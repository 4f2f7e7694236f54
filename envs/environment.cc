#include "envs/environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

void Environment::cache_spec() {
  const EnvSpec& s = spec();
  num_actions_ = s.num_actions();
  max_episode_steps_ = s.max_episode_steps;
  observation_dim_ = static_cast<size_t>(s.observation.dim());
}

namespace {

[[noreturn]] void wrong_buffer(const EnvSpec& spec, const char* call, size_t size) {
  throw std::invalid_argument(spec.id + " " + call + ": the observation buffer has " + std::to_string(size) +
                              " values; expected " + std::to_string(spec.observation.dim()));
}

}  // namespace

void Environment::reset(std::span<double> observation) {
  if (num_actions_ < 0) cache_spec();
  if (observation.size() != observation_dim_) wrong_buffer(spec(), "reset", observation.size());
  double state[16];
  const int n = spec().state.dim();
  sample_start_state(rng_, std::span<double>(state, static_cast<size_t>(n)));
  write_state(std::span<const double>(state, static_cast<size_t>(n)));
  elapsed_steps_ = 0;
  observe(observation);
}

StepResult Environment::step(int action, std::span<double> observation) {
  if (num_actions_ < 0) cache_spec();
  if (observation.size() != observation_dim_) wrong_buffer(spec(), "step", observation.size());
  if (action < 0 || action >= num_actions_)
    throw InputError(spec().id + ": action " + std::to_string(action) + " is out of range; expected 0.." +
                     std::to_string(num_actions_ - 1));
  StepResult result = advance(action);
  ++elapsed_steps_;
  observe(observation);
  bool finite = true;
  for (const double v : observation) finite = finite && std::isfinite(v);
  if (!finite) {  // the model overflowed: a failure and a fault, whatever advance() made of it
    result.terminated = true;
    result.fault = true;
    if (!std::isfinite(result.reward)) result.reward = 0;
  } else if (result.terminated) {  // a failed state may lie beyond the box: report it at the edge
    const SpaceSpec& box = spec().observation;
    for (size_t i = 0; i < observation_dim_; ++i) observation[i] = std::clamp(observation[i], box.low[i], box.high[i]);
  }
  result.truncated = !result.terminated && elapsed_steps_ >= max_episode_steps_;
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
