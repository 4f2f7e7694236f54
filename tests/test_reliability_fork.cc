// Reliability v3, class 6 (fork safety) in C++: a child forked after its parent rendered a frame
// gets a clear error instead of waiting forever for Mesa's rasterizer threads, which exist in the
// parent only; the thread pool of the run engine starts its threads per call and works in a child.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/thread_pool.h"
#include "envs/registry.h"
#include "render/renderer.h"
#include "tests/child_process.h"

namespace cipg {
namespace {


// 0: the call threw a runtime_error that names fork; 1: it returned (rendered); 2: another error.
int refuses_with_fork_message(const std::function<void()>& call) {
  try {
    call();
    return 1;
  } catch (const std::runtime_error& e) {
    return std::string(e.what()).find("forked") != std::string::npos ? 0 : 2;
  }
}

TEST(ForkSafety, AChildOfAProcessThatRenderedRefusesToRenderInsteadOfHanging) {
  const auto env = make_environment("pendulum");
  Scene scene;
  env->describe(scene);
  Renderer parent(64, 48);
  parent.draw(scene);  // llvmpipe's rasterizer threads now run in this process
  // a new renderer in the child, and the inherited one, each get the error (before: a hang)
  EXPECT_EQ(testing::run_in_child(30, [&] { return refuses_with_fork_message([&] { Renderer child(64, 48); child.draw(scene); }); }), 0);
  EXPECT_EQ(testing::run_in_child(30, [&] { return refuses_with_fork_message([&] { parent.draw(scene); }); }), 0);
  // the child may destroy an inherited renderer (its destructor leaves the parent's context alone)
  // and exit normally (atexit handlers, static destructors), and the parent keeps rendering
  auto* inherited = new Renderer(32, 32);
  inherited->draw(scene);
  EXPECT_EQ(testing::run_in_child(30, [&]() -> int {
              delete inherited;
              std::exit(0);
            }),
            0);
  delete inherited;
  EXPECT_EQ(parent.draw(scene).size(), size_t{64} * 48 * 3);
}

TEST(ForkSafety, TheRunEnginesThreadPoolWorksInAChild) {
  run_workers(2, [] {});  // threads started and joined in the parent
  EXPECT_EQ(testing::run_in_child(30, [] {
              std::atomic<int> n{0};
              run_workers(2, [&] { ++n; });
              return n == 2 ? 0 : 1;
            }),
            0);
}

}  // namespace
}  // namespace cipg
