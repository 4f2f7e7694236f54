#pragma once
// Text forms of states and action sequences, as a user types them.

#include <string>
#include <string_view>
#include <vector>

#include "envs/environment.h"

namespace cipg {

/// Parses "v1,v2,..." into a full state of `spec`: at least the observation's components, at most the
/// state's; omitted trailing components are 0. Validates like set_state; throws InputError.
std::vector<double> parse_state(const EnvSpec& spec, std::string_view text);

/// Parses "a,b*k,..." into action indices: each item is an index or an action name, optionally
/// repeated k times with "*k". Throws InputError naming the bad item and the valid actions.
std::vector<int> parse_actions(const EnvSpec& spec, std::string_view text);

}  // namespace cipg
