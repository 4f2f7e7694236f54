#pragma once
// Where the tests find the cipg executable and the source tree. The paths are compiled into one
// generated source per build (tests/CMakeLists.txt), not into every test file as definitions, so
// that test objects do not depend on the build's location (a compiler cache shares them between
// checkouts). Every test file gets this header through the compiler's -include option.

/// Absolute path of the cipg executable of this build.
const char* cipg_test_executable();
/// Absolute path of the source tree this build was configured from.
const char* cipg_test_source_dir();

#define CIPG_EXE cipg_test_executable()
#define CIPG_SOURCE_DIR cipg_test_source_dir()
