#pragma once
// Internal to paper/: numbers.md, every number of a reproduction that the documentation may quote,
// each under a stable key. README.md and docs/ quote a number as a link to its key in the copy
// under docs/generated/ (`[786 [...]](generated/paper-seed1.md#key)`), and tests/test_quoted_numbers.cc
// fails when a quoted number differs from the generated one (docs/reproduction.md: how to
// regenerate).

#include <string>
#include <utility>
#include <vector>

namespace cipg::report {

/// Keyed numbers, in the order they were added.
class GeneratedNumbers {
 public:
  /// Adds `value` under `key` ("claim.fig3-ls-mse-4.as-written"); `what` says what it is. A key
  /// added twice keeps its first value.
  void add(const std::string& key, const std::string& value, const std::string& what);
  /// The markdown table "| key | value | what |", one anchored row per key, under `header`.
  std::string markdown(const std::string& header) const;
  /// The value of `key`, or "" if absent.
  std::string value(const std::string& key) const;

 private:
  struct Entry {
    std::string key, value, what;
  };
  std::vector<Entry> entries_;
};

/// A key fragment of free text: lower case, every run of characters other than [a-z0-9.] as "-"
/// ("cipg-rrc: mean MSE after 4" -> "cipg-rrc-mean-mse-after-4").
std::string key_of(const std::string& text);

}  // namespace cipg::report
