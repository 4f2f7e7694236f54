// A plug-in that registers a name cipg already has (test_plugins.cc): a clear error, exit 2.
#include "algorithms/algorithm.h"
#include "cli/plugin.h"

namespace {
void register_again() { cipg::register_algorithm(cipg::find_algorithm("cipg-rrc")); }
}  // namespace

CIPG_PLUGIN(register_again)
