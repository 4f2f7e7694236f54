#include "envs/env_text.h"

#include <algorithm>
#include <charconv>

#include "core/error.h"
#include "core/params.h"

namespace cipg {
namespace {

std::string action_list(const EnvSpec& spec) {
  std::string out;
  for (int a = 0; a < spec.num_actions(); ++a)
    out += (a ? ", " : "") + std::to_string(a) + " (" + spec.action_names[static_cast<size_t>(a)] + ")";
  return out;
}

bool parse_int(std::string_view text, long long& out) {
  if (text.empty()) return false;
  auto res = std::from_chars(text.data(), text.data() + text.size(), out);
  return res.ec == std::errc() && res.ptr == text.data() + text.size();
}

}  // namespace

std::vector<double> parse_state(const EnvSpec& spec, std::string_view text) {
  std::vector<double> values;
  const std::string where = spec.id + " state '" + std::string(text) + "'";
  std::string names;
  for (size_t i = 0; i < spec.state.names.size(); ++i) names += (i ? "," : "") + spec.state.names[i];
  if (!parse_double_list(text, values))
    throw InputError(where + " is not a comma-separated list of finite numbers; expected " + names);
  // the unobserved trailing components may be left out (the pendulum's cart position and speed:
  // 2 to 4 values); an observation larger than the state (the acrobot's cos/sin pairs) needs all
  const int given = static_cast<int>(values.size());
  const int fewest = std::min(spec.observation.dim(), spec.state.dim());
  if (given < fewest || given > spec.state.dim())
    throw InputError(where + " has " + std::to_string(given) + " values; expected " + std::to_string(fewest) +
                     (spec.state.dim() > fewest ? " to " + std::to_string(spec.state.dim()) : "") + " (" + names + ")");
  values.resize(static_cast<size_t>(spec.state.dim()), 0.0);
  const std::string error = check_in_box(spec.state, values, where);
  if (!error.empty()) throw InputError(error);
  return values;
}

std::vector<int> parse_actions(const EnvSpec& spec, std::string_view text) {
  std::vector<int> actions;
  if (text.empty()) throw InputError(spec.id + " action sequence is empty; valid actions: " + action_list(spec));
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string_view item = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    long long repeat = 1;
    const size_t star = item.find('*');
    std::string_view head = item.substr(0, star);
    if (star != std::string_view::npos && (!parse_int(item.substr(star + 1), repeat) || repeat < 1 || repeat > 100000000))
      throw InputError(spec.id + " action item '" + std::string(item) + "': repeat count must be an integer in [1, 1e8]");
    long long index = -1;
    if (!parse_int(head, index)) {
      for (int a = 0; a < spec.num_actions(); ++a)
        if (spec.action_names[static_cast<size_t>(a)] == head) index = a;
    }
    if (index < 0 || index >= spec.num_actions())
      throw InputError(spec.id + " action '" + std::string(head) + "' is not valid; valid actions: " + action_list(spec));
    if (actions.size() + static_cast<size_t>(repeat) > 100000000)
      throw InputError(spec.id + " action sequence is longer than 1e8 steps");
    actions.insert(actions.end(), static_cast<size_t>(repeat), static_cast<int>(index));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return actions;
}

}  // namespace cipg
