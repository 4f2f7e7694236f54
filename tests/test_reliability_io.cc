// Reliability of what cipg writes, on the real executable: the one writer's rule for what already
// sits at a path (devices, FIFOs and symbolic links are never replaced by a file), stream and
// disk-full errors that name their reason, the record committed last and verified on resume, and
// temporaries of killed processes removed on resume.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;
using testing::run_command;

const std::vector<std::string> kRollout = {"rollout", "--env", "chain", "--actions", "1*2"};

std::vector<std::string> rollout_to(const std::string& out) {
  auto args = kRollout;
  args.insert(args.end(), {"--out", out});
  return args;
}

// The CSV the rollout writes (to standard output, the reference for every other destination).
std::string rollout_csv() {
  const auto r = run_cipg(rollout_to("-"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find('\n'), std::string::npos);
  return r.out;
}

bool is_char_device(const std::string& path, unsigned major_no, unsigned minor_no) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode) && major(st.st_rdev) == major_no &&
         minor(st.st_rdev) == minor_no;
}

// Runs `cipg ARGS > stdout_path` through the shell (stdout redirected to a device).
testing::CommandResult run_cipg_to(const std::string& stdout_path, const std::string& args) {
  return run_command({"sh", "-c", std::string("exec '") + CIPG_EXE + "' " + args + " > " + stdout_path});
}

// Every file under `dir`: none empty, none a temporary.
void expect_no_empty_or_temporary_file(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    EXPECT_GT(fs::file_size(e.path()), 0u) << e.path() << " is empty";
  }
}

// ---- 1. writing replaces what sits at the path --------------------------------------------------

// /dev/null is written through (as cp and tee do), never replaced by a regular file.
TEST(WriteRule, DevNullStaysACharacterDevice) {
  ASSERT_TRUE(is_char_device("/dev/null", 1, 3));
  const auto r = run_cipg(rollout_to("/dev/null"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_char_device("/dev/null", 1, 3)) << "/dev/null was replaced";
}

// A device node made with mknod (the reproduction) is written through and stays a device.
TEST(WriteRule, DeviceNodeIsWrittenThroughNotReplaced) {
  const std::string dir = make_temp_dir("write_rule_node");
  const std::string node = dir + "/n";
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "mknod not permitted here";
  const auto r = run_cipg(rollout_to(node));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_char_device(node, 1, 3)) << "the device node was replaced by a file";
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
  fs::remove_all(dir);
}

// A FIFO is written through: its reader gets the whole CSV, and it stays a FIFO.
TEST(WriteRule, FifoIsWrittenThrough) {
  const std::string expected = rollout_csv();
  const std::string dir = make_temp_dir("write_rule_fifo");
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = read_text(fifo); });  // opening blocks until the writer opens
  const auto r = run_cipg(rollout_to(fifo));
  // should cipg have failed before opening the FIFO, release the reader (no reader left: ENXIO)
  if (const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK); fd >= 0) ::close(fd);
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received, expected);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced by a file";
  fs::remove_all(dir);
}

// A symbolic link is followed: its target is replaced atomically and the link stays a link. A link
// to nothing, a folder and a socket-like path are refused with exit 2 naming the path.
TEST(WriteRule, SymlinkIsFollowedAndNonFilesAreRefused) {
  const std::string expected = rollout_csv();
  const std::string dir = make_temp_dir("write_rule_link");
  fs::create_directories(dir + "/data");
  std::ofstream(dir + "/data/target.csv") << "old\n";
  fs::create_symlink("data/target.csv", dir + "/link.csv");
  const auto r = run_cipg(rollout_to(dir + "/link.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir + "/link.csv")) << "the link was replaced by a file";
  EXPECT_EQ(fs::read_symlink(dir + "/link.csv"), "data/target.csv");
  EXPECT_EQ(read_text(dir + "/data/target.csv"), expected);
  expect_no_empty_or_temporary_file(dir);

  fs::create_symlink("missing.csv", dir + "/dangling.csv");
  const auto dangling = run_cipg(rollout_to(dir + "/dangling.csv"));
  EXPECT_EQ(dangling.exit_code, 2);
  EXPECT_NE(dangling.err.find("output '" + dir + "/dangling.csv' is a symbolic link to 'missing.csv', which does not exist"),
            std::string::npos)
      << dangling.err;
  EXPECT_FALSE(fs::exists(dir + "/missing.csv"));

  const auto folder = run_cipg(rollout_to(dir + "/data"));
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_NE(folder.err.find("output '" + dir + "/data' exists and is a folder"), std::string::npos) << folder.err;
  EXPECT_TRUE(fs::is_directory(dir + "/data"));
  fs::remove_all(dir);
}

// Files inside a results folder follow the same rule: a STATUS that is a link to a file elsewhere
// is written through the link on resume.
TEST(WriteRule, ResultFilesFollowTheSameRule) {
  const std::string dir = make_temp_dir("write_rule_results");
  const std::vector<std::string> run = {"run", "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "2",
                                        "--iterations", "2", "-j", "1", "--no-progress", "-o", dir + "/x"};
  ASSERT_EQ(run_cipg(run).exit_code, 0);
  fs::remove(dir + "/x/STATUS");
  std::ofstream(dir + "/status-elsewhere") << "old\n";
  fs::create_symlink(dir + "/status-elsewhere", dir + "/x/STATUS");
  auto resume = run;
  resume.push_back("--resume");
  const auto r = run_cipg(resume);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir + "/x/STATUS"));
  EXPECT_EQ(read_text(dir + "/status-elsewhere"), "complete\n");
  fs::remove_all(dir);
}

