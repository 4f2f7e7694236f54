#pragma once
// Loading plug-ins into the command line (internal; the plug-in side is cli/plugin.h).

#include <string>
#include <vector>

namespace cipg::cli {

/// Loads the plug-in at `path` and calls its registration: the library is opened (RTLD_NOW, so an
/// unresolved symbol fails here), its `cipg_plugin` info is checked against this executable's
/// (ABI, version, headers, build flags), then `cipg_register` is called. A missing file, a library
/// that is not a cipg plug-in, a mismatch, or a failed registration (an exception, a duplicate
/// name) is an InputError naming the plug-in and what is wrong. A plug-in loaded once (the same
/// file) is not loaded again. Plug-ins are never unloaded (the registries hold their code).
void load_plugin(const std::string& path);

/// Removes the leading `--plugin PATH` / `--plugin=PATH` options (before the subcommand) from
/// argv, updating argc, and returns the paths after those of the CIPG_PLUGINS environment variable
/// (a colon-separated list; empty items are skipped). Throws InputError on `--plugin` without a path.
std::vector<std::string> take_plugin_options(int& argc, char** argv);

}  // namespace cipg::cli
