#pragma once
// Evaluation episodes of an environment drawn frame by frame into a FrameSink: the loop shared by
// `cipg render` and the videos of `cipg reproduce`. It sees the environment only through the
// Environment interface and its Scene description.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "envs/environment.h"
#include "render/output.h"
#include "render/renderer.h"

namespace cipg {

/// How to draw the episodes.
struct EpisodeRenderOptions {
  int episodes = 1;
  int max_steps = -1;                  ///< per episode; -1 = the environment's limit
  unsigned long long seed = 0;         ///< environment RNG seed of the first episode
  std::vector<double> start_state;     ///< every episode's start; empty = the environment's random starts
  bool overlay = true;
  std::string environment_label;       ///< overlay line, e.g. "pendulum / bullet"
  std::string algorithm_label;         ///< overlay line, e.g. "cipg-rrc, run 0"
  int iteration = -1;                  ///< overlay: the policy's iteration; < 0 = none
};

/// Draws episodes with actions from `actions(obs, step)` until each ends or reaches its limit,
/// writing one frame per state; stops early (returning false) when `keep_going()` turns false.
bool render_episodes(Environment& env, const std::function<int(std::span<const double>, int)>& actions,
                     const EpisodeRenderOptions& options, Renderer& renderer, FrameSink& sink,
                     const std::function<bool()>& keep_going = {});

}  // namespace cipg
