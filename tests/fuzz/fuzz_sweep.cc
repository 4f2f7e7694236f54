// libFuzzer target: sweep files (TOML: a `cipg run` configuration plus [sweep.grid] and
// [sweep.random]). Any input either parses into a plan or raises InputError; any other
// exception, crash or sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "sweeps/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)cipg::parse_sweep(text, "fuzz-sweep.toml");
  } catch (const cipg::InputError&) {
  }
  return 0;
}
