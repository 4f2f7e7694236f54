// Records one episode of the Bullet pendulum (a cart-pole) as an H.264 MP4 (or a GIF, or PNG
// frames: the output's extension decides), off-screen with OSMesa. Components: envs_bullet, render.
//   record_video [out.mp4]
#include <cipg/envs/bullet/registry.h>
#include <cipg/envs/registry.h>
#include <cipg/render/episodes.h>
#include <cipg/render/output.h>
#include <cipg/render/renderer.h>

#include <cstdio>
#include <span>
#include <string>

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "episode.mp4";
  cipg::register_bullet_environments();
  auto env = cipg::make_environment("pendulum", "bullet");

  const int width = 320, height = 240;
  cipg::Renderer renderer(width, height);
  auto sink = cipg::open_frame_sink(out, width, height);

  cipg::EpisodeRenderOptions options;
  options.episodes = 1;
  options.max_steps = 100;
  options.seed = 1;
  options.environment_label = "pendulum / bullet";
  options.algorithm_label = "push against the lean";
  // A hand-written policy: push the cart the way the pole leans (observation: theta, theta_dot).
  auto policy = [](std::span<const double> obs, int) { return obs[0] + 0.3 * obs[1] > 0 ? 2 : 0; };
  cipg::render_episodes(*env, policy, options, renderer, *sink);
  sink->finish();
  std::printf("wrote %s (%d frames)\n", out.c_str(), sink->frames());
  return 0;
}
