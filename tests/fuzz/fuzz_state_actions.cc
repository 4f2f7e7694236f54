// libFuzzer target: state and action-sequence strings. The first byte picks the environment; the
// rest is split at the first newline into a state string and an action string.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "envs/env_text.h"
#include "envs/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const auto& registry = cipg::environment_registry();
  static std::vector<std::unique_ptr<cipg::Environment>> envs = [] {
    std::vector<std::unique_ptr<cipg::Environment>> v;
    for (const auto& e : registry) v.push_back(e.make({}));
    return v;
  }();
  cipg::Environment& env = *envs[data[0] % envs.size()];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto newline = text.find('\n');
  const std::string state = text.substr(0, newline);
  const std::string actions = newline == std::string::npos ? std::string() : text.substr(newline + 1);
  try {
    env.set_state(cipg::parse_state(env.spec(), state));
    std::vector<double> obs(static_cast<size_t>(env.spec().observation.dim()));
    env.step(0, obs);
  } catch (const cipg::InputError&) {
  }
  try {
    const std::vector<int> seq = cipg::parse_actions(env.spec(), actions);
    for (int a : seq)
      if (a < 0 || a >= env.spec().num_actions()) __builtin_trap();
  } catch (const cipg::InputError&) {
  }
  return 0;
}
