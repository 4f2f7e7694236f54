#pragma once
// The subcommands of the `cipg` executable: plain option structs filled by main.cc (the only file
// that includes CLI11) and the functions that run them. Each returns the process exit code.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"

namespace cipg::cli {

/// Parses repeated "key=value" options into a map; throws InputError on a malformed item.
ParamMap parse_assignments(const std::vector<std::string>& items, const std::string& option);

/// Builds environment `env` on `backend` from "key=value" parameters (`--param`), with the
/// registry's noise-off values applied when `noise` is false.
std::unique_ptr<Environment> make_cli_environment(const std::string& env, const std::string& backend,
                                                  const std::vector<std::string>& params, bool noise);

/// `cipg envs`: lists environments, backends and parameters with defaults.
struct EnvsOptions {
  std::string env;  ///< only this environment, if set
  bool markdown = false;
};
int run_envs(const EnvsOptions& o);

/// `cipg algorithms`: lists algorithms and their own parameters with defaults, and the task
/// protocol's parameters every algorithm receives.
struct AlgorithmsOptions {
  std::string algorithm;  ///< only this algorithm, if set
  bool markdown = false;
};
int run_algorithms(const AlgorithmsOptions& o);

/// `cipg compare DIR...`: result folders of one task side by side (experiments/compare.h).
struct CompareCliOptions {
  std::vector<std::string> dirs;  ///< result folders
  std::string out;                ///< output folder (default results/compare-<time>)
  std::string metric;             ///< the metric of the final table, improvement and profile ("" = the task's)
  bool figures = true;
};
int run_compare(const CompareCliOptions& o);

/// `cipg rollout`: one episode to a CSV trajectory.
struct RolloutOptions {
  std::string env;
  std::string backend = "analytic";
  std::vector<std::string> params;  ///< key=value environment parameters
  std::string state;                ///< start state "v1,v2,..."; empty = seeded random start
  std::string actions;              ///< scripted action sequence
  std::string policy;               ///< policy file written by `cipg run`
  bool greedy = false;              ///< greedy instead of stochastic policy actions
  unsigned long long seed = 0;
  bool noise = true;
  int max_steps = -1;  ///< default: the environment's max_episode_steps
  std::string out = "-";
};
int run_rollout(const RolloutOptions& o);

/// `cipg run`: one experiment (an algorithm on an environment, over runs) into an output folder.
struct RunOptions {
  std::string config;                 ///< TOML configuration file
  std::string env, backend, algorithm;
  std::vector<std::string> env_params;  ///< key=value
  std::vector<std::string> params;      ///< key=value experiment parameters
  int runs = -1, iterations = -1;  ///< -1: not given
  std::string seed;                ///< empty: not given; validated as the `seed` parameter
  int threads = 0;
  std::string out;
  bool resume = false;
  bool force = false;  ///< start even when the budget estimate exceeds its bounds
  bool list_params = false;
  bool progress = true;
};
int run_run(const RunOptions& o);

/// `cipg figure NAME`: one of the paper's figures on its own (fig2).
struct FigureOptions {
  std::string name;
  std::vector<std::string> env_params;
  std::vector<std::string> params;
  int threads = 0;
  std::string out;
  bool progress = true;  ///< progress on stderr (--quiet turns it off)
};
int run_figure(const FigureOptions& o);

/// `cipg reproduce`: the paper's experimental section, figures, Table I and REPORT.md.
struct ReproduceCliOptions {
  std::string profile = "paper";
  std::string backend = "analytic";
  std::string out;
  int threads = 0;
  bool resume = false;
  bool force = false;  ///< start even when the budget estimate exceeds its bounds
  unsigned long long seed = 1;
  bool progress = true;
  bool videos = true;
  std::string command_line;
};
int run_reproduce(const ReproduceCliOptions& o);

/// `cipg sweep SPEC`: an experiment varied over grid values and random samples, on local threads,
/// over MPI ranks (under mpirun or srun) or as one deterministic shard.
struct SweepCliOptions {
  std::string spec;        ///< sweep file (TOML)
  std::string out;         ///< output folder
  bool resume = false;
  bool force = false;  ///< start even when the budget estimate exceeds its bounds
  int threads = -1;        ///< -1: all cores locally; under MPI the node's cores divided by its ranks
  std::string shard;       ///< "i/N": only the runs with global index mod N == i
  std::string mpi = "auto";  ///< auto (MPI when started by an MPI launcher), on, off
  bool figures = true;
  bool progress = true;
  bool list_cells = false;  ///< print the cells and exit
};
int run_sweep(const SweepCliOptions& o);

/// `cipg sweep merge OUT DIR...`: combines shard folders into one sweep folder.
struct SweepMergeOptions {
  std::string out;
  std::vector<std::string> parts;
  bool figures = true;
  bool progress = true;  ///< -q: accepted like every command's (merge shows no progress)
};
int run_sweep_merge(const SweepMergeOptions& o);

/// A fresh default output folder name: results/<what>-YYYYmmdd-HHMMSS.
std::string default_output_folder(const std::string& what);
/// `cipg render`: evaluation episodes drawn off-screen to a video (.mp4, .gif) or PNG frames.
struct RenderOptions {
  std::string env;
  std::string backend = "analytic";
  std::vector<std::string> params;  ///< key=value environment parameters
  std::string state;                ///< start state of every episode; empty = seeded random starts
  std::string actions;              ///< scripted action sequence, replayed in every episode
  std::string policy;               ///< policy file written by `cipg run` or `cipg reproduce`
  bool greedy = false;              ///< greedy instead of stochastic policy actions
  unsigned long long seed = 0;      ///< seed of the environment RNG (episode k continues its stream)
  bool noise = true;
  int episodes = 1;
  int max_steps = -1;  ///< per episode; default: the environment's max_episode_steps
  int width = 640, height = 480;  ///< frame size, pixels
  int fps = 30;                   ///< video frame rate
  std::string preset = "ultrafast";  ///< x264 preset (.mp4 only)
  int crf = 20;                      ///< x264 constant rate factor (.mp4 only)
  bool overlay = true;            ///< draw the environment/episode/step/return text
  std::string out;                ///< .mp4, .gif, a PNG pattern with %05d, or a folder
  int max_frames = -1;            ///< stop after this many frames; -1 = no limit
  bool yes = false;               ///< allow more than kPngFramesLimit PNG frames without max_frames
  bool progress = true;           ///< progress on stderr (--quiet turns it off)
};

/// Most PNG frames `cipg render` writes without --max-frames or --yes (one file each).
inline constexpr int kPngFramesLimit = 1000;
int run_render(const RenderOptions& o);

}  // namespace cipg::cli

namespace cipg::cli {
/// Thrown by a subcommand callback to carry its exit code out of CLI11's parse().
struct RunResult {
  int exit_code = 0;
};
}  // namespace cipg::cli
