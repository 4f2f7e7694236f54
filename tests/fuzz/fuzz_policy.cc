// libFuzzer target: policy files (JSON with an embedded TOML configuration).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "experiments/results_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cipg::PolicyFile p = cipg::parse_policy_text(text, "fuzz.json");
    for (const auto& [name, a] : p.policy.arrays)
      if (a.rows() <= 0 || a.cols() <= 0) __builtin_trap();
  } catch (const cipg::InputError&) {
  }
  return 0;
}
