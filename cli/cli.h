#pragma once
// The `cipg` command line as a library (CMake target cipg::cli): a program that registers its own
// environments, tasks, algorithms or policy kinds and then hands over to every subcommand of `cipg`
// (docs/extending.md).

namespace cipg::cli {

/// Runs the `cipg` command line on `argv` (argv[0] is the program name) and returns the process
/// exit code: 0 on success, 2 on bad input, 1 when the machine failed (a full disk). Registers the
/// physics backends (Bullet, Box2D) first; everything registered before the call is seen too.
int main(int argc, char** argv);

}  // namespace cipg::cli
