#include "algorithms/algorithm.h"

#include <stdexcept>

#include "algorithms/actor_critic.h"
#include "core/error.h"

namespace cipg {

void AlgorithmParams::bind(ParamList& p) {
  p.integer("samples_per_iteration", samples_per_iteration, "samples", "m: samples (transitions) per iteration",
            {1, 1e9});
  p.real("gamma", gamma, "", "discount factor", {0, 1});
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

std::string RunFault::describe() const {
  return source + " fault in iteration " + std::to_string(iteration) + ": " + fault.describe();
}

AlgorithmShape algorithm_shape(const EnvSpec& spec, const FeatureMap& features) {
  return {features.dim(), spec.num_actions(), spec.state.dim(), spec.observation.dim()};
}

Rng training_streams(uint64_t seed, Environment& env) {
  env.seed(derive_seed(seed, 2));
  return Rng(derive_seed(seed, 1));
}

namespace {

std::deque<AlgorithmEntry>& registry() {
  static std::deque<AlgorithmEntry> entries = [] {
    std::deque<AlgorithmEntry> r;
    for (const AlgorithmEntry& e : actor_critic_entries()) r.push_back(e);
    return r;
  }();
  return entries;
}

}  // namespace

const std::deque<AlgorithmEntry>& algorithm_registry() { return registry(); }

void register_algorithm(AlgorithmEntry entry) {
  if (entry.name.empty() || !entry.make) throw std::invalid_argument("register_algorithm: a name and a factory are required");
  for (const auto& e : registry())
    if (e.name == entry.name) throw std::invalid_argument("register_algorithm: '" + entry.name + "' is already registered");
  registry().push_back(std::move(entry));
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const auto& e : registry()) names.push_back(e.name);
  return names;
}

const AlgorithmEntry& find_algorithm(std::string_view name) {
  for (const auto& e : registry())
    if (e.name == name) return e;
  throw InputError("unknown algorithm '" + std::string(name) + "'; valid algorithms: " + join_names(algorithm_names()));
}

}  // namespace cipg
