// The `cipg` executable: the command line of cli/ and nothing else.
#include "cli/cli.h"

int main(int argc, char** argv) { return cipg::cli::main(argc, argv); }
