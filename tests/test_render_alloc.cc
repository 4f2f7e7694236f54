// The per-frame path allocates nothing once warmed up: Renderer::draw into a caller's buffer and
// VideoWriter::write (MP4 and GIF). Counted with a replaced global operator new, so this file is an
// executable of its own. (Mesa and FFmpeg allocate with malloc internally; that is theirs.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "envs/registry.h"
#include "render/renderer.h"
#include "render/video.h"
#include "tests/cli_harness.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// A replaced operator new/delete pair over malloc/free is what the standard allows; GCC 12 at -O2
// inlines the delete into callers of the (to it, built-in) new and reports a false mismatch.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
void* counted_malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

// Every unaligned form is replaced, so memory from any of them is freed by the matching one here
// (Mesa's LLVM uses the nothrow forms). Aligned forms stay the library's, paired among themselves.
void* operator new(std::size_t n) {
  if (void* p = counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_malloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace cipg {
namespace {

TEST(RenderAllocations, SteadyStateFramesAllocateNothing) {
  const std::filesystem::path dir = testing::make_temp_dir("alloc");
  for (const char* id : {"chain", "pendulum", "mountain_car"}) {
    auto env = make_environment(id);
    std::vector<double> obs(static_cast<size_t>(env->spec().observation.dim()));
    env->reset(1, obs);
    std::vector<Scene> scenes(10);
    for (Scene& s : scenes) {
      if (env->step(1, obs).done()) env->reset(obs);
      env->describe(s);
    }
    Renderer renderer(160, 120);
    Overlay overlay;
    overlay.environment = std::string(id) + " / analytic";
    overlay.algorithm = "scripted actions";
    overlay.episode = 1;
    overlay.step = 0;
    overlay.episode_return = 0;
    const std::vector<double> warm_returns(40, 1.0);
    overlay.returns = warm_returns;  // the plot's point buffer reaches its working size
    std::vector<uint8_t> rgb(160 * 120 * 3);
    VideoWriter mp4(dir / "a.mp4", 160, 120), gif(dir / "a.gif", 160, 120);
    for (const Scene& s : scenes) {  // warm-up: buffers reach their working sizes
      renderer.draw(s, overlay, rgb);
      mp4.write(rgb);
      gif.write(rgb);
    }
    std::vector<double> returns;  // the episode recorder's history, capacity reserved up front
    returns.reserve(41);
    g_allocations = 0;
    g_counting = true;
    for (int k = 0; k < 40; ++k) {
      overlay.step = k;
      returns.push_back(-0.5 * k);
      overlay.returns = returns;
      overlay.episode_return = returns.back();
      overlay.status = k % 2 ? "terminated" : "";  // short strings stay in place
      renderer.draw(scenes[static_cast<size_t>(k) % scenes.size()], overlay, rgb);
      mp4.write(rgb);
      gif.write(rgb);
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << id;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cipg
