// A plug-in as one built against another cipg would be (test_plugins.cc): its cipg_plugin names
// version 0.0.1 and other headers, so cipg refuses it (exit 2) before calling cipg_register.
#include <cstdlib>

#include "cli/plugin.h"

extern "C" __attribute__((visibility("default"))) const cipg_plugin_info cipg_plugin = {
    CIPG_PLUGIN_ABI, "0.0.1", "0000000000000000", CIPG_PLUGIN_BUILD};
extern "C" __attribute__((visibility("default"))) int cipg_register(const cipg_plugin_context*) {
  std::abort();  // never reached: the version check comes first
}
