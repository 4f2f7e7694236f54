// libFuzzer target: experiment configuration files (TOML). Any input either parses into a valid
// experiment or raises InputError; any other exception, crash or sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "experiments/results_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    cipg::ExperimentSpec spec = cipg::parse_experiment_config(text, "fuzz.toml");
    (void)cipg::experiment_config_toml(spec);
  } catch (const cipg::InputError&) {
  }
  return 0;
}
