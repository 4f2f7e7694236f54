#pragma once
// Named, documented parameters of plain structs: one binding serves listing, validation,
// assignment from text (command line, config files) and writing the resolved configuration.
//
// A parameter struct exposes `void bind(ParamList& p)` that registers each field once:
//   p.real("dt", dt, "s", "time per environment step", {1e-4, 10});
// Values always travel as text; parsing is strict (whole string, finite, within range).

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cipg {

/// Textual parameter values by name, as read from a command line or config file.
using ParamMap = std::map<std::string, std::string>;

/// Inclusive numeric range.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// Description of one parameter, for listings and error messages.
struct ParamSpec {
  enum class Kind { kReal, kInteger, kBoolean, kChoice };
  std::string name;
  Kind kind = Kind::kReal;
  std::string unit;
  std::string doc;
  Range range;
  std::vector<std::string> choices;
  std::string default_text;
  /// A 64-bit unsigned integer (seeds): its values reach 2^64 - 1, beyond TOML's integers (int64),
  /// so configuration files write values >= 2^63 as strings and read both forms.
  bool unsigned64 = false;

  /// Human-readable statement of the valid values ("a number in [0, 1]", "one of a, b").
  std::string valid_values() const;
};

/// The bound parameters of one struct instance.
class ParamList {
 public:
  /// Binds a real-valued field.
  void real(std::string name, double& field, std::string unit, std::string doc, Range range = {});
  /// Binds an integer field.
  void integer(std::string name, int& field, std::string unit, std::string doc, Range range = {});
  /// Binds a 64-bit unsigned field (seeds).
  void unsigned64(std::string name, unsigned long long& field, std::string doc);
  /// Binds a boolean field (true/false, on/off, yes/no, 1/0).
  void boolean(std::string name, bool& field, std::string doc);
  /// Binds a string field restricted to `choices`.
  void choice(std::string name, std::string& field, std::vector<std::string> choices, std::string doc);

  /// Binds an enum field through its names; `names[i]` is the text of enumerator value i.
  template <class Enum>
  void enumeration(std::string name, Enum& field, std::vector<std::string> names, std::string doc) {
    add_choice(std::move(name), std::move(names), std::move(doc),
               [&field] { return static_cast<int>(field); },
               [&field](int v) { field = static_cast<Enum>(v); });
  }

  /// Every bound parameter in binding order.
  std::vector<ParamSpec> specs() const;
  /// True if a parameter of this name is bound.
  bool has(std::string_view name) const;
  /// Current value of a parameter as text.
  std::string get(std::string_view name) const;
  /// Parses and assigns one value; throws InputError naming `context`, the key and the valid values.
  void set(std::string_view name, std::string_view value, std::string_view context);
  /// Assigns every entry; an unknown key is an InputError listing the valid keys.
  void apply(const ParamMap& values, std::string_view context);
  /// All current values as text.
  ParamMap values() const;
  /// All current values as text, in binding order.
  std::vector<std::pair<std::string, std::string>> ordered_values() const;
  /// Comma-separated list of the bound names.
  std::string names() const;

 private:
  struct Entry {
    ParamSpec spec;
    std::function<std::string()> get;
    std::function<void(std::string_view, std::string_view)> set;  // (value, context)
  };
  void add_choice(std::string name, std::vector<std::string> names, std::string doc,
                  std::function<int()> get, std::function<void(int)> set);
  const Entry* find(std::string_view name) const;
  std::vector<Entry> entries_;
};

/// The items joined with `separator` ("a, b, c").
std::string join_names(const std::vector<std::string>& items, const std::string& separator = ", ");

/// Shortest text that reads back to exactly `x`.
std::string format_double(double x);
/// Strictly parses a finite double; nullopt-like failure is reported by returning false.
bool parse_double(std::string_view text, double& out);
/// Strictly parses a comma-separated list of finite doubles.
bool parse_double_list(std::string_view text, std::vector<double>& out);

/// Applies `values` to a parameter struct through its bind(); returns the struct.
template <class Params>
Params make_params(const ParamMap& values, std::string_view context, Params params = {}) {
  ParamList list;
  params.bind(list);
  list.apply(values, context);
  return params;
}

/// The resolved values of a parameter struct as text.
template <class Params>
ParamMap param_values(Params params) {
  ParamList list;
  params.bind(list);
  return list.values();
}

}  // namespace cipg
