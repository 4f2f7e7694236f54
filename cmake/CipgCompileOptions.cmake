# Warnings, determinism and sanitizer flags shared by every cipg target (through cipg_options).
add_library(cipg_options INTERFACE)
target_compile_options(cipg_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                              # identical rounding for a given binary: no fused multiply-add contraction
                                              -ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports a false -Wrestrict on `"literal" + std::string&&` at -O3 (GCC bug 105329)
  target_compile_options(cipg_options INTERFACE -Wno-restrict)
endif()
if(CIPG_NATIVE)
  # AVX2 + FMA (x86-64-v3) when the build machine has them: 1.5-2x on the critics' matrix updates.
  # Not -march=native: GCC 12 reports false maybe-uninitialized warnings in its AVX-512 headers.
  # Results are bit-identical for a given binary, not across instruction sets (docs/determinism.md).
  include(CheckCXXSourceRuns)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                        CIPG_HOST_HAS_AVX2_FMA)
  if(CIPG_HOST_HAS_AVX2_FMA)
    target_compile_options(cipg_options INTERFACE -march=x86-64-v3)
    target_compile_definitions(cipg_options INTERFACE CIPG_ISA_X86_64_V3=1)
  endif()
endif()
if(CIPG_WERROR)
  target_compile_options(cipg_options INTERFACE -Werror)
endif()
if(CIPG_SANITIZE)
  target_compile_options(cipg_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(cipg_options INTERFACE -fsanitize=address,undefined)
endif()
if(CIPG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CIPG_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset")
  endif()
  target_compile_options(cipg_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(cipg_options INTERFACE -fsanitize=address,undefined)
endif()
target_include_directories(cipg_options INTERFACE ${PROJECT_SOURCE_DIR})
