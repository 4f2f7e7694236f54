// End-to-end tests of what the `cipg` executable tells its user while and after it works: progress
// off a terminal, the live metrics log, the closing headline, the help text, seeds and the
// defaults that used to surprise (random rollouts, PNG folders, large renders).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/version.h"
#include "experiments/experiment.h"
#include "experiments/live_metrics.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::parse_csv;
using testing::read_text;
using testing::run_cipg;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(text))
    if (l.rfind(prefix, 0) == 0) out.push_back(l);
  return out;
}

size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The progress interval of the child processes for the life of the object.
struct ProgressInterval {
  explicit ProgressInterval(const char* seconds) { setenv("CIPG_PROGRESS_SECONDS", seconds, 1); }
  ~ProgressInterval() { unsetenv("CIPG_PROGRESS_SECONDS"); }
};

// A chain experiment of many short iterations: long enough to see several progress lines.
std::vector<std::string> slow_chain_run(const std::string& out, const std::string& iterations) {
  return {"run", "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "2", "--iterations", iterations,
          "-s", "samples_per_iteration=400", "-j", "1", "-o", out};
}

// --- progress off a terminal ---------------------------------------------------------------------

// stderr is a file here, not a terminal: a line when the phase starts, then at most one per
// interval (0.4 s), then the final line; each names the experiment once (it used to be twice).
TEST(CliProgress, RunPrintsLinesOffATerminalAtTheInterval) {
  const std::string dir = testing::make_temp_dir("progress_run");
  const ProgressInterval interval("0.4");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_cipg(slow_chain_run(dir + "/o", "300"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_starting(r.err, "run: ");
  ASSERT_GE(lines.size(), 2u) << r.err;
  EXPECT_EQ(lines.front().rfind("run: 0/2 runs (0%), elapsed 0:00", 0), 0u) << lines.front();
  EXPECT_EQ(lines.back().rfind("run: 2/2 runs (100%), elapsed ", 0), 0u) << lines.back();
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "a terminal redraw in a log";
  // never more often than the interval: start + final + one per full interval at most
  EXPECT_LE(lines.size(), 2 + static_cast<size_t>(seconds / 0.4)) << r.err;
  if (seconds > 2.0) {  // a run of a few seconds shows that work is happening in between
    EXPECT_GE(lines.size(), 4u) << "only " << lines.size() << " lines in " << seconds << " s:\n" << r.err;
  }
  for (size_t i = 1; i + 1 < lines.size(); ++i) {
    EXPECT_EQ(count(lines[i], "chain-analytic-cipg-rrc"), 1u) << lines[i];
    EXPECT_NE(lines[i].find("remaining ~"), std::string::npos) << lines[i];
  }
  // --quiet silences it, and only it
  const auto quiet = run_cipg({"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "1", "--iterations", "1",
                               "--quiet", "-o", dir + "/q"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_TRUE(lines_starting(quiet.err, "run: ").empty()) << quiet.err;
  EXPECT_NE(quiet.err.find("cipg: 1 runs (1 computed, 0 reused)"), std::string::npos) << quiet.err;
  fs::remove_all(dir);
}

TEST(CliProgress, ABadIntervalIsRefusedBeforeAnyWork) {
  const std::string dir = testing::make_temp_dir("progress_bad");
  for (const char* bad : {"abc", "0", "-3", "5s", ""}) {
    const ProgressInterval interval(bad);
    const auto r = run_cipg({"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "1", "-o", dir + "/o"});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(std::string("environment variable CIPG_PROGRESS_SECONDS='") + bad + "' is invalid; expected"),
              std::string::npos)
        << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << bad;
  }
  fs::remove_all(dir);
}

// On a terminal (a pseudo-terminal made by util-linux `script`) the line is redrawn in place and
// ended once; the results follow on their own lines.
TEST(CliProgress, RunRedrawsOneLineOnATerminal) {
  const std::string script = testing::find_on_path("script");
  if (script.empty()) GTEST_SKIP() << "no `script` (bsdutils) to make a terminal";
  const std::string dir = testing::make_temp_dir("progress_tty");
  const auto r = testing::run_command({script, "-qec",
                                       std::string(CIPG_EXE) + " run --env chain --algorithm c-pg --runs 2 --iterations 30 -o " +
                                           dir + "/o",
                                       "/dev/null"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("\r\033[Krun: 0/2 runs (0%)", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\r\033[Krun: 2/2 runs (100%), elapsed "), std::string::npos) << r.out;
  EXPECT_EQ(count(r.out, "run: 2/2 runs (100%)"), 1u) << r.out;
  EXPECT_EQ(count(r.out, "\nrun: "), 0u) << "a new line per update on a terminal:\n" << r.out;
  EXPECT_NE(r.out.find("\nchain-analytic-c-pg after 30 iterations (2 runs): mse_vstar "), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// Every phase of a reproduction reports off a terminal, the videos included; the end names the
// headline numbers (stdout) and where REPORT.md is.
TEST(CliProgress, ReproduceReportsEveryPhaseAndEndsWithTheHeadline) {
  const std::string dir = testing::make_temp_dir("progress_reproduce");
  const std::string out = dir + "/out";
  const auto r = run_cipg({"reproduce", "--profile", "tiny", "-j", "2", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* phase : {"reproduce: Fig. 2: 2/2 runs (100%)", "reproduce: runs: 229/229 runs (100%)",
                            "reproduce: figures: 2/2 steps (100%)", "reproduce: videos: 4/4 videos (100%)"})
    EXPECT_NE(r.err.find(std::string("\n") + phase), std::string::npos) << phase << "\n" << r.err;
  for (const char* start : {"reproduce: Fig. 2: 0/2 runs", "reproduce: runs: 0/229 runs", "reproduce: videos: 0/4 videos"})
    EXPECT_NE(r.err.find(start), std::string::npos) << start;
  // the headline: one line per main experiment of the as-written reading, values from its summary
  const auto headline = lines_starting(r.out, "  ");
  EXPECT_EQ(headline.size(), 12u) << r.out;  // 3 tasks x 4 algorithms
  EXPECT_NE(r.out.find("\nREPORT.md: " + out + "/REPORT.md\n"), std::string::npos) << r.out;
  const std::regex pendulum("  pendulum-analytic-cipg-rrc after 2 iterations \\(2 runs\\): mean_steps ([^ ]+) \\[([^,]+), ([^\\]]+)\\], success_rate ");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, pendulum)) << r.out;
  const auto summary = parse_csv(read_text(out + "/pendulum-analytic-cipg-rrc/summary.csv"));
  ASSERT_EQ(summary.size(), 4u);  // header + iterations 0, 1, 2
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < summary[0].size(); ++i)
      if (summary[0][i] == name) return std::stod(summary.back()[i]);
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_NEAR(std::stod(m[1]), column("mean_steps_mean"), 5e-4 * column("mean_steps_mean"));
  EXPECT_NEAR(std::stod(m[2]), column("mean_steps_lo"), 5e-4 * column("mean_steps_lo"));
  EXPECT_NEAR(std::stod(m[3]), column("mean_steps_hi"), 5e-4 * column("mean_steps_hi"));
  fs::remove_all(dir);
}

TEST(CliProgress, FigureRenderAndSweepReportOffATerminal) {
  const std::string dir = testing::make_temp_dir("progress_other");
  auto fig = run_cipg({"figure", "fig2", "-s", "runs=2", "-s", "samples=500", "-o", dir + "/fig2"});
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  EXPECT_NE(fig.err.find("figure fig2: 0/2 runs"), std::string::npos) << fig.err;
  EXPECT_NE(fig.err.find("figure fig2: 2/2 runs (100%)"), std::string::npos) << fig.err;
  auto render = run_cipg({"render", "--env", "chain", "--actions", "1*5", "--width", "32", "--height", "32", "-o",
                          dir + "/c.gif"});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_NE(render.err.find("render: 0/6 frames"), std::string::npos) << render.err;
  EXPECT_NE(render.err.find("render: 6/6 frames (100%)"), std::string::npos) << render.err;
  const std::string spec = dir + "/s.toml";
  std::FILE* f = std::fopen(spec.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 1\niterations = 1\n[sweep.grid]\ngamma = [0.9, 0.95]\n", f);
  std::fclose(f);
  auto sweep = run_cipg({"sweep", spec, "--no-figures", "-o", dir + "/sw"});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  EXPECT_NE(sweep.err.find("sweep: 2/2 runs (100%)"), std::string::npos) << sweep.err;
  fs::remove_all(dir);
}

// --- the live metrics log ------------------------------------------------------------------------

const std::vector<std::string> kLiveKeys = {"experiment", "run",       "iteration",  "iterations", "time",
                                            "elapsed_seconds", "samples", "train_cpu_seconds", "theta_norm", "u_norm",
                                            "mean_steps", "success_rate", "mean_return", "mse_vstar", "mse_vpi"};

// metrics.jsonl has lines while the run is still running (its tables are not there yet) and
// more later; at the end one line per run and iteration, each with the documented keys and the
// values of raw.csv.
TEST(CliLiveMetrics, GrowsWhileTheRunRunsAndAgreesWithRawCsv) {
  const std::string dir = testing::make_temp_dir("live_metrics");
  const std::string out = dir + "/o";
  auto args = slow_chain_run(out, "400");
  args.push_back("--quiet");
  const auto bg = testing::start_cipg(args);
  const fs::path log = fs::path(out) / "metrics.jsonl";
  size_t first_seen = 0, later_seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline && !fs::exists(fs::path(out) / "raw.csv")) {
    const size_t n = lines_of(read_text(log)).size();
    if (first_seen == 0 && n > 0) {
      first_seen = n;
    } else if (first_seen > 0 && n > first_seen + 5) {
      later_seen = n;
      if (!fs::exists(fs::path(out) / "raw.csv")) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const bool still_running = !fs::exists(fs::path(out) / "raw.csv");
  const auto r = testing::wait_cipg(bg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(first_seen, 0u) << "metrics.jsonl never had a line before the run ended";
  EXPECT_GT(later_seen, first_seen) << "metrics.jsonl did not grow while the run ran";
  EXPECT_TRUE(still_running) << "the run ended before the log was seen to grow (too fast a machine?)";

  const auto lines = lines_of(read_text(log));
  ASSERT_EQ(lines.size(), 2u * 401u);  // 2 runs x iterations 0..400
  std::map<std::pair<int, int>, nlohmann::json> by_key;
  for (const auto& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    for (const auto& k : kLiveKeys) EXPECT_TRUE(j.contains(k)) << k << " missing in " << line;
    EXPECT_EQ(j.size(), kLiveKeys.size()) << line;
    EXPECT_EQ(j["experiment"], "chain-analytic-cipg-rrc");
    EXPECT_EQ(j["iterations"], 400);
    EXPECT_TRUE(j["mean_steps"].is_null()) << "the chain has no episodes";
    EXPECT_TRUE(std::regex_match(j["time"].get<std::string>(),
                                 std::regex("\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d\\.\\d{3}Z")))
        << j["time"];
    by_key[{j["run"].get<int>(), j["iteration"].get<int>()}] = j;
  }
  EXPECT_EQ(by_key.size(), lines.size()) << "a (run, iteration) appears twice";
  // within a run, iterations come in order and time does not go back
  auto value = [&](int run, int it, const char* key) { return by_key[std::make_pair(run, it)][key].get<double>(); };
  for (int run = 0; run < 2; ++run)
    for (int it = 1; it <= 400; ++it) {
      EXPECT_GE(value(run, it, "elapsed_seconds"), value(run, it - 1, "elapsed_seconds"));
      EXPECT_GE(value(run, it, "train_cpu_seconds"), value(run, it - 1, "train_cpu_seconds"));
    }
  // the same numbers as the result table, bit for bit
  const auto raw = parse_csv(read_text(out + "/raw.csv"));
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < raw[0].size(); ++i) col[raw[0][i]] = i;
  for (size_t row = 1; row < raw.size(); ++row) {
    const auto& j = by_key[{std::stoi(raw[row][col["run"]]), std::stoi(raw[row][col["iteration"]])}];
    EXPECT_EQ(j["samples"].get<long long>(), std::stoll(raw[row][col["samples"]]));
    for (const char* k : {"mse_vstar", "mse_vpi", "theta_norm", "u_norm"})
      EXPECT_EQ(j[k].get<double>(), std::stod(raw[row][col[k]])) << k << " row " << row;
  }
  fs::remove_all(dir);
}

// A line torn by a killed process is ended before the next is appended; NaN metrics are null.
TEST(CliLiveMetrics, AppendsAfterATornLineOnItsOwnLine) {
  const std::string dir = testing::make_temp_dir("live_torn");
  {
    std::FILE* f = std::fopen((dir + "/metrics.jsonl").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("{\"experiment\":\"chain-analytic-c-pg\",\"ru", f);  // cut mid-line
    std::fclose(f);
  }
  const ExperimentSpec spec = make_experiment("chain", "analytic", "c-pg");
  IterationMetrics m;
  m.iteration = 3;
  m.mean_steps = std::nan("");
  m.mse_vstar = 0.25;
  LiveMetricsLog log(dir);
  log.append(spec, 1, m);
  EXPECT_EQ(log.warning(), "");
  const auto lines = lines_of(read_text(dir + "/metrics.jsonl"));
  ASSERT_EQ(lines.size(), 2u);
  const nlohmann::json j = nlohmann::json::parse(lines[1]);
  EXPECT_EQ(j["run"], 1);
  EXPECT_EQ(j["iteration"], 3);
  EXPECT_TRUE(j["mean_steps"].is_null());
  EXPECT_EQ(j["mse_vstar"].get<double>(), 0.25);
  fs::remove_all(dir);
}

// --- help text, version, seeds -------------------------------------------------------------------

const std::vector<std::string> kCommands = {"reproduce", "run", "sweep", "figure", "render", "rollout", "envs"};

TEST(CliHelpText, NoArtefactsNoPathsEveryDefaultShown) {
  for (const auto& cmd : kCommands) {
    const auto r = run_cipg({cmd, "--help"});
    ASSERT_EQ(r.exit_code, 0) << cmd;
    EXPECT_EQ(r.out.find('{'), std::string::npos) << cmd << ":\n" << r.out;
    EXPECT_NE(r.out.find("\nUsage: cipg " + cmd + " [OPTIONS]"), std::string::npos) << r.out.substr(0, 200);
    EXPECT_EQ(r.out.find(CIPG_EXE), std::string::npos) << cmd << " names the binary's path";
    EXPECT_EQ(r.out.find("=-1"), std::string::npos) << cmd;
    EXPECT_EQ(r.out.find("INT:"), std::string::npos) << cmd << ": CLI11's check text in a type";
  }
  const auto top = run_cipg({"--help"});
  EXPECT_EQ(top.out.rfind("cipg: critic-iteration policy gradient", 0), 0u) << top.out.substr(0, 200);
  EXPECT_NE(top.out.find("Usage: cipg [OPTIONS] SUBCOMMAND"), std::string::npos) << top.out;
  const auto render = run_cipg({"render", "--help"}).out;
  for (const char* shown : {"--width INT=640", "--height INT=480", "--fps INT=30", "--seed UINT64=0", "--episodes INT=1",
                            "--crf INT=20", "--preset TEXT=ultrafast", "--backend TEXT=analytic", "--overlay BOOLEAN=true"})
    EXPECT_NE(render.find(shown), std::string::npos) << shown << "\n" << render;
  const auto reproduce = run_cipg({"reproduce", "--help"}).out;
  for (const char* shown : {"--profile TEXT=paper", "--seed UINT64=1", "--no-videos ", "-q,--quiet"})
    EXPECT_NE(reproduce.find(shown), std::string::npos) << shown << "\n" << reproduce;
  const auto rollout = run_cipg({"rollout", "--help"}).out;
  EXPECT_NE(rollout.find("with neither --actions nor --policy, actions are drawn uniformly at random"), std::string::npos)
      << rollout;
}

TEST(CliHelpText, VersionNamesTheVersionAndCommit) {
  const auto r = run_cipg({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("cipg ") + version() + " (" + git_commit() + ")\n");
  EXPECT_NE(std::string(git_commit()), "");
}

// Every subcommand with --seed: typed UINT64, 2^64 - 1 accepted, -1 refused with the range.
TEST(CliSeeds, EverySeedIsAUint64) {
  const std::string dir = testing::make_temp_dir("seeds");
  const std::string max = "18446744073709551615";
  const std::map<std::string, std::vector<std::string>> commands = {
      {"rollout", {"rollout", "--env", "chain", "--actions", "1*3"}},
      {"render", {"render", "--env", "chain", "--actions", "1*3", "--width", "32", "--height", "32", "-o", dir + "/x.gif"}},
      {"run", {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "1", "--iterations", "1", "-o", dir + "/run"}},
      {"reproduce", {"reproduce", "--profile", "tiny", "--no-videos", "-o", dir + "/rep"}},
  };
  for (const auto& cmd : kCommands) {
    const std::string help = run_cipg({cmd, "--help"}).out;
    if (help.find("--seed") == std::string::npos) {
      EXPECT_EQ(commands.count(cmd), 0u) << cmd;
      continue;
    }
    EXPECT_NE(help.find("--seed UINT64"), std::string::npos) << cmd << "\n" << help;
    ASSERT_EQ(commands.count(cmd), 1u) << cmd << " has a --seed this test does not try";
    auto args = commands.at(cmd);
    auto bad = args;
    bad.insert(bad.end(), {"--seed", "-1"});
    const auto refused = run_cipg(bad);
    EXPECT_EQ(refused.exit_code, 2) << cmd;
    EXPECT_NE(refused.err.find("is invalid; expected an integer in [0, " + max + "]"), std::string::npos)
        << cmd << ": " << refused.err;
    args.insert(args.end(), {"--seed", max, "--quiet"});
    if (cmd == "rollout") args.pop_back();  // rollout has no progress to silence
    const auto accepted = run_cipg(args);
    EXPECT_EQ(accepted.exit_code, 0) << cmd << ": " << accepted.err;
  }
  EXPECT_NE(read_text(dir + "/rep/reproduce.toml").find("seed = \"" + max + "\""), std::string::npos);
  fs::remove_all(dir);
}

// --- defaults that bite ----------------------------------------------------------------------------

// Neither --actions nor --policy: uniformly random actions, seeded (same seed, same episode).
TEST(CliDefaults, RolloutWithoutActionsIsSeededUniformlyRandom) {
  const std::vector<std::string> args = {"rollout", "--env", "mountain_car", "--state", "-0.5,0", "--max-steps", "300"};
  auto with_seed = [&](const char* seed) {
    auto a = args;
    a.insert(a.end(), {"--seed", seed});
    return run_cipg(a);
  };
  const auto a = with_seed("3"), b = with_seed("3"), c = with_seed("4");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.err.find("uniformly random actions"), std::string::npos) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  const auto rows = parse_csv(a.out);
  ASSERT_EQ(rows.size(), 302u);  // header, start, 300 steps (the car does not reach the goal at random)
  std::map<std::string, int> counts;
  for (size_t i = 2; i < rows.size(); ++i) ++counts[rows[i][3]];
  EXPECT_EQ(counts.size(), 3u);  // reverse, zero, forward all occur
  for (const auto& [action, n] : counts) {  // 300 draws of p = 1/3: mean 100, sd 8.2; 5 sd
    EXPECT_GT(n, 59) << action;
    EXPECT_LT(n, 141) << action;
  }
  const auto both = run_cipg({"rollout", "--env", "chain", "--actions", "1", "--policy", "p.json"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("give one of --actions or --policy, not both"), std::string::npos) << both.err;
}

TEST(CliDefaults, PngPatternCreatesItsFolder) {
  const std::string dir = testing::make_temp_dir("png_folder");
  const auto r = run_cipg({"render", "--env", "chain", "--actions", "1*2", "--width", "32", "--height", "32", "-o",
                           dir + "/new/step_%05d.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"step_00000.png", "step_00001.png", "step_00002.png"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / "new" / f)) << f;
  EXPECT_NE(r.err.find("render: 3 frames (1 episode, 32x32) to "), std::string::npos) << r.err;
  // a folder two levels down is not invented (as for -o dir/)
  const auto deep = run_cipg({"render", "--env", "chain", "--actions", "1", "-o", dir + "/a/b/s_%03d.png"});
  EXPECT_EQ(deep.exit_code, 2);
  EXPECT_NE(deep.err.find("does not exist"), std::string::npos) << deep.err;
  EXPECT_FALSE(fs::exists(dir + "/a"));
  fs::remove_all(dir);
}

// Above kPngFramesLimit PNG frames: refused with the count unless --max-frames or --yes.
TEST(CliDefaults, LargeRendersSayWhatTheyWriteAndNeedConsent) {
  const std::string dir = testing::make_temp_dir("render_limit");
  const std::vector<std::string> car = {"render", "--env", "mountain_car", "--state", "-0.5,0", "--actions", "1*1500",
                                        "--width", "16", "--height", "16"};
  auto with = [&](std::vector<std::string> extra) {
    auto a = car;
    a.insert(a.end(), extra.begin(), extra.end());
    return run_cipg(a);
  };
  const auto refused = with({"-o", dir + "/f/"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("render: up to 1501 PNG files (1 episode of up to 1500 steps, 16x16) would go to"),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("pass --max-frames N"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
  const auto capped = with({"--max-frames", "7", "-o", dir + "/f/"});
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.err.find("render: up to 7 PNG files"), std::string::npos) << capped.err;
  EXPECT_NE(capped.err.find("render: 7 frames (1 episode, 16x16) to "), std::string::npos) << capped.err;
  EXPECT_NE(capped.err.find("stopped at --max-frames 7"), std::string::npos) << capped.err;
  EXPECT_NE(capped.err.find("\nrender: 7/7 frames (100%)"), std::string::npos) << capped.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/f"), fs::directory_iterator()), 7);
  const auto yes = with({"--yes", "-o", dir + "/g/"});
  ASSERT_EQ(yes.exit_code, 0) << yes.err;
  const std::regex done("render: (\\d+) frames \\(1 episode, 16x16\\) to [^,]+, (\\d+\\.\\d) kB");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(yes.err, m, done)) << yes.err;
  const int frames = std::stoi(m[1]);
  EXPECT_GT(frames, 1000);
  EXPECT_NE(yes.err.find("\nrender: " + std::to_string(frames) + "/" + std::to_string(frames) + " frames (100%)"),
            std::string::npos)
      << yes.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/g"), fs::directory_iterator()), frames);
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir + "/g")) bytes += fs::file_size(e.path());
  EXPECT_NEAR(std::stod(m[2]), static_cast<double>(bytes) / 1000.0, 0.051) << "the size printed is the size written";
  // a video is one file: no consent needed
  const auto video = with({"-o", dir + "/car.gif"});
  EXPECT_EQ(video.exit_code, 0) << video.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
