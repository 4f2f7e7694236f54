#include "envs/registry.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"

namespace cipg {
namespace {

// The problems of cipg_envs only: the physics backends live in their own libraries (cipg::envs_bullet,
// cipg::envs_box2d) and are added by register_bullet_environments() / register_box2d_environments().
std::deque<EnvironmentEntry> build_registry() {
  std::deque<EnvironmentEntry> r;
  for (EnvironmentEntry& e : builtin_environments()) r.push_back(std::move(e));
  return r;
}

std::deque<EnvironmentEntry>& registry() {
  static std::deque<EnvironmentEntry> entries = build_registry();
  return entries;
}

}  // namespace

const std::deque<EnvironmentEntry>& environment_registry() { return registry(); }

void register_environment(EnvironmentEntry entry) {
  if (entry.id.empty() || entry.backend.empty() || !entry.make || !entry.params || !entry.resolve)
    throw std::invalid_argument("register_environment: an id, a backend, make, params and resolve are required");
  for (const auto& e : registry())
    if (e.id == entry.id && e.backend == entry.backend)
      throw std::invalid_argument("register_environment: '" + entry.id + "' (" + entry.backend +
                                  ") is already registered");
  registry().push_back(std::move(entry));
}

void register_environment_beside_its_id(EnvironmentEntry entry) {
  const std::string id = entry.id;
  register_environment(std::move(entry));  // validates and appends
  auto& r = registry();
  // move the new (last) entry to just after the last earlier entry of its id, if there is one
  auto after = r.end() - 1;
  for (auto it = r.begin(); it != r.end() - 1; ++it)
    if (it->id == id) after = it + 1;
  std::rotate(after, r.end() - 1, r.end());
}

std::vector<std::string> environment_ids() {
  std::vector<std::string> ids;
  for (const auto& e : environment_registry())
    if (std::find(ids.begin(), ids.end(), e.id) == ids.end()) ids.push_back(e.id);
  return ids;
}

std::vector<std::string> environment_backends(std::string_view id) {
  std::vector<std::string> backends;
  for (const auto& e : environment_registry())
    if (e.id == id) backends.push_back(e.backend);
  return backends;
}

double environment_step_cost(const EnvironmentEntry& entry, const ParamMap& values) {
  const double scale = entry.work_scale ? entry.work_scale(values) : 1.0;
  return (1.0 + entry.sample_cost) * scale - 1.0;  // sample_cost itself at the defaults
}

const EnvironmentEntry* lookup_environment(std::string_view id, std::string_view backend) {
  for (const auto& e : environment_registry())
    if (e.id == id && e.backend == backend) return &e;
  return nullptr;
}

const EnvironmentEntry& find_environment(std::string_view id, std::string_view backend) {
  const auto backends = environment_backends(id);
  if (backends.empty())
    throw InputError("unknown environment '" + std::string(id) + "'; valid environments: " + join_names(environment_ids()));
  for (const auto& e : environment_registry())
    if (e.id == id && e.backend == backend) return e;
  throw InputError("environment '" + std::string(id) + "' has no backend '" + std::string(backend) +
                   "'; valid backends: " + join_names(backends));
}

std::unique_ptr<Environment> make_environment(std::string_view id, std::string_view backend, const ParamMap& params) {
  auto env = find_environment(id, backend).make(params);
  if (env->spec().state.dim() > 16) throw std::logic_error("environment state dimension above 16");
  return env;
}

}  // namespace cipg
