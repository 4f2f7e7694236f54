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

ProtocolParams Task::protocol_params() const {
  ProtocolParams p;
  p.samples_per_iteration = protocol.samples_per_iteration;
  p.gamma = protocol.gamma;
  return p;
}

AlgorithmOptions Task::algorithm_options(const AlgorithmEntry& algorithm) const {
  AlgorithmOptions options = algorithm.defaults ? algorithm.defaults() : AlgorithmOptions();
  ParamList list;
  options.bind(list);
  const std::string context = "the protocol of task " + id;
  if (list.has("beta_c")) list.set("beta_c", format_double(protocol.beta_c), context);
  for (const auto& [name, value] : algorithm_settings)
    if (list.has(name)) list.set(name, value, context);
  if (list.has("critic_xi"))
    for (const auto& [name, xi] : protocol.xi)
      if (name == algorithm.name) list.set("critic_xi", format_double(xi), context);
  return options;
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

AlgorithmSetup task_algorithm_setup(const AlgorithmEntry& algorithm, const Task& task, const EnvSpec& spec,
                                    std::shared_ptr<const FeatureMap> features) {
  AlgorithmSetup setup;
  setup.protocol = task.protocol_params();
  setup.options = task.algorithm_options(algorithm);
  setup.shape = algorithm_shape(spec, *features);
  setup.features = std::move(features);
  setup.env = &spec;
  return setup;
}

std::vector<std::string> paper_task_ids() {
  std::vector<std::string> ids;
  for (const auto& t : registry())
    if (t.paper) ids.push_back(t.id);
  return ids;
}

}  // namespace cipg
