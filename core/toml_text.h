#pragma once
// TOML text to a table, with a syntax error turned into an InputError naming the origin and line,
// and TOML scalars to parameter text. Internal to the .cc files that read configuration and sweep
// files (experiments/config_file.cc, sweeps/plan.cc).

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/params.h"

namespace cipg {

/// Parses `text`; throws InputError "<origin>: not valid TOML: <what> (line N)" on a syntax error.
inline toml::table parse_toml_text(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ": not valid TOML: " << e.description() << " (line " << e.source().begin.line << ")";
    throw InputError(msg.str());
  }
}

/// A TOML value read as the text of a parameter (toml_param_text).
struct TomlParamText {
  enum class Fit { kOk, kWrongType, kNotFinite };
  Fit fit = Fit::kWrongType;
  std::string text;  ///< the value as parameter text; empty only for kWrongType
};

/// A TOML scalar as parameter text: a string as it is, an integer in decimal, a float by
/// format_double, a boolean as true or false. `kind` says what fits: a string for a choice, a
/// boolean for a boolean, an integer or a float for a real or an integer; without a kind, any of
/// these. Arrays, tables and dates never fit. A float that is not finite is kNotFinite, with its
/// text (callers decide whether that is an error); the message is the caller's.
inline TomlParamText toml_param_text(const toml::node& node, std::optional<ParamSpec::Kind> kind) {
  using Fit = TomlParamText::Fit;
  using Kind = ParamSpec::Kind;
  if (auto s = node.as_string()) {
    if (!kind || *kind == Kind::kChoice) return {Fit::kOk, s->get()};
  } else if (auto b = node.as_boolean()) {
    if (!kind || *kind == Kind::kBoolean) return {Fit::kOk, b->get() ? "true" : "false"};
  } else if (!kind || *kind == Kind::kReal || *kind == Kind::kInteger) {
    if (auto i = node.as_integer()) return {Fit::kOk, std::to_string(i->get())};
    if (auto f = node.as_floating_point())
      return {std::isfinite(f->get()) ? Fit::kOk : Fit::kNotFinite, format_double(f->get())};
  }
  return {};
}

}  // namespace cipg