// Videos follow the same rule through core/io's AtomicPath (FFmpeg writes by file name): a symbolic
// link is followed (the link stays, its target holds the video), a FIFO is written through (as a
// fragmented MP4, which needs no seek), a link to nothing is refused with exit 2 naming the path.
const std::vector<std::string> kRenderChain = {"render", "--env", "chain", "--state", "10", "--actions", "1*5",
                                               "--width", "160", "--height", "120", "--out"};

std::vector<std::string> render_to(const std::string& out) {
  auto args = kRenderChain;
  args.push_back(out);
  return args;
}

bool starts_as_mp4(const std::string& bytes) { return bytes.size() > 1000 && bytes.substr(4, 4) == "ftyp"; }

TEST(WriteRule, VideoThroughASymlinkWritesItsTarget) {
  const std::string dir = make_temp_dir("write_rule_video_link");
  fs::create_directories(dir + "/data");
  std::ofstream(dir + "/data/target.mp4") << "old\n";
  ::chmod((dir + "/data/target.mp4").c_str(), 0640);
  fs::create_symlink("data/target.mp4", dir + "/link.mp4");
  const auto r = run_cipg(render_to(dir + "/link.mp4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir + "/link.mp4")) << "the link was replaced by a file";
  EXPECT_EQ(fs::read_symlink(dir + "/link.mp4"), "data/target.mp4");
  EXPECT_TRUE(starts_as_mp4(read_text(dir + "/data/target.mp4"))) << "the link's target does not hold the video";
  EXPECT_EQ(fs::status(dir + "/data/target.mp4").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read)
      << "the replaced file keeps its permissions";
  expect_no_empty_or_temporary_file(dir);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // link.mp4, data/

  fs::create_symlink("missing.mp4", dir + "/dangling.mp4");
  const auto dangling = run_cipg(render_to(dir + "/dangling.mp4"));
  EXPECT_EQ(dangling.exit_code, 2) << dangling.err;
  EXPECT_NE(dangling.err.find("output '" + dir + "/dangling.mp4' is a symbolic link to 'missing.mp4', which does not exist"),
            std::string::npos)
      << dangling.err;
  EXPECT_FALSE(fs::exists(dir + "/missing.mp4"));
  EXPECT_TRUE(fs::is_symlink(dir + "/dangling.mp4"));
  expect_no_empty_or_temporary_file(dir);
  fs::remove_all(dir);
}

TEST(WriteRule, VideoToAFifoIsWrittenThrough) {
  const std::string dir = make_temp_dir("write_rule_video_fifo");
  for (const char* name : {"pipe.mp4", "pipe.gif"}) {
    const std::string fifo = dir + "/" + name;
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = read_text(fifo); });
    const auto r = run_cipg(render_to(fifo));
    if (const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK); fd >= 0) ::close(fd);
    reader.join();
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode)) << name << ": the FIFO was replaced by a file";
    if (std::string(name).ends_with(".mp4"))
      EXPECT_TRUE(starts_as_mp4(received)) << name << ": " << received.size() << " bytes";
    else
      EXPECT_EQ(received.substr(0, 6), "GIF89a") << name << ": " << received.size() << " bytes";
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // no temporary left
  fs::remove_all(dir);
}

// ---- 6. stream errors ---------------------------------------------------------------------------

