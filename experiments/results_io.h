#pragma once
// The result files of an experiment, one header per format: per-run JSON records (exact, for
// --resume), the tidy CSV tables users read, the resolved configuration as TOML, and policy files.
// An umbrella for the files that use several of them.

#include "experiments/config_file.h"
#include "experiments/policy_file.h"
#include "experiments/run_records.h"
#include "experiments/tables.h"
