#include "tasks/task.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"
#include "envs/registry.h"
#include "tasks/task_table.h"

namespace cipg {
namespace {

std::deque<Task>& registry() {
  static std::deque<Task> tasks = [] {
    std::deque<Task> t;
    for (Task& task : builtin_tasks()) t.push_back(std::move(task));
    return t;
  }();
  return tasks;
}

}  // namespace

AlgorithmParams Task::algorithm_params(const AlgorithmEntry& algorithm) const {
  AlgorithmParams p;
  p.samples_per_iteration = protocol.samples_per_iteration;
  p.gamma = protocol.gamma;
  p.beta_c = protocol.beta_c;
  if (!algorithm_settings.empty()) {
    ParamList list;
    p.bind(list);
    list.apply(algorithm_settings, "the protocol of task " + id);
  }
  p.critic.xi = algorithm.default_xi;
  for (const auto& [name, xi] : protocol.xi)
    if (name == algorithm.name) p.critic.xi = xi;
  return p;
}

std::vector<std::string> Task::backends() const { return environment_backends(id); }

bool Task::reports(std::string_view name) const {
  return std::find(metrics.begin(), metrics.end(), name) != metrics.end();
}

const std::deque<Task>& task_registry() { return registry(); }

void register_task(Task task) {
  if (task.id.empty()) throw std::invalid_argument("register_task: a task needs an id");
  for (const auto& t : registry())
    if (t.id == task.id) throw std::invalid_argument("register_task: '" + task.id + "' is already registered");
  registry().push_back(std::move(task));
}

const Task& find_task(std::string_view id) {
  for (const auto& t : registry())
    if (t.id == id) return t;
  std::vector<std::string> ids;
  for (const auto& t : registry()) ids.push_back(t.id);
  throw InputError("unknown task '" + std::string(id) + "'; valid tasks: " + join_names(ids));
}

std::unique_ptr<FeatureMap> make_task_features(const EnvSpec& spec) {
  return make_feature_map(find_task(spec.id).features, spec);
}

AlgorithmParams task_algorithm_params(std::string_view algorithm, std::string_view env) {
  return find_task(env).algorithm_params(find_algorithm(algorithm));
}

std::unique_ptr<Algorithm> make_algorithm(std::string_view algorithm, const AlgorithmParams& params, const EnvSpec& spec,
                                          const FeatureMap& features) {
  return find_algorithm(algorithm).make(params, algorithm_shape(spec, features));
}

std::vector<std::string> paper_task_ids() {
  std::vector<std::string> ids;
  for (const auto& t : registry())
    if (t.paper) ids.push_back(t.id);
  return ids;
}

}  // namespace cipg
