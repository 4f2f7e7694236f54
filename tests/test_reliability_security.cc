// Reliability v3, the security classes, on the real executable: text a user names (an output path,
// the working directory) never reaches gnuplot as something it runs, a folder lock is never a
// link's target, and a video output is a file, never an FFmpeg protocol (standard output, a socket).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;
using testing::run_command;

// A shell word for `s` (single-quoted, ' as '\'').
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs cipg with `args` from the working directory `cwd`.
testing::CommandResult run_cipg_in(const std::string& cwd, const std::vector<std::string>& args) {
  std::string command = "cd " + sh_quote(cwd) + " && exec " + sh_quote(CIPG_EXE);
  for (const std::string& a : args) command += " " + sh_quote(a);
  return run_command({"sh", "-c", command});
}

// Every path under `dir` (recursively) whose name is `name`.
std::vector<fs::path> find_named(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename() == name) found.push_back(e.path());
  return found;
}

const std::vector<std::string> kTinyRun = {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "1",
                                           "-s", "iterations=2", "-j", "1", "--no-progress"};

// Class 1: an output folder and a working directory holding a backtick command, quotes, a $ and a
// newline: gnuplot runs nothing (no PWNED file anywhere) and every figure is drawn.
TEST(GnuplotQuoting, NamesWithBackticksQuotesAndNewlinesRunNothingAndDrawEveryFigure) {
  const std::string root = make_temp_dir("gnuplot_quoting");
  const std::string cwd = root + "/w`touch PWNED`$HOME'\"\nx";
  fs::create_directories(cwd);
  for (const std::string out : {"r`touch PWNED`", "q'`touch PWNED`'\"$(touch PWNED)\"\n@x"}) {
    auto args = kTinyRun;
    args.insert(args.end(), {"-o", out});
    const auto r = run_cipg_in(cwd, args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "a figure failed: " << r.err;
    for (const char* figure : {"mse_vstar", "mse_vpi", "theta_norm"}) {
      const fs::path png = fs::path(cwd) / out / "figures" / (std::string(figure) + ".png");
      EXPECT_TRUE(fs::exists(png)) << png;
      EXPECT_GT(fs::exists(png) ? fs::file_size(png) : 0, 1000u) << png;
      EXPECT_FALSE(fs::exists(png.parent_path() / (std::string(figure) + ".log")));
    }
    // the kept script names its files relative to its folder
    const std::string gp = read_text(fs::path(cwd) / out / "figures" / "mse_vstar.gp");
    EXPECT_EQ(gp.find(root), std::string::npos) << gp;
    EXPECT_EQ(gp.find("\ncd "), std::string::npos) << gp;
  }
  EXPECT_TRUE(find_named(root, "PWNED").empty()) << "gnuplot ran a command named in a path";
  fs::remove_all(root);
}

// Class 2: a folder holding only a .lock that is a symbolic link is not empty, and the link's
// target is never written (the reproducer); a .lock that is a link or a FIFO in a run
// folder refuses the resume without blocking and without touching the target.
TEST(FolderLockRule, ALockThatIsALinkOrAFifoIsRefusedAndItsTargetUntouched) {
  const std::string lk = make_temp_dir("lock_link");
  fs::create_directories(lk + "/out");
  std::ofstream(lk + "/v") << "precious\n";
  fs::create_symlink("../v", lk + "/out/.lock");
  auto args = kTinyRun;
  args.insert(args.end(), {"-o", lk + "/out"});
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(read_text(lk + "/v"), "precious\n");
  EXPECT_TRUE(fs::is_symlink(lk + "/out/.lock"));
  EXPECT_FALSE(fs::exists(lk + "/out/config.toml")) << "the folder counted as empty";

  // a complete run folder whose lock became a link, then a FIFO: --resume is refused, exit 2
  const std::string run_dir = lk + "/run";
  auto run = kTinyRun;
  run.insert(run.end(), {"-o", run_dir});
  ASSERT_EQ(run_cipg(run).exit_code, 0);
  auto resume = run;
  resume.push_back("--resume");
  fs::remove(run_dir + "/.lock");
  fs::create_symlink("../v", run_dir + "/.lock");
  const auto linked = run_cipg(resume);
  EXPECT_EQ(linked.exit_code, 2) << linked.err;
  EXPECT_NE(linked.err.find("lock file '" + run_dir + "/.lock' is a symbolic link"), std::string::npos) << linked.err;
  EXPECT_EQ(read_text(lk + "/v"), "precious\n");
  fs::remove(run_dir + "/.lock");
  ASSERT_EQ(::mkfifo((run_dir + "/.lock").c_str(), 0644), 0);
  const auto fifo = run_cipg(resume);  // a FIFO without a writer would block an ordinary open
  EXPECT_EQ(fifo.exit_code, 2) << fifo.err;
  EXPECT_NE(fifo.err.find("is a FIFO, not a regular file"), std::string::npos) << fifo.err;
  fs::remove_all(lk);
}

// Class 2: with standard output and error closed, nothing cipg prints lands in a file it opened
// (the lock took descriptor 1 and the run's messages went into it).
TEST(FolderLockRule, ClosedStandardStreamsNeverAliasTheLock) {
  const std::string dir = make_temp_dir("lock_closed_std");
  std::string command = "exec " + sh_quote(CIPG_EXE);
  for (const std::string& a : kTinyRun) command += " " + sh_quote(a);
  command += " -o " + sh_quote(dir + "/out") + " >&- 2>&-";
  run_command({"sh", "-c", command});
  const std::string lock = read_text(dir + "/out/.lock");
  ASSERT_FALSE(lock.empty());
  EXPECT_EQ(lock.find_first_not_of("0123456789"), std::string::npos) << "the lock holds more than a pid: " << lock;
  EXPECT_EQ(read_text(dir + "/out/STATUS"), "complete\n");
  fs::remove_all(dir);
}

const std::vector<std::string> kRender = {"render", "--env", "chain", "--state", "10", "--actions", "1*5",
                                          "--width", "160", "--height", "120", "--out"};

// Class 3: "pipe:..." is a file name: the video goes to that file, nothing to standard output.
TEST(VideoOutputRule, APipeProtocolNameIsAFile) {
  const std::string cwd = make_temp_dir("video_pipe");
  fs::create_directories(cwd + "/pipe:");
  for (const std::string out : {"pipe:v.gif", "pipe:/v.gif", "pipe:1.gif"}) {
    auto args = kRender;
    args.push_back(out);
    const auto r = run_cipg_in(cwd, args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << out << ": " << r.out.size() << " bytes went to standard output";
    const std::string gif = read_text(fs::path(cwd) / out);
    EXPECT_EQ(gif.substr(0, 4), "GIF8") << out << " holds " << gif.size() << " bytes";
  }
  fs::remove_all(cwd);
}

// Class 3: "http://127.0.0.1:PORT/v.gif" (its folder exists, as "http:/127.0.0.1:PORT") is a file
// too: a listener on that port that this test opened receives no connection.
TEST(VideoOutputRule, AnHttpUrlIsAFileAndOpensNoSocket) {
  const int listener = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(listener, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;  // any free port
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 4), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const std::string host = "127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  const std::string cwd = make_temp_dir("video_http");
  fs::create_directories(cwd + "/http:/" + host);
  auto args = kRender;
  args.push_back("http://" + host + "/v.gif");
  const auto r = run_cipg_in(cwd, args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(read_text(cwd + "/http:/" + host + "/v.gif").substr(0, 4), "GIF8");
  // a connection made would be queued on the listener; the process has ended, so wait briefly only
  pollfd p{listener, POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 200), 0) << "cipg connected to " << host;
  ::close(listener);
  fs::remove_all(cwd);
}

}  // namespace
}  // namespace cipg
