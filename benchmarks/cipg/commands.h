#pragma once
// The subcommands of the `cipg` executable: plain option structs filled by main.cc (the only file
// that includes CLI11) and the functions that run them. Each returns the process exit code.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"

namespace cipg::cli {

/// Parses repeated "key=value" options into a map; throws InputError on a malformed item.
ParamMap parse_assignments(const std::vector<std::string>& items, const std::string& option);

/// `cipg envs`: lists environments, backends and parameters with defaults.
struct EnvsOptions {
  std::string env;  ///< only this environment, if set
  bool markdown = false;
};
int run_envs(const EnvsOptions& o);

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

/// `cipg render`: evaluation episodes drawn off-screen to a video (.mp4, .gif) or PNG frames.
struct RenderOptions {
  std::string env;
  std::string backend = "analytic";
  std::vector<std::string> params;  ///< key=value environment parameters
  std::string state;                ///< start state of every episode; empty = seeded random starts
  std::string actions;              ///< scripted action sequence, replayed in every episode
  std::string policy;               ///< policy file (not supported yet)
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
};
int run_render(const RenderOptions& o);

}  // namespace cipg::cli

namespace cipg::cli {
/// Thrown by a subcommand callback to carry its exit code out of CLI11's parse().
struct RunResult {
  int exit_code = 0;
};
}  // namespace cipg::cli
