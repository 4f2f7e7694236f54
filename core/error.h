#pragma once
// Error tiers: InputError for anything a user gave (exit code 2), std::logic_error for broken
// internal invariants. Numerical faults are values, not exceptions (NumericalFault in algorithms/critic.h).

#include <stdexcept>
#include <string>

namespace cipg {

/// Bad user input: the message names the input, the value given and what would be valid.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError(message) unless `condition` holds.
inline void require_input(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace cipg
