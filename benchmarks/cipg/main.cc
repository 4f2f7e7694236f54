// The `cipg` executable: the command-line surface of the suite. This is the only file that
// includes CLI11; each subcommand fills a plain option struct and calls its run_* function.

#include <CLI/CLI.hpp>

#include <iostream>

#include "benchmarks/cipg/commands.h"
#include "core/error.h"

namespace {

void add_envs(CLI::App& app, cipg::cli::EnvsOptions& o) {
  auto* cmd = app.add_subcommand("envs", "List environments, their backends and parameters with defaults");
  cmd->add_option("--env", o.env, "Only this environment");
  cmd->add_flag("--markdown", o.markdown, "Print Markdown tables");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_envs(o)}; });
}

void add_rollout(CLI::App& app, cipg::cli::RolloutOptions& o) {
  auto* cmd = app.add_subcommand("rollout", "Run one episode and write its trajectory as CSV");
  cmd->add_option("--env", o.env, "Environment id (see `cipg envs`)")->required();
  cmd->add_option("--backend", o.backend, "Backend: analytic, bullet (pendulum), box2d (mountain_car)");
  cmd->add_option("-p,--param", o.params, "Environment parameter key=value (repeatable)");
  cmd->add_option("--state", o.state, "Start state v1,v2,... (default: a seeded random start state)");
  cmd->add_option("--actions", o.actions, "Action sequence: indices or names, 'a*k' repeats (e.g. 2*10,0*5)");
  cmd->add_option("--policy", o.policy, "Policy file written by `cipg run` or `cipg reproduce`");
  cmd->add_flag("--greedy", o.greedy, "Take the most probable action of the policy");
  cmd->add_option("--seed", o.seed, "Seed of the environment RNG (start state, noise)");
  cmd->add_option("--noise", o.noise, "Dynamics noise on or off (true/false)");
  cmd->add_option("--max-steps", o.max_steps, "Step limit (default: the environment's)");
  cmd->add_option("-o,--out", o.out, "Output CSV file, '-' for standard output");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_rollout(o)}; });
}

void add_render(CLI::App& app, cipg::cli::RenderOptions& o) {
  auto* cmd = app.add_subcommand("render", "Render evaluation episodes off-screen to a video (.mp4, .gif) or PNG frames");
  cmd->add_option("--env", o.env, "Environment id (see `cipg envs`)")->required();
  cmd->add_option("--backend", o.backend, "Backend: analytic, bullet (pendulum), box2d (mountain_car)");
  cmd->add_option("-p,--param", o.params, "Environment parameter key=value (repeatable)");
  cmd->add_option("--state", o.state, "Start state of every episode v1,v2,... (default: seeded random starts)");
  cmd->add_option("--actions", o.actions, "Action sequence replayed in every episode (e.g. 2*10,0*5)");
  cmd->add_option("--policy", o.policy, "Policy file written by `cipg run` (not supported yet)");
  cmd->add_flag("--greedy", o.greedy, "Take the most probable action of the policy");
  cmd->add_option("--seed", o.seed, "Seed of the environment RNG (start states, noise)");
  cmd->add_option("--noise", o.noise, "Dynamics noise on or off (true/false)");
  cmd->add_option("--episodes", o.episodes, "Number of episodes, drawn one after the other (1-1000)");
  cmd->add_option("--max-steps", o.max_steps, "Step limit per episode (default: the environment's)");
  cmd->add_option("--width", o.width, "Frame width in pixels (16-8192; even for .mp4)");
  cmd->add_option("--height", o.height, "Frame height in pixels (16-8192; even for .mp4)");
  cmd->add_option("--fps", o.fps, "Frames per second of the video (1-240; GIF 1-50)");
  cmd->add_option("--preset", o.preset, "x264 speed preset for .mp4: ultrafast (default), superfast, veryfast, ...");
  cmd->add_option("--crf", o.crf, "x264 constant rate factor for .mp4, 0-51 (default 20; lower is better)");
  cmd->add_option("--overlay", o.overlay, "Draw the environment, episode, step and return text (true/false)");
  cmd->add_option("-o,--out", o.out, "Output: file.mp4, file.gif, a PNG pattern frames/step_%05d.png, or a folder")
      ->required();
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_render(o)}; });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cipg: critic-iteration policy gradient benchmark suite (Li & Li, TNNLS)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cipg 0.1.0");
  cipg::cli::EnvsOptions envs;
  cipg::cli::RolloutOptions rollout;
  cipg::cli::RenderOptions render;
  add_envs(app, envs);
  add_rollout(app, rollout);
  add_render(app, render);
  if (argc > 1 && argv[1][0] != '-') {
    std::string valid;
    bool known = false;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      valid += (valid.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      std::cerr << "cipg: error: unknown command '" << argv[1] << "'; valid commands: " << valid << '\n';
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const cipg::cli::RunResult& r) {
    return r.exit_code;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "cipg: error: " << e.what() << "\nRun with --help for usage.\n";
    return 2;
  } catch (const cipg::InputError& e) {
    std::cerr << "cipg: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cipg: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
