#pragma once
// Counts every heap allocation of the process (malloc, calloc, realloc, aligned allocations; C++
// operator new and the engines' allocators all end in these) by interposing glibc's allocator
// entry points in the test executable that links alloc_counter.cc. Unavailable (and the test should
// skip) under AddressSanitizer, which owns those entry points itself.

namespace cipg::testing {

/// True when allocations are being counted in this build.
bool allocation_counting_available();
/// Number of allocations made so far by any code in the process.
long allocation_count();

}  // namespace cipg::testing
