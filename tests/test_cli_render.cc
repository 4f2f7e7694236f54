// End-to-end tests of `cipg render`: real episodes to every output kind, and bad inputs that exit
// with code 2, name the input, and leave no file behind.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "render/png.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::run_cipg;

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliRender, ScriptedChainEpisodeToMp4) {
  const fs::path dir = testing::make_temp_dir("render_mp4");
  const auto r = run_cipg({"render", "--env", "chain", "--state", "10", "--actions", "1*5", "--width", "160",
                           "--height", "120", "--out", (dir / "chain.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("render: 6 frames (1 episode, 160x120) to "), std::string::npos) << r.err;
  EXPECT_EQ(listing(dir), std::vector<std::string>{"chain.mp4"});
  EXPECT_GT(fs::file_size(dir / "chain.mp4"), 1000u);
  fs::remove_all(dir);
}

// Two episodes of 3 steps each (the mountain car does not reach the goal): 2 x (1 + 3) frames.
// A policy written by `cipg run` drives the rendered episodes (greedy: deterministic frame count).
TEST(CliRender, PolicyFileEpisodeToAGif) {
  const std::string dir = testing::make_temp_dir("render_policy");
  ASSERT_EQ(run_cipg({"run", "--env", "mountain_car", "--algorithm", "rlstd-pg", "--runs", "1", "--iterations", "2",
                      "-s", "eval_episodes=1", "--no-progress", "-o", dir + "/run"})
                .exit_code,
            0);
  const auto r = run_cipg({"render", "--env", "mountain_car", "--policy", dir + "/run/policies/run_000.json", "--max-steps",
                           "20", "--width", "160", "--height", "120", "--out", dir + "/car.gif"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("render: 21 frames (1 episode, 160x120)"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/car.gif"));
  const auto wrong = run_cipg({"render", "--env", "chain", "--policy", dir + "/run/policies/run_000.json", "--out",
                               dir + "/chain.gif"});
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("learned on 'mountain_car'"), std::string::npos) << wrong.err;
  EXPECT_FALSE(fs::exists(dir + "/chain.gif"));
  fs::remove_all(dir);
}

TEST(CliRender, EpisodesToAPngFolder) {
  const fs::path dir = testing::make_temp_dir("render_png");
  const auto r = run_cipg({"render", "--env", "mountain_car", "--state", "-0.5,0", "--actions", "2*3", "--episodes",
                           "2", "--width", "64", "--height", "48", "--out", (dir / "frames").string() + "/"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto names = listing(dir / "frames");
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(names.front(), "frame_00000.png");
  EXPECT_EQ(names.back(), "frame_00007.png");
  const Image first = read_png(dir / "frames" / "frame_00000.png");
  EXPECT_EQ(first.width, 64);
  EXPECT_EQ(first.height, 48);
  // both episodes start from the same state, drawn identically apart from the overlay's episode number
  const Image second_start = read_png(dir / "frames" / "frame_00004.png");
  EXPECT_NE(first.rgb, second_start.rgb);
  fs::remove_all(dir);
}

TEST(CliRender, PendulumToAGifAndAPngPattern) {
  const fs::path dir = testing::make_temp_dir("render_gif");
  auto r = run_cipg({"render", "--env", "pendulum", "--state", "0.1,0", "--actions", "2*4", "--noise", "off",
                     "--width", "80", "--height", "60", "--fps", "10", "--out", (dir / "cp.gif").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cipg({"render", "--env", "pendulum", "--state", "0.1,0", "--actions", "2*4", "--max-steps", "2", "--width",
                "80", "--height", "60", "--overlay", "false", "--out", (dir / "cp_%03d.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"cp.gif", "cp_000.png", "cp_001.png", "cp_002.png"}));
  fs::remove_all(dir);
}

// SIGINT or SIGTERM during a render: exit code 130, the temporary video removed, no output file.
TEST(CliRender, AnInterruptedRenderLeavesNoFile) {
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path dir = testing::make_temp_dir("render_interrupt");
    const std::string out = (dir / "long.mp4").string();
    const pid_t pid = fork();
    if (pid == 0) {
      if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
      std::string exe = CIPG_EXE;
      std::vector<std::string> args = {exe, "render", "--env", "mountain_car", "--state", "-0.5,0",
                                       "--actions", "1*5000", "--out", out};
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
    // wait until the render is under way (its temporary file exists), then interrupt it
    bool started = false;
    for (int k = 0; k < 1000 && !started; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      for (const auto& name : listing(dir)) started = started || name.starts_with(".long.mp4.tmp.");
    }
    EXPECT_TRUE(started);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status)) << sig;
    EXPECT_EQ(WEXITSTATUS(status), 130) << sig;
    EXPECT_TRUE(listing(dir).empty()) << listing(dir).front();
    fs::remove_all(dir);
  }
}

TEST(CliRender, HelpListsTheOptions) {
  const auto r = run_cipg({"render", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--env", "--backend", "--state", "--seed", "--episodes", "--actions", "--policy", "--width",
                             "--height", "--fps", "--max-steps", "--preset", "--crf", "--out"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

struct BadRender {
  std::string name;
  std::vector<std::string> args;  // "DIR" is replaced by a fresh temporary folder
  std::string message;
};

void PrintTo(const BadRender& b, std::ostream* os) { *os << b.name; }

class CliRenderBadInput : public ::testing::TestWithParam<BadRender> {};

TEST_P(CliRenderBadInput, ExitsWithCode2NamesTheInputAndLeavesNoFile) {
  const fs::path dir = testing::make_temp_dir("render_bad");
  std::vector<std::string> args = GetParam().args;
  for (auto& a : args)
    if (const auto at = a.find("DIR"); at != std::string::npos) a.replace(at, 3, dir.string());
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_TRUE(listing(dir).empty()) << listing(dir).front();
  fs::remove_all(dir);
}

const std::vector<std::string> kChain = {"render", "--env", "chain", "--actions", "1*3"};
std::vector<std::string> chain(std::vector<std::string> extra) {
  std::vector<std::string> a = kChain;
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

INSTANTIATE_TEST_SUITE_P(
    Render, CliRenderBadInput,
    ::testing::Values(
        BadRender{"unknown_extension", chain({"--out", "DIR/x.avi"}), "unknown extension '.avi'; valid: a .mp4 file (H.264 video), a .gif file"},
        BadRender{"missing_folder", chain({"--out", "/nonexistent/dir/x.mp4"}), "folder '/nonexistent/dir' does not exist"},
        BadRender{"unwritable_folder", chain({"--out", "/proc/x.mp4"}), "cannot write in folder '/proc'"},
        BadRender{"png_without_pattern", chain({"--out", "DIR/x.png"}), "a PNG output is a sequence; give a frame-number pattern"},
        BadRender{"bad_pattern", chain({"--out", "DIR/x_%d_%d.png"}), "is invalid; expected one frame number '%d' or '%0Nd'"},
        BadRender{"width_zero", chain({"--width", "0", "--out", "DIR/x.mp4"}), "render: --width 0 is invalid; expected an integer in [16, 8192]"},
        BadRender{"height_absurd", chain({"--height", "100000", "--out", "DIR/x.mp4"}), "render: --height 100000 is invalid"},
        BadRender{"odd_mp4", chain({"--width", "161", "--height", "120", "--out", "DIR/x.mp4"}), "H.264 (yuv420p) needs an even width and height; got 161x120"},
        BadRender{"fps_zero", chain({"--fps", "0", "--out", "DIR/x.mp4"}), "render: --fps 0 is invalid; expected an integer in [1, 240]"},
        BadRender{"gif_fps", chain({"--fps", "60", "--out", "DIR/x.gif"}), "fps 60 is invalid; expected an integer in [1, 50] (GIF frame delays are in 1/100 s)"},
        BadRender{"episodes_zero", chain({"--episodes", "0", "--out", "DIR/x.mp4"}), "render: --episodes 0 is invalid"},
        BadRender{"missing_policy", {"render", "--env", "chain", "--policy", "p.json", "--out", "DIR/x.mp4"}, "policy file 'p.json' cannot be read"},
        BadRender{"no_actions", {"render", "--env", "chain", "--out", "DIR/x.mp4"}, "render: give exactly one of --actions or --policy"},
        BadRender{"bad_state", chain({"--state", "0", "--out", "DIR/x.mp4"}), "component 's' = 0 is outside"},
        BadRender{"unknown_env", {"render", "--env", "pong", "--actions", "0", "--out", "DIR/x.mp4"}, "unknown environment 'pong'"},
        BadRender{"bad_preset", chain({"--preset", "warp9", "--out", "DIR/x.mp4"}), "the encoder rejects the settings (preset 'warp9'"},
        BadRender{"bad_crf", chain({"--crf", "60", "--out", "DIR/x.mp4"}), "crf 60 is invalid; expected 0 to 51"},
        BadRender{"stdout", chain({"--out", "-"}), "output '-': frames cannot go to standard output"},
        BadRender{"missing_out", kChain, "--out is required"}),
    [](const ::testing::TestParamInfo<BadRender>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace cipg