// Every subcommand that prints data checks standard output: /dev/full gives exit 1 and the reason.
TEST(StreamErrors, StandardOutputToDevFullFails) {
  const std::string sweep = std::string(CIPG_SOURCE_DIR) + "/configs/sweeps/chain-regularization.toml";
  const std::string dir = make_temp_dir("stream_errors");
  for (const std::string& args :
       {std::string("envs"), std::string("envs --markdown"), std::string("rollout --env chain --actions 1*2 --out -"),
        "sweep --list-cells '" + sweep + "'", std::string("run --env chain --algorithm cipg-rrc --list-params"),
        "figure fig2 -s samples=200 -s runs=2 -s record_every=50 -j 1 -o '" + dir + "/fig2'"}) {
    const auto r = run_cipg_to("/dev/full", args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("cipg: error: standard output: no space left on device"), std::string::npos)
        << args << "\n" << r.err;
  }
  // a file output on a full device: the same reason, exit 1
  const auto r = run_cipg(rollout_to("/dev/full"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cipg: error: cannot write '/dev/full': no space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(is_char_device("/dev/full", 1, 7));
  fs::remove_all(dir);
}

// A small tmpfs, mounted for the test (needs root and mount permission; skipped otherwise).
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("full_disk");
    mnt_ = dir_ + "/mnt";
    fs::create_directories(mnt_);
    if (::geteuid() != 0 || ::mount("tmpfs", mnt_.c_str(), "tmpfs", 0, "size=64k") != 0)
      GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(mnt_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
  }
  // Fills the file system to the last byte.
  void fill() {
    std::ofstream f(mnt_ + "/filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (f.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
    f.close();
    std::ofstream f1(mnt_ + "/filler-bytes", std::ios::binary);
    while (f1.put('x') && f1.flush()) {
    }
  }
  std::string dir_, mnt_;
  bool mounted_ = false;
};

// A file output on a full disk: exit 1, "no space left on device", the old file kept intact, no
// temporary or empty file.
TEST_F(FullDisk, FileOutputKeepsTheOldFileAndSaysWhy) {
  std::ofstream(mnt_ + "/out.csv") << "old\n";
  fill();
  const auto r = run_cipg(rollout_to(mnt_ + "/out.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cipg: error: cannot write '" + mnt_ + "/out.csv': no space left on device"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(mnt_ + "/out.csv"), "old\n");
  for (const auto& e : fs::directory_iterator(mnt_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// A run that fills the disk part-way: exit 1 with the reason, STATUS "incomplete" naming the error,
// every record with its policy (the record is written last), no empty or partial file; after
// space is freed, --resume finishes with the same results as a run on a roomy disk.
TEST_F(FullDisk, RunStopsWithStatusIncompleteAndResumes) {
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"run",  "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "40", "--iterations",
                                    "2",    "-j",    "1",     "--no-progress", "-o",   out};
  };
  const auto reference = run_cipg(args(dir_ + "/reference"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::string out = mnt_ + "/run";
  const auto r = run_cipg(args(out));
  ASSERT_EQ(r.exit_code, 1) << "the run fitted in 64 KiB; make it larger\n" << r.err;
  EXPECT_NE(r.err.find("no space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const std::string status = read_text(out + "/STATUS");
  EXPECT_EQ(status.rfind("incomplete: ", 0), 0u) << status;
  EXPECT_NE(status.find("no space left on device"), std::string::npos) << status;
  expect_no_empty_or_temporary_file(out);
  int records = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) {
    ++records;
    EXPECT_TRUE(fs::exists(fs::path(out) / "policies" / e.path().filename())) << e.path() << " has no policy";
  }
  EXPECT_LT(records, 40);

  // room again: copy the folder out and resume it there
  fs::copy(out, dir_ + "/resumed", fs::copy_options::recursive);
  auto resume = args(dir_ + "/resumed");
  resume.push_back("--resume");
  const auto again = run_cipg(resume);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find(std::to_string(40 - records) + " computed, " + std::to_string(records) + " reused"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(read_text(dir_ + "/resumed/raw.csv"), read_text(dir_ + "/reference/raw.csv"));
  EXPECT_EQ(read_text(dir_ + "/resumed/STATUS"), "complete\n");
}

// A sweep that fills the disk part-way: exit 1 with the reason, and the sweep's own STATUS (not
// only its cells') says "incomplete" with the error, never "running"; no cell is left "running";
// after space is freed, --resume finishes with the same results as a sweep on a roomy disk.
TEST_F(FullDisk, SweepStopsWithStatusIncompleteAndResumes) {
  const std::string spec = dir_ + "/s.toml";
  std::ofstream(spec) << "env = \"chain\"\nalgorithm = \"cipg-rrc\"\nruns = 12\niterations = 2\nseed = 4\n"
                         "samples_per_iteration = 100\neval_episodes = 2\n[sweep.grid]\ncritic_xi = [1e-4, 1e-3, 1e-2]\n";
  const auto args = [&](const std::string& out) {
    return std::vector<std::string>{"sweep", spec, "-j", "1", "--no-progress", "--no-figures", "-o", out};
  };
  const auto reference = run_cipg(args(dir_ + "/reference"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::string out = mnt_ + "/sweep";
  const auto r = run_cipg(args(out));
  ASSERT_EQ(r.exit_code, 1) << "the sweep fitted in 64 KiB; make it larger\n" << r.err;
  EXPECT_NE(r.err.find("cipg: error: cannot write '"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const std::string status = read_text(out + "/STATUS");
  EXPECT_EQ(status.rfind("incomplete: stopped by an error: cannot write '", 0), 0u) << status;
  EXPECT_NE(status.find("no space left on device"), std::string::npos) << status;
  EXPECT_NE(status.find(" of 36 runs missing in "), std::string::npos) << status;
  EXPECT_NE(status.find("--resume"), std::string::npos) << status;
  for (const char* cell : {"cell_000", "cell_001", "cell_002"}) {
    const std::string cell_status = read_text(fs::path(out) / cell / "STATUS");
    if (cell_status.empty()) continue;  // the disk was full before this cell's folder was made
    EXPECT_EQ(cell_status.rfind("incomplete: ", 0), 0u) << cell << ": " << cell_status;
  }
  expect_no_empty_or_temporary_file(out);

  fs::copy(out, dir_ + "/resumed", fs::copy_options::recursive);
  auto resume = args(dir_ + "/resumed");
  resume.push_back("--resume");
  const auto again = run_cipg(resume);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(dir_ + "/resumed/STATUS"), "complete: 3 cells, 36 runs\n");
  for (const char* cell : {"cell_000", "cell_001", "cell_002"})
    EXPECT_EQ(read_text(fs::path(dir_) / "resumed" / cell / "raw.csv"), read_text(fs::path(dir_) / "reference" / cell / "raw.csv"))
        << cell;
}

// A reproduction that fills the disk: exit 1 with the reason, and its top-level STATUS says
// "incomplete" with the error instead of staying "running".
TEST_F(FullDisk, ReproduceStopsWithStatusIncomplete) {
  const std::string out = mnt_ + "/repro";
  const auto r = run_cipg({"reproduce", "--profile", "tiny", "--no-videos", "--no-progress", "-j", "1", "-o", out});
  ASSERT_EQ(r.exit_code, 1) << "the reproduction fitted in 64 KiB; make it larger\n" << r.err;
  EXPECT_NE(r.err.find("no space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  const std::string status = read_text(out + "/STATUS");
  EXPECT_EQ(status.rfind("incomplete: stopped by an error: cannot write '", 0), 0u) << status;
  EXPECT_NE(status.find("no space left on device"), std::string::npos) << status;
  expect_no_empty_or_temporary_file(out);
}

// ---- 6. commit order: the record last, verified on resume ---------------------------------------

std::vector<std::string> small_run(const std::string& out) {
  return {"run", "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "4", "--iterations", "3",
          "-j",  "2",     "--no-progress", "-o", out};
}

TEST(CommitOrder, ResumeRecomputesRunsWhosePolicyIsMissingOrDamaged) {
  const std::string dir = make_temp_dir("commit_order");
  const std::string out = dir + "/x";
  ASSERT_EQ(run_cipg(small_run(out)).exit_code, 0);
  const std::string raw = read_text(out + "/raw.csv");
  const std::string policy1 = read_text(out + "/policies/run_001.json");
  const std::string policy2 = read_text(out + "/policies/run_002.json");
  ASSERT_FALSE(policy1.empty());
  auto resume = small_run(out);
  resume.push_back("--resume");

  fs::remove(out + "/policies/run_001.json");
  auto r = run_cipg(resume);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 computed, 3 reused"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out + "/policies/run_001.json"), policy1);
  EXPECT_EQ(read_text(out + "/raw.csv"), raw);

  // a truncated policy, and one holding another run's policy, are recomputed too
  std::ofstream(out + "/policies/run_001.json") << policy1.substr(0, policy1.size() / 2);
  std::ofstream(out + "/policies/run_002.json") << policy1;
  r = run_cipg(resume);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 computed, 2 reused"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out + "/policies/run_001.json"), policy1);
  EXPECT_EQ(read_text(out + "/policies/run_002.json"), policy2);
  EXPECT_EQ(read_text(out + "/raw.csv"), raw);

  // intact: nothing recomputed
  r = run_cipg(resume);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 computed, 4 reused"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// ---- 4. memory per run independent of the run count ----------------------------------------------

// Peak resident memory (KiB) of `cipg ARGS`, from wait4.
[[maybe_unused]] long peak_rss_kib(const std::vector<std::string>& args, const std::string& log_dir) {
  std::vector<std::string> argv = {CIPG_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const int pid = testing::spawn_command(argv, log_dir + "/out", log_dir + "/err");
  int status = 0;
  struct rusage usage {};
  if (::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "cipg failed: " << read_text(log_dir + "/err");
    return -1;
  }
  return usage.ru_maxrss;
}

// Finished runs are not held: the tables are written from the records read back one at a time, so
// peak memory grows by well under 2 KiB per run (it grew 4.5 KiB per run when every result was
// held until the tables were written, twice over: 34 MB more for 8000 runs than for 500).
TEST(MemoryPerRun, DoesNotGrowWithTheRunCount) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer allocators hold freed memory (quarantine): resident memory says nothing here";
#else
  const std::string dir = make_temp_dir("memory_per_run");
  auto run = [&](int runs) {
    return peak_rss_kib({"run", "--env", "chain", "--algorithm", "c-pg", "--runs", std::to_string(runs), "-s",
                         "iterations=2", "-s", "samples_per_iteration=100", "-j", "2", "--no-progress", "-o",
                         dir + "/r" + std::to_string(runs)},
                        dir);
  };
  const long small = run(200), large = run(4200);
  ASSERT_GT(small, 0);
  ASSERT_GT(large, 0);
  const double per_run_kib = static_cast<double>(large - small) / 4000.0;
  std::printf("[ memory   ] peak RSS %ld KiB (200 runs), %ld KiB (4200 runs): %.2f KiB per run\n", small, large,
              per_run_kib);
  std::fflush(stdout);
  EXPECT_LT(per_run_kib, 2.0);
  // and the tables are whole: one raw.csv row per run and iteration
  const std::string raw = read_text(dir + "/r4200/raw.csv");
  EXPECT_EQ(std::count(raw.begin(), raw.end(), '\n'), 1 + 4200 * 3);
  fs::remove_all(dir);
#endif
}

// ---- 8. temporaries of a killed process ---------------------------------------------------------

TEST(StaleTemporaries, RemovedOnResumeExceptThoseOfLiveProcesses) {
  const std::string dir = make_temp_dir("stale_temporaries");
  const std::string out = dir + "/x";
  ASSERT_EQ(run_cipg(small_run(out)).exit_code, 0);
  // a PID that no longer runs: a child that has exited and been reaped
  const pid_t dead = ::fork();
  if (dead == 0) _exit(0);
  ASSERT_EQ(testing::wait_command(dead), 0);
  const std::string d = std::to_string(dead);
  const std::vector<std::string> stale = {out + "/.raw.csv.tmp." + d + ".0", out + "/runs/.run_001.json.tmp." + d + ".3",
                                          out + "/policies/.run_002.json.tmp." + d + ".17",
                                          out + "/.STATUS.tmp." + d + ".5"};
  const std::string live = out + "/runs/.run_003.json.tmp." + std::to_string(::getpid()) + ".1";  // this test runs
  for (const auto& p : stale) std::ofstream(p) << "{ half a rec";
  std::ofstream(live) << "being written";
  std::ofstream(out + "/notes.tmp.txt") << "mine";  // not a temporary's name: kept
  auto resume = small_run(out);
  resume.push_back("--resume");
  const auto r = run_cipg(resume);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 computed, 4 reused"), std::string::npos) << r.err;
  for (const auto& p : stale) EXPECT_FALSE(fs::exists(p)) << p << " survived the resume";
  EXPECT_TRUE(fs::exists(live)) << "a live process's temporary was removed";
  EXPECT_TRUE(fs::exists(out + "/notes.tmp.txt"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
