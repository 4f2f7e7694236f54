#pragma once
// Plug-ins of the `cipg` command line (docs/extending.md): a shared library that registers
// environments, tasks, algorithms and policy kinds, loaded by `cipg --plugin path/libmine.so ...`
// (or the colon-separated list in CIPG_PLUGINS) before any subcommand runs, so that every
// subcommand (run, sweep, render, rollout, envs, algorithms, compare, ...) sees what it registered.
//
//   #include <cipg/cli/plugin.h>
//   static void register_mine() {            // throws on failure (a duplicate name, say)
//     cipg::register_environment(...);
//     cipg::register_task(...);
//     cipg::register_algorithm(...);
//   }
//   CIPG_PLUGIN(register_mine)
//
// CIPG_PLUGIN defines the plug-in's two C entry points: the data symbol `cipg_plugin` (what it was
// built against) and the function `int cipg_register(const cipg_plugin_context*)` (calls the
// function; an exception becomes an error text, never a crash). cipg reads `cipg_plugin` first and
// refuses (exit 2, naming both sides) a plug-in built against another cipg version, another set of
// cipg headers, or with an ABI-relevant flag that differs (the C++ library ABI, Eigen's alignment).
// The plug-in links no cipg library: it is built against the installed headers (CMake target
// cipg::plugin) and its references to cipg resolve against the `cipg` executable, which exports
// its symbols.

#include <cstddef>
#include <cstring>
#include <exception>

#include <Eigen/Core>

#include "cli/plugin_abi.h"  // generated: CIPG_PLUGIN_VERSION, CIPG_PLUGIN_HEADERS

/// The layout of cipg_plugin_info and cipg_plugin_context; changes only with them.
#define CIPG_PLUGIN_ABI 1

#define CIPG_PLUGIN_STRING_(x) #x
#define CIPG_PLUGIN_STRING(x) CIPG_PLUGIN_STRING_(x)
/// The flags that must agree between cipg and a plug-in, as the compiler sees them where this
/// header is included: the C++ library ABI and Eigen's largest alignment (the instruction set).
#define CIPG_PLUGIN_BUILD                                                     \
  "gxx-abi " CIPG_PLUGIN_STRING(__GXX_ABI_VERSION) ", cxx11-abi " CIPG_PLUGIN_STRING( \
      _GLIBCXX_USE_CXX11_ABI) ", eigen-align " CIPG_PLUGIN_STRING(EIGEN_MAX_ALIGN_BYTES)

extern "C" {
/// What a plug-in was built against (its data symbol `cipg_plugin`).
struct cipg_plugin_info {
  int abi;                ///< CIPG_PLUGIN_ABI
  const char* version;    ///< cipg's version, e.g. "0.1.0"
  const char* headers;    ///< digest of cipg's public headers
  const char* build;      ///< CIPG_PLUGIN_BUILD where the plug-in was compiled
};
/// What cipg passes to `cipg_register`.
struct cipg_plugin_context {
  int abi;                ///< CIPG_PLUGIN_ABI of the executable
  const char* version;    ///< the executable's cipg version
  char* error;            ///< where the plug-in writes why registration failed (NUL-terminated)
  size_t error_size;      ///< bytes at `error`
};
}

namespace cipg::plugin_detail {

/// Calls `function`; an exception's text goes to context->error and the result is 1 (0 on success).
inline int call(void (*function)(), const cipg_plugin_context* context) noexcept {
  auto report = [context](const char* text) {
    if (context && context->error && context->error_size > 0) {
      std::strncpy(context->error, text, context->error_size - 1);
      context->error[context->error_size - 1] = '\0';
    }
  };
  try {
    function();
    return 0;
  } catch (const std::exception& e) {
    report(e.what());
  } catch (...) {
    report("an exception that is not a std::exception");
  }
  return 1;
}

}  // namespace cipg::plugin_detail

/// Defines the plug-in's entry points around `function` (a `void function()` that registers).
#define CIPG_PLUGIN(function)                                                                              \
  extern "C" __attribute__((visibility("default"))) const cipg_plugin_info cipg_plugin = {                  \
      CIPG_PLUGIN_ABI, CIPG_PLUGIN_VERSION, CIPG_PLUGIN_HEADERS, CIPG_PLUGIN_BUILD};                        \
  extern "C" __attribute__((visibility("default"))) int cipg_register(const cipg_plugin_context* context) { \
    return ::cipg::plugin_detail::call(function, context);                                                  \
  }
