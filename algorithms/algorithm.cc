#include "algorithms/algorithm.h"

#include <stdexcept>

#include "algorithms/actor_critic.h"
#include "core/error.h"

namespace cipg {

void ProtocolParams::bind(ParamList& p) {
  p.integer("samples_per_iteration", samples_per_iteration, "samples", "m: samples (transitions) per iteration",
            {1, 1e9});
  p.real("gamma", gamma, "", "discount factor", {0, 1});
}

std::vector<ParamSpec> algorithm_param_specs(const AlgorithmEntry& entry) {
  AlgorithmOptions options = entry.defaults ? entry.defaults() : AlgorithmOptions();
  ParamList list;
  options.bind(list);
  return list.specs();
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
  {  // its own parameters must not shadow the protocol's (one name, one meaning)
    ParamList protocol;
    ProtocolParams defaults;
    defaults.bind(protocol);
    for (const ParamSpec& own : algorithm_param_specs(entry))
      if (protocol.has(own.name))
        throw std::invalid_argument("register_algorithm: '" + entry.name + "' declares the parameter '" + own.name +
                                    "', which is the task protocol's");
  }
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
