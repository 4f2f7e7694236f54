#pragma once
// TOML text to a table, with a syntax error turned into an InputError naming the origin and line.
// Internal to experiments/ (the .cc files that read configuration and sweep files).

#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "core/error.h"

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

}  // namespace cipg
