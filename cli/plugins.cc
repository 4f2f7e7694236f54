#include "cli/plugins.h"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string_view>

#include "cli/plugin.h"
#include "core/error.h"

namespace cipg::cli {
namespace {

// "version 0.1.0, headers 1a2b..., gxx-abi 1017, ..." of one side
std::string describe(const cipg_plugin_info& info) {
  return std::string("cipg ") + info.version + " (plug-in ABI " + std::to_string(info.abi) + ", headers " +
         info.headers + ", " + info.build + ")";
}

}  // namespace

void load_plugin(const std::string& path) {
  static std::set<std::string> loaded;  // canonical paths (one process, one registration each)
  const std::string where = "plug-in '" + path + "'";
  std::error_code ec;
  const std::filesystem::path file(path);
  require_input(!path.empty(), "--plugin needs the path of a shared library (e.g. ./libmine.so)");
  require_input(std::filesystem::exists(file, ec), where + " does not exist");
  require_input(std::filesystem::is_regular_file(file, ec), where + " is not a file");
  const std::string canonical = std::filesystem::canonical(file, ec).string();
  if (!ec && loaded.count(canonical)) return;
  // a path with a slash: dlopen opens exactly this file instead of searching the library path
  const std::string open_path = path.find('/') == std::string::npos ? "./" + path : path;
  void* handle = dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* error = dlerror();
    throw InputError(where + " cannot be loaded: " + (error ? error : "unknown error") +
                     " (a symbol it needs is missing when it was built against another cipg; rebuild it against "
                     "this one)");
  }
  const auto* info = static_cast<const cipg_plugin_info*>(dlsym(handle, "cipg_plugin"));
  using RegisterFunction = int (*)(const cipg_plugin_context*);
  const auto registration = reinterpret_cast<RegisterFunction>(dlsym(handle, "cipg_register"));
  if (!info || !registration)
    throw InputError(where + " is not a cipg plug-in: it lacks the entry point " +
                     std::string(!info ? "'cipg_plugin'" : "'cipg_register'") +
                     " (end its registration file with CIPG_PLUGIN(your_function), cli/plugin.h)");
  static const cipg_plugin_info self = {CIPG_PLUGIN_ABI, CIPG_PLUGIN_VERSION, CIPG_PLUGIN_HEADERS, CIPG_PLUGIN_BUILD};
  if (info->abi != self.abi)
    throw InputError(where + " uses plug-in ABI " + std::to_string(info->abi) + "; this cipg uses " +
                     std::to_string(self.abi) + "; rebuild it against this cipg");
  const bool same = info->version && info->headers && info->build && std::strcmp(info->version, self.version) == 0 &&
                    std::strcmp(info->headers, self.headers) == 0 && std::strcmp(info->build, self.build) == 0;
  if (!same)
    throw InputError(where + " was built against " + (info->version && info->headers && info->build ? describe(*info) : "an unknown cipg") +
                     "; this executable is " + describe(self) + "; rebuild the plug-in against this cipg's installed package");
  char error[1024] = "";
  const cipg_plugin_context context = {CIPG_PLUGIN_ABI, CIPG_PLUGIN_VERSION, error, sizeof error};
  loaded.insert(canonical);  // a failed registration is not retried (it may have registered part)
  if (registration(&context) != 0)
    throw InputError(where + ": registration failed: " + (error[0] ? error : "no reason given"));
}

std::vector<std::string> take_plugin_options(int& argc, char** argv) {
  std::vector<std::string> paths;
  if (const char* list = std::getenv("CIPG_PLUGINS")) {
    std::string_view rest(list);
    while (!rest.empty()) {
      const size_t colon = rest.find(':');
      const std::string_view item = rest.substr(0, colon);
      if (!item.empty()) paths.emplace_back(item);
      rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    }
  }
  int out = 1;
  int i = 1;
  for (; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (arg == "--plugin") {
      require_input(i + 1 < argc && argv[i + 1][0] != '\0',
                    "--plugin needs the path of a shared library (e.g. cipg --plugin ./libmine.so run ...)");
      paths.emplace_back(argv[++i]);
    } else if (arg.rfind("--plugin=", 0) == 0) {
      paths.emplace_back(arg.substr(9));
      require_input(!paths.back().empty(), "--plugin= needs the path of a shared library");
    } else {
      break;  // the subcommand (or another option) starts the rest
    }
  }
  for (; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    require_input(arg != "--plugin" && arg.rfind("--plugin=", 0) != 0,
                  "--plugin goes before the subcommand: cipg --plugin PATH <subcommand> ...");
    argv[out++] = argv[i];
  }
  argc = out;
  argv[argc] = nullptr;
  return paths;
}

}  // namespace cipg::cli
