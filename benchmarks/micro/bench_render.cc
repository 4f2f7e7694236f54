// Off-screen rendering throughput at 640x480: draw + read-back only, and draw + encode (H.264, GIF,
// PNG). Scenes are described up front (a random-action trajectory per environment), so the
// numbers are the renderer's and the encoder's, not the environment's.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "envs/registry.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/video.h"

namespace cipg {
namespace {

constexpr int kWidth = 640, kHeight = 480;

// 120 consecutive scenes of `id` under uniformly random actions (episodes restart when they end).
std::vector<Scene> trajectory_scenes(const std::string& id) {
  auto env = make_environment(id, "analytic");
  std::vector<double> obs(static_cast<size_t>(env->spec().observation.dim()));
  env->reset(7, obs);
  Rng rng(8);
  std::vector<Scene> scenes(120);
  for (Scene& s : scenes) {
    if (env->step(rng.uniform_int(env->spec().num_actions()), obs).done()) env->reset(obs);
    env->describe(s);
  }
  return scenes;
}

// The overlay of a policy's video: identity, episode line and the return plot of `returns`
// (the first `step` + 1 entries are shown).
Overlay bench_overlay(const std::string& id, const std::vector<double>& returns = {}) {
  Overlay o;
  o.environment = id + " / analytic";
  o.algorithm = "cipg-rrc (greedy), run 0";
  o.iteration = 30;
  o.episode = 1;
  o.step = 0;
  o.episode_return = 0;
  if (!returns.empty()) o.returns = std::span<const double>(returns).first(1);
  return o;
}

// A return history of one step per scene: -1 per step (the car's reward), as the recorder keeps it.
std::vector<double> bench_returns(size_t steps) {
  std::vector<double> r(steps + 1);
  for (size_t k = 0; k < r.size(); ++k) r[k] = -static_cast<double>(k);
  return r;
}

// Sets the overlay's fields for frame i of the trajectory (step count, return, plot).
void advance_overlay(Overlay& o, const std::vector<double>& returns, size_t i) {
  o.step = static_cast<int>(i);
  if (returns.empty()) return;
  const size_t k = i % (returns.size() - 1);
  o.returns = std::span<const double>(returns).first(k + 1);
  o.episode_return = returns[k];
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cipg_bench_" + std::to_string(::getpid()) + "_" + name);
}

void BM_Render_Draw(benchmark::State& state, std::string id) {
  const auto scenes = trajectory_scenes(id);
  RendererOptions options;
  options.samples = static_cast<int>(state.range(0));
  Renderer renderer(kWidth, kHeight, options);
  const auto returns = bench_returns(scenes.size());
  Overlay overlay = bench_overlay(id, returns);
  std::vector<uint8_t> rgb(static_cast<size_t>(kWidth) * kHeight * 3);
  size_t i = 0;
  for (auto _ : state) {
    advance_overlay(overlay, returns, i);
    renderer.draw(scenes[i++ % scenes.size()], overlay, rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The cost of the frame text: the same frames (overlay and plot) with DejaVu Sans (font = 1) or the
// built-in stroke font (font = 0), and with no overlay at all (font = -1).
void BM_Render_DrawText(benchmark::State& state, std::string id) {
  const auto scenes = trajectory_scenes(id);
  RendererOptions options;
  options.stroke_font = state.range(0) == 0;
  Renderer renderer(kWidth, kHeight, options);
  const auto returns = bench_returns(scenes.size());
  Overlay overlay = state.range(0) < 0 ? Overlay{} : bench_overlay(id, returns);
  std::vector<uint8_t> rgb(static_cast<size_t>(kWidth) * kHeight * 3);
  size_t i = 0;
  for (auto _ : state) {
    if (state.range(0) >= 0) advance_overlay(overlay, returns, i);
    renderer.draw(scenes[i++ % scenes.size()], overlay, rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Draw + encode into a video; the encoder's delayed frames are flushed after the timed loop.
void BM_Render_DrawEncode(benchmark::State& state, std::string id, std::string ext, std::string preset) {
  const auto scenes = trajectory_scenes(id);
  Renderer renderer(kWidth, kHeight);
  const auto returns = bench_returns(scenes.size());
  Overlay overlay = bench_overlay(id, returns);
  std::vector<uint8_t> rgb(static_cast<size_t>(kWidth) * kHeight * 3);
  const auto path = temp_path(id + ext);
  VideoOptions options;
  options.preset = preset;
  {
    VideoWriter writer(path, kWidth, kHeight, options);
    size_t i = 0;
    for (auto _ : state) {
      advance_overlay(overlay, returns, i);
      renderer.draw(scenes[i++ % scenes.size()], overlay, rgb);
      writer.write(rgb);
    }
    writer.finish();
    state.counters["kB/frame"] =
        static_cast<double>(std::filesystem::file_size(path)) / 1e3 / static_cast<double>(state.iterations());
  }
  std::filesystem::remove(path);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Encode only (a fixed rendered frame sequence), to split render + encode time.
void BM_Render_EncodeOnly(benchmark::State& state, std::string id, std::string ext, std::string preset) {
  const auto scenes = trajectory_scenes(id);
  Renderer renderer(kWidth, kHeight);
  const Overlay overlay = bench_overlay(id);
  std::vector<std::vector<uint8_t>> frames;
  for (size_t k = 0; k < 30; ++k) {
    const auto rgb = renderer.draw(scenes[k], overlay);
    frames.emplace_back(rgb.begin(), rgb.end());
  }
  const auto path = temp_path("enc_" + id + ext);
  VideoOptions options;
  options.preset = preset;
  {
    VideoWriter writer(path, kWidth, kHeight, options);
    size_t i = 0;
    for (auto _ : state) writer.write(frames[i++ % frames.size()]);
    writer.finish();
    state.counters["kB/frame"] =
        static_cast<double>(std::filesystem::file_size(path)) / 1e3 / static_cast<double>(state.iterations());
  }
  std::filesystem::remove(path);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Render_DrawPng(benchmark::State& state, std::string id) {
  const auto scenes = trajectory_scenes(id);
  Renderer renderer(kWidth, kHeight);
  Overlay overlay = bench_overlay(id);
  std::vector<uint8_t> rgb(static_cast<size_t>(kWidth) * kHeight * 3);
  PngEncoder png(state.range(0) != 0);
  const auto path = temp_path(id + ".png");
  size_t i = 0;
  for (auto _ : state) {
    renderer.draw(scenes[i++ % scenes.size()], overlay, rgb);
    png.write(path, rgb, kWidth, kHeight);
  }
  std::filesystem::remove(path);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const bool registered = [] {
  for (const std::string id : {"chain", "pendulum", "mountain_car"}) {
    benchmark::RegisterBenchmark(("BM_Render_Draw/" + id).c_str(), BM_Render_Draw, id)
        ->ArgName("samples")
        ->Arg(1)
        ->Arg(2)
        ->Arg(4)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Render_DrawText/" + id).c_str(), BM_Render_DrawText, id)
        ->ArgName("font")
        ->Arg(-1)
        ->Arg(0)
        ->Arg(1)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Render_DrawEncodeH264/" + id).c_str(), BM_Render_DrawEncode, id, ".mp4",
                                 "ultrafast")
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Render_DrawEncodeGif/" + id).c_str(), BM_Render_DrawEncode, id, ".gif", "")
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Render_DrawPng/" + id).c_str(), BM_Render_DrawPng, id)
        ->ArgName("fast")
        ->Arg(0)
        ->Arg(1)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("BM_Render_DrawEncodeH264/mountain_car/veryfast", BM_Render_DrawEncode, "mountain_car",
                               ".mp4", "veryfast")
      ->UseRealTime();
  for (const std::string preset : {"ultrafast", "superfast", "veryfast"})
    benchmark::RegisterBenchmark(("BM_Render_EncodeOnlyH264/mountain_car/" + preset).c_str(), BM_Render_EncodeOnly,
                                 "mountain_car", ".mp4", preset)
        ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Render_EncodeOnlyGif/mountain_car", BM_Render_EncodeOnly, "mountain_car", ".gif", "")
      ->UseRealTime();
  return true;
}();

}  // namespace
}  // namespace cipg
