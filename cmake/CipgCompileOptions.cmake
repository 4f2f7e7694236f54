# Warnings, determinism and sanitizer flags of cipg's own targets. Every cipg target links
# cipg_options PRIVATE (libraries as $<BUILD_INTERFACE:cipg_options>), so none of these flags
# reaches a program that uses the installed libraries (docs/library.md).
add_library(cipg_options INTERFACE)
target_compile_options(cipg_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                              # The determinism promise (docs/determinism.md): identical rounding for
                                              # a given binary, no fused multiply-add contraction. PRIVATE like the
                                              # rest: every floating-point routine of the libraries is compiled here,
                                              # in their .cc files; the few inline header functions compiled in a user's
                                              # program follow the user's flags (cipg::strict_fp gives them this one).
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
    # The one flag the installed package passes on (cipg::core's INTERFACE_COMPILE_OPTIONS, the
    # install interface only): Eigen's ABI depends on the instruction set (with AVX its objects are
    # 32-byte aligned), so a program that shares Eigen objects with these libraries must be compiled
    # for the same one; without it, a consumer built for plain x86-64 frees a 32-byte-aligned
    # allocation as a 16-byte one (docs/library.md). Consumers therefore need an x86-64-v3 CPU too.
    set(CIPG_CONSUMER_ISA_FLAGS -march=x86-64-v3)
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

# Opt-in for library users who want cipg's floating-point contract in their own code (installed
# and exported as cipg::strict_fp; nothing links it by default).
add_library(cipg_strict_fp INTERFACE)
target_compile_options(cipg_strict_fp INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
set_target_properties(cipg_strict_fp PROPERTIES EXPORT_NAME strict_fp)
add_library(cipg::strict_fp ALIAS cipg_strict_fp)
