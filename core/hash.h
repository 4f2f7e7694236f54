#pragma once
// The one text hash of the suite (FNV-1a, 64 bit): seeds derived from names, file fingerprints.

#include <cstdint>
#include <string_view>

namespace cipg {

/// FNV-1a of `text`, continuing from `h` (the offset basis by default).
constexpr uint64_t fnv1a(std::string_view text, uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace cipg
