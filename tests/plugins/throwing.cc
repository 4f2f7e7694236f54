// A plug-in whose registration throws (test_plugins.cc): cipg reports the text and exits 2.
#include <stdexcept>

#include "cli/plugin.h"

namespace {
void fail() { throw std::runtime_error("the registration failed on purpose"); }
}  // namespace

CIPG_PLUGIN(fail)
