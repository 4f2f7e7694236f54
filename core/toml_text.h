#pragma once
// TOML text to a table, with a syntax error turned into an InputError naming the origin and line,
// and TOML scalars to parameter text. Internal to the .cc files that read configuration and sweep
// files (experiments/config_file.cc, sweeps/plan.cc).

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/params.h"

namespace cipg {

/// Largest TOML text cipg parses (configuration, sweep and embedded policy configurations):
/// 16 MiB; cipg's own files are a few KiB.
inline constexpr size_t kMaxTomlBytes = size_t{16} << 20;
/// Deepest nesting cipg parses: open tables of a header or dotted key (`a.b.c` is 3), arrays and
/// inline tables, added up. cipg's files nest at most 4 levels ([sweep.random.uniform.env_params]);
/// toml++ recurses once per level and overflows the stack near 40000.
inline constexpr int kMaxTomlNesting = 64;

/// Throws InputError "<origin>: nested deeper than 64 levels (line N) ..." if `text` nests
/// deeper than kMaxTomlNesting. A cheap pre-scan that skips strings and comments: it counts the
/// dots of each key (table headers included) and the open brackets and braces around it.
inline void check_toml_nesting(const std::string& text, const std::string& origin) {
  struct Level {
    char bracket;  // '[' or '{'
    int key_dots;  // dots of the key whose value this level is (restored when it closes)
  };
  std::vector<Level> open;
  int enclosing_dots = 0;  // dots of the keys of every open level
  int key_dots = 0;        // dots of the key being read
  bool in_key = true;      // reading a key (line start, after '{' or a ',' in an inline table)
  size_t line = 1;
  auto check = [&] {
    if (static_cast<int>(open.size()) + enclosing_dots + key_dots + 1 > kMaxTomlNesting)
      throw InputError(origin + ": nested deeper than " + std::to_string(kMaxTomlNesting) + " levels (line " +
                       std::to_string(line) +
                       "): tables, dotted keys, arrays and inline tables add up; cipg files need only a few");
  };
  const size_t n = text.size();
  for (size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (open.empty() || open.back().bracket == '[') {
        if (open.empty()) in_key = true;
        key_dots = 0;
      }
    } else if (c == '#') {
      while (i + 1 < n && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool multi = i + 2 < n && text[i + 1] == c && text[i + 2] == c;
      const bool escapes = c == '"';
      i += multi ? 3 : 1;
      for (; i < n; ++i) {
        if (text[i] == '\n') ++line;
        if (escapes && text[i] == '\\') {
          if (i + 1 < n && text[i + 1] == '\n') ++line;
          ++i;
        } else if (text[i] == c && (!multi || (i + 2 < n && text[i + 1] == c && text[i + 2] == c))) {
          if (multi) i += 2;
          while (multi && i + 1 < n && text[i + 1] == c) ++i;  // up to two quotes may end the content
          break;
        } else if (!multi && text[i] == '\n') {
          break;  // an unterminated string: the parser reports it
        }
      }
    } else if (c == '[' || c == '{') {
      open.push_back({c, key_dots});
      enclosing_dots += key_dots;
      key_dots = 0;
      // a '[' while reading a key opens a table header ([a.b] or [[a.b]]) and the key goes on; an
      // inline table starts a key; any other '[' is an array value
      in_key = in_key || c == '{';
      check();
    } else if (c == ']' || c == '}') {
      if (!open.empty()) {
        key_dots = open.back().key_dots;
        enclosing_dots -= key_dots;
        open.pop_back();
      }
      in_key = false;
    } else if (c == '=') {
      in_key = false;
    } else if (c == ',') {
      in_key = !open.empty() && open.back().bracket == '{';
      if (in_key) key_dots = 0;
    } else if (c == '.' && in_key) {
      ++key_dots;
      check();
    }
  }
}

/// Parses `text`; throws InputError "<origin>: not valid TOML: <what> (line N)" on a syntax error,
/// and an InputError naming `origin` for text larger than kMaxTomlBytes or nested deeper than
/// kMaxTomlNesting (checked before parsing: toml++ recurses per level).
inline toml::table parse_toml_text(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxTomlBytes)
    throw InputError(origin + ": " + std::to_string(text.size()) + " bytes, larger than the 16 MiB limit for TOML input");
  check_toml_nesting(text, origin);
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
/// these. `unsigned64` (a seed) also takes a string, the form config files use for values >= 2^63
/// (its parameter then checks the digits). Arrays, tables and dates never fit. A float that is not
/// finite is kNotFinite, with its text (callers decide whether that is an error); the message is
/// the caller's.
inline TomlParamText toml_param_text(const toml::node& node, std::optional<ParamSpec::Kind> kind,
                                     bool unsigned64 = false) {
  using Fit = TomlParamText::Fit;
  using Kind = ParamSpec::Kind;
  if (auto s = node.as_string()) {
    if (!kind || *kind == Kind::kChoice || (unsigned64 && *kind == Kind::kInteger)) return {Fit::kOk, s->get()};
  } else if (auto b = node.as_boolean()) {
    if (!kind || *kind == Kind::kBoolean) return {Fit::kOk, b->get() ? "true" : "false"};
  } else if (!kind || *kind == Kind::kReal || *kind == Kind::kInteger) {
    if (auto i = node.as_integer()) return {Fit::kOk, std::to_string(i->get())};
    if (auto f = node.as_floating_point())
      return {std::isfinite(f->get()) ? Fit::kOk : Fit::kNotFinite, format_double(f->get())};
  }
  return {};
}

/// A parameter value as a TOML value that toml_param_text reads back to the same text: a choice
/// as a string (escaped), an unsigned64 >= 2^63 as a string (TOML integers stop at 2^63 - 1), a
/// real whose text reads as a TOML integer it is not (-0, or beyond int64) with ".0", anything
/// else as it is.
inline std::string toml_param_value(const std::string& text, const ParamSpec& spec) {
  auto quoted = [](const std::string& s) {
    std::string out = "\"";
    for (const char ch : s) {
      const auto u = static_cast<unsigned char>(ch);
      if (ch == '"' || ch == '\\') {
        out += '\\';
        out += ch;
      } else if (u < 0x20 || u == 0x7f) {
        static const char* hex = "0123456789ABCDEF";
        out += "\\u00";
        out += hex[u >> 4];
        out += hex[u & 15];
      } else {
        out += ch;
      }
    }
    return out + "\"";
  };
  if (spec.kind == ParamSpec::Kind::kChoice) return quoted(text);
  if (spec.unsigned64) {
    // 2^63 = 9223372036854775808 has 19 digits; more digits, or 19 that compare above int64's max
    const bool wide = text.size() > 19 || (text.size() == 19 && text > "9223372036854775807");
    return wide ? quoted(text) : text;
  }
  if (spec.kind == ParamSpec::Kind::kReal && text.find_first_of(".eEin") == std::string::npos) {
    // integer-looking: a TOML integer unless it is -0 (whose sign an integer loses) or beyond int64
    const size_t digits = text.size() - (text[0] == '-' ? 1 : 0);
    if (text == "-0" || digits >= 19) return text + ".0";
  }
  return text;
}

}  // namespace cipg
