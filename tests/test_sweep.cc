// Sweeps: the sweep file format and its errors, the cells' seeds, and the one property that
// matters most: a cell's results are the same whether it ran alone (`cipg run --config`), in a
// local sweep, on 2 or 3 MPI ranks, in shards merged afterwards, or interrupted and resumed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "algorithms/actor_critic.h"
#include "core/error.h"
#include "experiments/results_io.h"
#include "experiments/stats.h"
#include "sweeps/sweep.h"
#include "sweeps/sweep_mpi.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::parse_csv;
using testing::run_cipg;
using testing::run_command;

std::string slurp(const fs::path& p) { return testing::read_text(p); }

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// 2 algorithms x 2 thrust gains x 2 random beta0 = 8 cells of 2 runs on the mountain car.
const char* kSweep = R"(# test sweep
env = "mountain_car"
algorithm = "c-pg"
runs = 2
iterations = 2
seed = 11
samples_per_iteration = 200
eval_episodes = 2

[sweep.grid]
algorithm = ["cipg-frrc", "c-pg"]
"env_params.thrust_gain" = [0.001, 0.0015]

[sweep.random]
samples = 2
seed = 5
[sweep.random.uniform]
beta0 = [0.05, 0.5]
)";

// 8 cells of 4 runs that take a few seconds in all: long enough to be interrupted.
const char* kSlowSweep = R"(env = "chain"
algorithm = "cipg-rrc"
runs = 4
iterations = 4
seed = 3
samples_per_iteration = 12000
eval_episodes = 0

[sweep.grid]
algorithm = ["cipg-rrc", "cipg-frrc"]
critic_xi = [1e-4, 1e-3, 1e-2, 1e-1]
)";

std::vector<std::string> cell_folders(const fs::path& out) {
  std::vector<std::string> cells;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.is_directory() && e.path().filename().string().rfind("cell_", 0) == 0)
      cells.push_back(e.path().filename().string());
  std::sort(cells.begin(), cells.end());
  return cells;
}

// summary.csv without its CPU-time columns (the only values that differ between executions).
std::string summary_without_timings(const fs::path& out) {
  const auto rows = parse_csv(slurp(out / "summary.csv"));
  std::vector<size_t> keep;
  for (size_t i = 0; i < rows.at(0).size(); ++i)
    if (rows[0][i].find("cpu_s") == std::string::npos) keep.push_back(i);
  std::string text;
  for (const auto& row : rows) {
    for (size_t k : keep) text += (k < row.size() ? row[k] : "") + ",";
    text += "\n";
  }
  return text;
}

// The per-cell results of two sweep folders are identical: raw.csv byte for byte, and the tidy
// summary apart from its timings.
void expect_same_results(const fs::path& a, const fs::path& b) {
  const auto cells = cell_folders(a);
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells, cell_folders(b));
  for (const auto& c : cells) {
    const std::string raw = slurp(a / c / "raw.csv");
    EXPECT_GT(raw.size(), 100u) << c;
    EXPECT_EQ(raw, slurp(b / c / "raw.csv")) << c;
    EXPECT_EQ(slurp(a / c / "config.toml"), slurp(b / c / "config.toml")) << c;
  }
  EXPECT_EQ(summary_without_timings(a), summary_without_timings(b));
  EXPECT_EQ(slurp(a / "cells.csv"), slurp(b / "cells.csv"));
  EXPECT_EQ(slurp(b / "STATUS").rfind("complete", 0), 0u) << slurp(b / "STATUS");
}

std::string mpi_missing() {
  if (!sweep_mpi_built()) return "this build has no MPI (CIPG_WITH_MPI=OFF)";
  if (testing::find_on_path("mpirun").empty()) return "mpirun is not installed";
  return "";
}

// Open MPI's dlopen'd components leak at exit (unloaded modules, no symbols to suppress), so under
// AddressSanitizer leak detection is switched off for processes that start MPI; every other check
// (ASan, UBSan) stays on.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif

std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"mpirun", "--allow-run-as-root", "-n", std::to_string(ranks)};
  if (kAsan) argv.insert(argv.end(), {"-x", "ASAN_OPTIONS=detect_leaks=0"});
  if (ranks > 2) argv.push_back("--oversubscribe");
  argv.push_back(CIPG_EXE);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

size_t count_records(const fs::path& out) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& c : cell_folders(out))
    if (fs::exists(out / c / "runs", ec))
      for (const auto& e : fs::directory_iterator(out / c / "runs", ec)) n += e.path().extension() == ".json";
  return n;
}

// Identity of every record file (inode and modification time): unchanged means never rewritten.
std::map<std::string, std::pair<ino_t, long long>> record_stamps(const fs::path& out) {
  std::map<std::string, std::pair<ino_t, long long>> stamps;
  for (const auto& c : cell_folders(out)) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / c / "runs", ec)) {
      struct stat st {};
      if (stat(e.path().c_str(), &st) == 0)
        stamps[e.path().string()] = {st.st_ino, static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL +
                                                    st.st_mtim.tv_nsec};
    }
  }
  return stamps;
}

// Waits (up to 60 s) until no process has `needle` in its command line; true if none is left.
bool wait_until_no_process_mentions(const std::string& needle) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    bool found = false;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc", ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
      std::string cmdline = slurp(e.path() / "cmdline");
      std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
      found = found || cmdline.find(needle) != std::string::npos;
    }
    if (!found) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Starts `argv`, waits until `min_records` run records exist under `out`, then sends `signal` to
// its process group; returns the exit code, or -1 if the job finished before it was signalled.
int interrupt_after_records(const std::vector<std::string>& argv, const fs::path& out, size_t min_records,
                            int signal, const std::string& log_dir) {
  const int pid = testing::spawn_command(argv, log_dir + "/log.out", log_dir + "/log.err");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return -1;
    if (count_records(out) >= min_records) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-pid, signal);
  return testing::wait_command(pid);
}

// ---------------------------------------------------------------------------------------------
TEST(SweepPlan, GridTimesRandomSamplesInTheFilesOrderWithDerivedSeeds) {
  const SweepPlan plan = parse_sweep(kSweep, "test.toml");
  ASSERT_EQ(plan.axes.size(), 3u);
  EXPECT_EQ(plan.axes[0].name, "algorithm");
  EXPECT_EQ(plan.axes[1].name, "env_params.thrust_gain");
  EXPECT_EQ(plan.axes[2].name, "beta0");
  EXPECT_EQ(plan.axes[2].kind, SweepAxis::Kind::kUniform);
  ASSERT_EQ(plan.cells.size(), 8u);
  EXPECT_EQ(plan.total_runs(), 16u);
  EXPECT_EQ(plan.seed, 11u);
  std::set<unsigned long long> seeds;
  for (const SweepCell& c : plan.cells) {
    const size_t i = static_cast<size_t>(c.index);
    // the first axis varies slowest, the random sample fastest
    EXPECT_EQ(c.values[0], i < 4 ? "cipg-frrc" : "c-pg");
    EXPECT_EQ(c.values[1], (i / 2) % 2 == 0 ? "0.001" : "0.0015");
    EXPECT_EQ(c.values[2], plan.cells[i % 2].values[2]) << "sample k draws the same beta0 in every grid cell";
    EXPECT_EQ(c.spec.algorithm, c.values[0]);
    EXPECT_EQ(c.spec.env_params.at("thrust_gain"), c.values[1]);
    const double beta0 = c.spec.algorithm_params.as<ActorCriticParams>().beta0;
    EXPECT_EQ(format_double(beta0), c.values[2]);
    EXPECT_GE(beta0, 0.05);
    EXPECT_LE(beta0, 0.5);
    EXPECT_EQ(c.spec.runs, 2);
    EXPECT_EQ(c.spec.protocol.samples_per_iteration, 200);
    EXPECT_EQ(c.identity, "algorithm=" + c.values[0] + ";beta0=" + c.values[2] + ";env_params.thrust_gain=" + c.values[1]);
    EXPECT_EQ(c.spec.seed, sweep_cell_seed(11, c.identity));
    seeds.insert(c.spec.seed);
  }
  EXPECT_NE(plan.cells[0].values[2], plan.cells[1].values[2]);
  EXPECT_EQ(seeds.size(), 8u);
  EXPECT_EQ(plan.cells[7].folder, "cell_007");
  EXPECT_EQ(plan.first_unit[3], 6u);
}

// A cell's seed and configuration depend on its own values only: reordering the axes or adding
// values (cells) leaves every existing cell's experiment unchanged.
TEST(SweepPlan, CellsDependOnlyOnTheirOwnValues) {
  const SweepPlan a = parse_sweep(kSweep, "a.toml");
  std::string reordered = kSweep;
  const std::string grid = "algorithm = [\"cipg-frrc\", \"c-pg\"]\n\"env_params.thrust_gain\" = [0.001, 0.0015]\n";
  reordered.replace(reordered.find(grid), grid.size(),
                    "\"env_params.thrust_gain\" = [0.002, 0.0015, 1e-3]\nalgorithm = [\"c-pg\", \"rlstd-pg\", \"cipg-frrc\"]\n");
  const SweepPlan b = parse_sweep(reordered, "b.toml");
  EXPECT_EQ(b.cells.size(), 18u);
  std::map<std::string, std::string> configs;
  for (const auto& c : b.cells) configs[c.identity] = experiment_config_toml(c.spec);
  for (const auto& c : a.cells) {
    ASSERT_TRUE(configs.count(c.identity)) << c.identity;
    EXPECT_EQ(configs[c.identity], experiment_config_toml(c.spec)) << c.identity;
  }
}

TEST(SweepPlan, SeedAxisValuesAreTheCellsSeeds) {
  const SweepPlan plan = parse_sweep("env = \"chain\"\nalgorithm = \"c-pg\"\nseed = 9\n[sweep.grid]\nseed = [3, 4, 5]\n", "s.toml");
  ASSERT_EQ(plan.cells.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(plan.cells[static_cast<size_t>(i)].spec.seed, 3u + static_cast<unsigned>(i));
  EXPECT_EQ(plan.seed, 9u);
}

// cells.csv names every column once: a `runs` (or `seed`) axis is the cell's runs (seed) column,
// not a second column beside it (issue 14, class 8).
TEST(SweepPlan, CellsCsvHasOneRunsAndOneSeedColumnWhenTheyAreAxes) {
  const SweepPlan plan = parse_sweep(
      "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 3\n[sweep.grid]\nruns = [1, 2]\ncritic_xi = [1e-4, 1e-3]\n"
      "seed = [5, 6]\n",
      "r.toml");
  ASSERT_EQ(plan.cells.size(), 8u);
  const std::string dir = make_temp_dir("sweep_cells_csv");
  write_sweep_cells(plan, dir);
  const auto rows = parse_csv(slurp(fs::path(dir) / "cells.csv"));
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"cell", "folder", "seed", "critic_xi", "runs"}));
  for (size_t i = 1; i < rows.size(); ++i) {
    const SweepCell& cell = plan.cells[i - 1];
    ASSERT_EQ(rows[i].size(), 5u) << i;
    EXPECT_EQ(rows[i][2], std::to_string(cell.spec.seed));
    EXPECT_EQ(rows[i][3], cell.values[1]);
    EXPECT_EQ(rows[i][4], std::to_string(cell.spec.runs));
    EXPECT_EQ(rows[i][4], cell.values[0]) << "the runs axis value is the runs column";
    EXPECT_EQ(rows[i][2], cell.values[2]) << "the seed axis value is the seed column";
  }
  EXPECT_EQ(rows[1][4], "1");
  EXPECT_EQ(rows[8][4], "2");
  // without those axes the layout is unchanged: seed, each axis, runs
  write_sweep_cells(parse_sweep(kSweep, "s.toml"), dir);
  EXPECT_EQ(parse_csv(slurp(fs::path(dir) / "cells.csv"))[0],
            (std::vector<std::string>{"cell", "folder", "seed", "algorithm", "env_params.thrust_gain", "beta0", "runs"}));
  fs::remove_all(dir);
}

TEST(SweepPlan, RandomDrawsAreSeededInRangeAndLogUniform) {
  const std::string text =
      "env = \"chain\"\nalgorithm = \"c-pg\"\n[sweep.random]\nsamples = 200\nseed = 4\n"
      "[sweep.random.log_uniform]\nsamples_per_iteration = [100, 10000]\n[sweep.random.uniform]\ngamma = [0.5, 0.9]\n";
  const SweepPlan a = parse_sweep(text, "r.toml"), b = parse_sweep(text, "r.toml");
  std::string other = text;
  other.replace(other.find("seed = 4"), 8, "seed = 5");
  const SweepPlan c = parse_sweep(other, "r.toml");
  ASSERT_EQ(a.cells.size(), 200u);
  int below_geometric_mean = 0, differ = 0;
  double gamma_sum = 0;
  for (size_t i = 0; i < a.cells.size(); ++i) {
    const auto& p = a.cells[i].spec.protocol;
    EXPECT_GE(p.samples_per_iteration, 100);
    EXPECT_LE(p.samples_per_iteration, 10000);
    EXPECT_GE(p.gamma, 0.5);
    EXPECT_LE(p.gamma, 0.9);
    EXPECT_EQ(experiment_config_toml(a.cells[i].spec), experiment_config_toml(b.cells[i].spec));
    below_geometric_mean += p.samples_per_iteration < 1000;
    gamma_sum += p.gamma;
    differ += p.gamma != c.cells[i].spec.protocol.gamma;
  }
  // log-uniform on [100, 10000]: half the mass below 1000 (binomial sd 7 of 200)
  EXPECT_NEAR(below_geometric_mean, 100, 30);
  EXPECT_NEAR(gamma_sum / 200, 0.7, 0.03);  // uniform mean, sd 0.0082
  EXPECT_GT(differ, 190);
}

TEST(SweepPlan, EveryShippedSweepFileParses) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CIPG_SOURCE_DIR) / "configs" / "sweeps")) {
    if (entry.path().extension() != ".toml") continue;
    const SweepPlan plan = load_sweep(entry.path());
    EXPECT_GT(plan.cells.size(), 1u) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 1);
  const SweepPlan plan = load_sweep(fs::path(CIPG_SOURCE_DIR) / "configs/sweeps/chain-regularization.toml");
  EXPECT_EQ(plan.cells.size(), 64u);
  EXPECT_EQ(plan.total_runs(), 640u);
}

// ---------------------------------------------------------------------------------------------
struct BadSweep {
  std::string name, text, message;
};
void PrintTo(const BadSweep& b, std::ostream* os) { *os << b.name; }
class SweepErrors : public ::testing::TestWithParam<BadSweep> {};

const std::string kBase = "env = \"chain\"\nalgorithm = \"c-pg\"\n";

TEST_P(SweepErrors, NameTheFileTheKeyAndWhatIsValid) {
  try {
    parse_sweep(GetParam().text, "bad.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.toml", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sweep, SweepErrors,
    ::testing::Values(
        BadSweep{"no_sweep_section", kBase, "bad.toml: no [sweep] section"},
        BadSweep{"no_axes", kBase + "[sweep]\n", "bad.toml: [sweep] names no axes"},
        BadSweep{"unknown_section", kBase + "[sweep.grids]\ncritic_xi = [1]\n",
                 "bad.toml: unknown key 'sweep.grids'; valid keys in [sweep]: grid, random"},
        BadSweep{"unknown_random_section", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.normal]\nbeta0 = [0, 1]\n",
                 "unknown key 'sweep.random.normal'; valid keys in [sweep.random]: samples, seed, uniform, log_uniform"},
        BadSweep{"unknown_base_key", kBase + "epochs = 3\n[sweep.grid]\ncritic_xi = [0.1]\n",
                 "bad.toml: unknown key 'epochs'; valid keys"},
        BadSweep{"unknown_axis", kBase + "[sweep.grid]\nlearning_rate = [1, 2]\n",
                 "bad.toml: unknown axis 'sweep.grid.learning_rate'; valid axes: env, backend, algorithm, "
                 "env_params.num_states"},
        BadSweep{"unknown_env_axis", kBase + "[sweep.grid]\n\"env_params.slip\" = [0.1]\n",
                 "unknown axis 'sweep.grid.\"env_params.slip\"'; valid axes"},
        BadSweep{"empty_axis", kBase + "[sweep.grid]\ncritic_xi = []\n",
                 "bad.toml: sweep.grid.critic_xi is empty; give at least one value"},
        BadSweep{"not_an_array", kBase + "[sweep.grid]\ncritic_xi = 0.1\n",
                 "sweep.grid.critic_xi has a floating-point value; expected an array of values, each a finite number"},
        BadSweep{"wrong_type", kBase + "[sweep.grid]\ncritic_xi = [0.1, \"big\"]\n",
                 "bad.toml: sweep.grid.critic_xi[1] has a string value; expected a finite number in [1e-300, "},
        BadSweep{"wrong_type_choice", kBase + "[sweep.grid]\nalgorithm = [\"c-pg\", 3]\n",
                 "sweep.grid.algorithm[1] has an integer value; expected an algorithm name (one of: c-pg, rlstd-pg, cipg-rrc, cipg-frrc)"},
        BadSweep{"wrong_type_boolean", kBase + "[sweep.grid]\neval_greedy = [1]\n",
                 "sweep.grid.eval_greedy[0] has an integer value; expected true or false"},
        BadSweep{"wrong_type_env", kBase + "[sweep.grid.env_params]\nreward_timing = [1]\n",
                 "sweep.grid.env_params.reward_timing[0] has an integer value; expected one of: entered, left"},
        BadSweep{"out_of_range", kBase + "[sweep.grid]\ngamma = [0.5, 1.5]\n",
                 "bad.toml: sweep.grid.gamma[1]: parameter 'gamma' = '1.5' is invalid; expected a finite number in [0, 1]"},
        BadSweep{"env_out_of_range", kBase + "[sweep.grid]\n\"env_params.num_states\" = [1]\n",
                 "bad.toml: sweep cell_000 (env_params.num_states=1): "},
        BadSweep{"unknown_algorithm", kBase + "[sweep.grid]\nalgorithm = [\"ppo\"]\n",
                 "sweep.grid.algorithm[0]: unknown algorithm 'ppo'"},
        BadSweep{"duplicate_value", kBase + "[sweep.grid]\ncritic_xi = [1e-3, 0.001]\n",
                 "sweep.grid.critic_xi lists the value 0.001 twice; give each value once"},
        BadSweep{"duplicate_axis", kBase + "[sweep.grid]\nbeta0 = [0.1]\n[sweep.random]\nsamples = 2\n"
                                           "[sweep.random.uniform]\nbeta0 = [0.1, 0.2]\n",
                 "axis 'beta0' is given twice (sweep.grid.beta0 and sweep.random.uniform.beta0); give each axis once"},
        BadSweep{"duplicate_env_axis", kBase + "[sweep.grid]\n\"env_params.num_states\" = [10]\nenv_params.num_states = [12]\n",
                 "axis 'env_params.num_states' is given twice (sweep.grid.\"env_params.num_states\" and "
                 "sweep.grid.env_params.num_states)"},
        BadSweep{"duplicate_toml_key", kBase + "[sweep.grid]\nbeta0 = [0.1]\nbeta0 = [0.2]\n", "bad.toml: not valid TOML"},
        BadSweep{"low_above_high", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.uniform]\nbeta0 = [1.0, 0.1]\n",
                 "bad.toml: sweep.random.uniform.beta0 = [1, 0.1] has low > high; give [low, high] with low <= high"},
        BadSweep{"log_of_zero", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.log_uniform]\ncritic_xi = [0, 1]\n",
                 "sweep.random.log_uniform.critic_xi = [0, 1]: log_uniform needs 0 < low <= high"},
        BadSweep{"range_shape", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.uniform]\nbeta0 = [0.1]\n",
                 "sweep.random.uniform.beta0 must be a range [low, high] of two finite numbers"},
        BadSweep{"range_beyond_valid", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.uniform]\ngamma = [0.5, 2]\n",
                 "sweep.random.uniform.gamma (high): parameter 'gamma' = '2' is invalid; expected a finite number in [0, 1]"},
        BadSweep{"random_choice", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.uniform]\nalgorithm = [0, 1]\n",
                 "'algorithm' is not a numeric parameter and cannot be sampled; list its values in [sweep.grid]"},
        BadSweep{"random_integer_bounds", kBase + "[sweep.random]\nsamples = 2\n[sweep.random.uniform]\nruns = [1.5, 4]\n",
                 "'runs' is an integer parameter; give integer bounds"},
        BadSweep{"random_without_samples", kBase + "[sweep.random.uniform]\nbeta0 = [0.1, 0.2]\n",
                 "sweep.random.samples is required"},
        BadSweep{"random_without_ranges", kBase + "[sweep.random]\nsamples = 3\n", "[sweep.random] has no ranges"},
        BadSweep{"samples_type", kBase + "[sweep.random]\nsamples = \"8\"\n[sweep.random.uniform]\nbeta0 = [0.1, 0.2]\n",
                 "sweep.random.samples must be an integer in [1, 100000]"},
        BadSweep{"syntax", kBase + "[sweep.grid\n", "bad.toml: not valid TOML"}),
    [](const ::testing::TestParamInfo<BadSweep>& param_info) { return param_info.param.name; });

TEST(SweepCli, BadSweepFileExitsWithCodeTwoNamingTheFile) {
  const std::string dir = make_temp_dir("sweep_bad");
  write_text(dir + "/bad.toml", kBase + "[sweep.grid]\nlearning_rate = [1, 2]\n");
  const auto r = run_cipg({"sweep", dir + "/bad.toml", "-o", dir + "/out"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + "/bad.toml: unknown axis 'sweep.grid.learning_rate'; valid axes: env,"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  const auto shard = run_cipg({"sweep", dir + "/bad.toml", "--shard", "2/2"});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard '2/2' is invalid; expected i/N with integers 0 <= i < N"), std::string::npos)
      << shard.err;
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// A local sweep: the layout, the tidy summary's meaning (recomputed from the cells' raw.csv), the
// figures, and no MPI start-up (no launcher, so no MPI_Init and nothing printed by MPI).
TEST(SweepLocal, WritesCellsTidySummaryAndFigures) {
  const std::string dir = make_temp_dir("sweep_local");
  write_text(dir + "/s.toml", kSweep);
  const auto r = run_cipg({"sweep", dir + "/s.toml", "--quiet", "-o", dir + "/out"});  // no progress lines
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "cipg: sweep of 8 cells: 16 runs (16 computed, 0 reused); results in " + dir + "/out\n");
  const fs::path out = fs::path(dir) / "out";
  EXPECT_EQ(slurp(out / "STATUS"), "complete: 8 cells, 16 runs\n");
  EXPECT_EQ(slurp(out / "sweep.toml"), kSweep);
  for (const char* f : {"cells.csv", "summary.csv", "figures/mean_steps-vs-beta0.png", "figures/success_rate-vs-algorithm.svg",
                        "figures/theta_norm-vs-env_params_thrust_gain.png", "cell_000/raw.csv", "cell_007/summary.csv",
                        "cell_003/figures/mean_steps.png", "cell_005/policies/run_001.json", "cell_006/runs/run_000.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  const auto rows = parse_csv(slurp(out / "summary.csv"));
  ASSERT_EQ(rows.size(), 1u + 8 * 5);  // one row per cell and metric
  const std::vector<std::string> header = rows[0];
  EXPECT_EQ(header, (std::vector<std::string>{"cell", "folder", "algorithm", "env_params.thrust_gain", "beta0", "seed",
                                              "metric", "runs_used", "runs_excluded", "final_iteration", "final_mean",
                                              "final_lo", "final_hi", "average_mean", "average_lo", "average_hi",
                                              "train_cpu_s", "eval_cpu_s"}));
  const SweepPlan plan = parse_sweep(kSweep, "s.toml");
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const SweepCell& cell = plan.cells.at(std::stoul(row[0]));
    EXPECT_EQ(row[1], cell.folder);
    EXPECT_EQ(row[2], cell.values[0]);
    EXPECT_EQ(row[4], cell.values[2]);
    EXPECT_EQ(row[5], std::to_string(cell.spec.seed));
    // recompute the metric's final and iteration-averaged means from the cell's raw.csv
    const auto raw = parse_csv(slurp(out / cell.folder / "raw.csv"));
    const size_t col = static_cast<size_t>(std::find(raw[0].begin(), raw[0].end(), row[6]) - raw[0].begin());
    ASSERT_LT(col, raw[0].size()) << row[6];
    std::map<std::string, std::vector<double>> per_run;
    std::vector<double> finals;
    for (size_t k = 1; k < raw.size(); ++k) {
      const double v = raw[k][col].empty() ? std::nan("") : std::stod(raw[k][col]);
      per_run[raw[k][0]].push_back(v);
      if (raw[k][2] == "2") finals.push_back(v);
    }
    std::vector<double> averages;
    for (const auto& [run, v] : per_run) {
      double s = 0;
      for (double x : v) s += x;
      averages.push_back(s / static_cast<double>(v.size()));
    }
    const MeanInterval f = mean_interval(finals), a = mean_interval(averages);
    EXPECT_EQ(row[7], "2");
    EXPECT_NEAR(std::stod(row[10]), f.mean, 1e-12 * (1 + std::fabs(f.mean))) << row[6];
    EXPECT_NEAR(std::stod(row[11]), f.low, 1e-9 * (1 + std::fabs(f.low))) << row[6];
    EXPECT_NEAR(std::stod(row[13]), a.mean, 1e-12 * (1 + std::fabs(a.mean))) << row[6];
    EXPECT_NEAR(std::stod(row[15]), a.high, 1e-9 * (1 + std::fabs(a.high))) << row[6];
  }
  fs::remove_all(dir);
}

// A cell run alone from its config.toml reproduces the sweep's cell exactly.
TEST(SweepIdentity, CellRunAloneEqualsTheSweepsCell) {
  const std::string dir = make_temp_dir("sweep_alone");
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures"}).exit_code, 0);
  for (const char* cell : {"cell_000", "cell_005"}) {
    const std::string alone = dir + "/alone_" + cell;
    const auto r = run_cipg({"run", "--config", dir + "/out/" + cell + "/config.toml", "-o", alone, "--no-progress"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(slurp(alone + "/raw.csv"), slurp(dir + "/out/" + cell + "/raw.csv")) << cell;
    EXPECT_EQ(slurp(alone + "/config.toml"), slurp(dir + "/out/" + cell + "/config.toml")) << cell;
  }
  fs::remove_all(dir);
}

TEST(SweepIdentity, ShardsMergedEqualTheLocalSweep) {
  const std::string dir = make_temp_dir("sweep_shards");
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/local", "--no-figures", "-j", "1"}).exit_code, 0);
  for (int i = 0; i < 3; ++i) {
    const auto r = run_cipg({"sweep", dir + "/s.toml", "--shard", std::to_string(i) + "/3", "-o",
                             dir + "/shard" + std::to_string(i), "--no-figures"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(slurp(dir + "/shard" + std::to_string(i) + "/SHARD"), std::to_string(i) + "/3\n");
  }
  EXPECT_EQ(slurp(dir + "/shard1/STATUS").rfind("shard 1/3 complete: holds ", 0), 0u);
  // a shard holds its slice: global run index (cell-major) mod 3 == 1
  EXPECT_TRUE(fs::exists(dir + "/shard1/cell_000/runs/run_001.json"));
  EXPECT_FALSE(fs::exists(dir + "/shard1/cell_000/runs/run_000.json"));
  EXPECT_FALSE(fs::exists(dir + "/shard1/summary.csv"));
  EXPECT_FALSE(fs::exists(dir + "/shard1/cell_001")) << "units 2 and 3 belong to shards 2 and 0";
  EXPECT_EQ(slurp(dir + "/shard1/cell_000/STATUS"),
            "partial: this folder holds runs 1 of 2 (one shard of a sweep; `cipg sweep merge` combines the shards)\n");
  // merging without every shard names the missing one
  auto r = run_cipg({"sweep", "merge", dir + "/merged", dir + "/shard0", dir + "/shard2", "--no-figures"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("runs are in none of the given folders (cell_000 run 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("they belong to shard 1/3 (not given)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/merged"));
  r = run_cipg({"sweep", "merge", dir + "/merged", dir + "/shard2", dir + "/shard0", dir + "/shard1", "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/merged/SHARD"));
  expect_same_results(dir + "/local", dir + "/merged");
  EXPECT_EQ(slurp(dir + "/merged/cell_004/runs/run_001.json"), slurp(dir + "/shard" + std::to_string((4 * 2 + 1) % 3) +
                                                                     "/cell_004/runs/run_001.json"));
  fs::remove_all(dir);
}

void mpi_equals_local(int ranks) {
  const std::string dir = make_temp_dir("sweep_mpi" + std::to_string(ranks));
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/local", "--no-figures"}).exit_code, 0);
  const auto r = run_command(mpirun(ranks, {"sweep", dir + "/s.toml", "-o", dir + "/mpi", "--no-figures"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("cipg: sweep of 8 cells on " + std::to_string(ranks) + " MPI ranks x "), std::string::npos)
      << r.err;
  // every run was computed exactly once, by some rank
  const size_t at = r.err.find("runs computed per rank:");
  ASSERT_NE(at, std::string::npos) << r.err;
  std::istringstream counts(r.err.substr(at + 23, r.err.find(')', at) - at - 23));
  int n = 0, total = 0, listed = 0;
  while (counts >> n) {
    total += n;
    ++listed;
  }
  EXPECT_EQ(listed, ranks);
  EXPECT_EQ(total, 16);
  expect_same_results(dir + "/local", dir + "/mpi");
  fs::remove_all(dir);
}

TEST(SweepIdentity, TwoMpiRanksEqualTheLocalSweep) {
  if (const std::string why = mpi_missing(); !why.empty()) GTEST_SKIP() << why;
  mpi_equals_local(2);
}

TEST(SweepIdentity, ThreeOversubscribedMpiRanksEqualTheLocalSweep) {
  if (const std::string why = mpi_missing(); !why.empty()) GTEST_SKIP() << why;
  mpi_equals_local(3);
}

// --mpi on without a launcher: an Open MPI singleton (one rank), same results.
TEST(SweepIdentity, MpiSingletonEqualsTheLocalSweep) {
  if (!sweep_mpi_built()) GTEST_SKIP() << "this build has no MPI (CIPG_WITH_MPI=OFF)";
  // It used to end "interrupted" (exit 130) 1 time in 3 to 5 under load: no signal was sent (the
  // message named no sender); rank 0's pool looked idle while its last result was still untaken,
  // and a singleton has no other rank to wait for (sweeps/sweep_mpi.cc, LocalPool::idle).
  const std::string dir = make_temp_dir("sweep_singleton");
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/local", "--no-figures"}).exit_code, 0);
  std::vector<std::string> argv = {"env", kAsan ? "ASAN_OPTIONS=detect_leaks=0" : "CIPG_TEST=1", CIPG_EXE, "sweep",
                                   dir + "/s.toml", "-o", dir + "/mpi", "--no-figures", "--mpi", "on", "-j", "2"};
  const auto r = run_command(argv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("on 1 MPI rank x 2 threads (runs computed per rank: 16)"), std::string::npos) << r.err;
  expect_same_results(dir + "/local", dir + "/mpi");
  fs::remove_all(dir);
}

// Several singletons at once, each in its own session (as under CTest, with load): every one
// completes. Before the fix of LocalPool::idle, 2 of 24 such sweeps ended "interrupted" (exit 130)
// with their last run missing, on a loaded 2-core machine.
TEST(SweepIdentity, ConcurrentMpiSingletonsAllComplete) {
  if (!sweep_mpi_built()) GTEST_SKIP() << "this build has no MPI (CIPG_WITH_MPI=OFF)";
  const std::string dir = make_temp_dir("sweep_singletons");
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/local", "--no-figures", "-q"}).exit_code, 0);
  for (int round = 0; round < 2; ++round) {
    std::vector<int> pids;
    for (int k = 0; k < 3; ++k) {
      const std::string name = dir + "/mpi" + std::to_string(round) + std::to_string(k);
      pids.push_back(testing::spawn_command({"env", kAsan ? "ASAN_OPTIONS=detect_leaks=0" : "CIPG_TEST=1", CIPG_EXE,
                                             "sweep", dir + "/s.toml", "-o", name, "--no-figures", "--mpi", "on", "-j",
                                             "2", "-q"},
                                            name + ".out", name + ".err"));
    }
    for (int k = 0; k < 3; ++k) {
      const std::string name = dir + "/mpi" + std::to_string(round) + std::to_string(k);
      EXPECT_EQ(testing::wait_command(pids[static_cast<size_t>(k)]), 0) << slurp(name + ".err");
      expect_same_results(dir + "/local", name);
    }
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// SIGTERM mid-way: exit 130, STATUS says what is missing; --resume computes only that, never
// rewrites a record, and gives the uninterrupted result.
TEST(SweepResume, TerminatedLocalSweepResumesToTheUninterruptedResult) {
  const std::string dir = make_temp_dir("sweep_sigterm");
  write_text(dir + "/s.toml", kSlowSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/ref", "--no-figures"}).exit_code, 0);
  const std::vector<std::string> args = {CIPG_EXE, "sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures", "-j", "2"};
  const int code = interrupt_after_records(args, dir + "/out", 4, SIGTERM, dir);
  if (code == -1) FAIL() << "the sweep finished before it could be interrupted; make the sweep longer";
  EXPECT_EQ(code, 130) << slurp(dir + "/log.err");
  EXPECT_EQ(slurp(dir + "/out/STATUS").rfind("incomplete: ", 0), 0u) << slurp(dir + "/out/STATUS");
  const auto before = record_stamps(dir + "/out");
  ASSERT_GE(before.size(), 4u);
  ASSERT_LT(before.size(), 32u);
  std::vector<std::string> again(args.begin() + 1, args.end());
  again.push_back("--resume");
  const auto r = run_cipg(again);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(std::to_string(32 - before.size()) + " computed, " + std::to_string(before.size()) + " reused"),
            std::string::npos)
      << r.err;
  const auto after = record_stamps(dir + "/out");
  for (const auto& [path, stamp] : before) EXPECT_EQ(after.at(path), stamp) << path << " was rewritten";
  expect_same_results(dir + "/ref", dir + "/out");
  fs::remove_all(dir);
}

// SIGKILL of the whole mpirun job (no chance to clean up): resuming under mpirun finishes it.
TEST(SweepResume, KilledMpiJobResumesToTheUninterruptedResult) {
  if (const std::string why = mpi_missing(); !why.empty()) GTEST_SKIP() << why;
  const std::string dir = make_temp_dir("sweep_sigkill");
  write_text(dir + "/s.toml", kSlowSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/ref", "--no-figures"}).exit_code, 0);
  const std::vector<std::string> args = {"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures"};
  const int code = interrupt_after_records(mpirun(2, args), dir + "/out", 4, SIGKILL, dir);
  if (code == -1) FAIL() << "the sweep finished before it could be killed; make the sweep longer";
  EXPECT_EQ(code, 128 + SIGKILL);
  // Open MPI puts each rank in its own process group: the orphaned ranks notice that mpirun is
  // gone and exit by themselves (within about a second here)
  ASSERT_TRUE(wait_until_no_process_mentions(dir + "/out"));
  const size_t kept = count_records(dir + "/out");
  ASSERT_LT(kept, 32u);
  std::vector<std::string> again = args;
  again.push_back("--resume");
  const auto r = run_command(mpirun(2, again));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(" reused)"), std::string::npos) << r.err;
  expect_same_results(dir + "/ref", dir + "/out");
  fs::remove_all(dir);
}

TEST(SweepResume, RefusesADifferentSweepOrShard) {
  const std::string dir = make_temp_dir("sweep_refuse");
  write_text(dir + "/s.toml", kSweep);
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures", "--shard", "0/2"}).exit_code, 0);
  auto r = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already holds results; pass --resume"), std::string::npos) << r.err;
  r = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures", "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("it holds shard 0/2, not an unsharded sweep"), std::string::npos) << r.err;
  std::string changed = kSweep;
  changed.replace(changed.find("seed = 11"), 9, "seed = 12");
  write_text(dir + "/t.toml", changed);
  r = run_cipg({"sweep", dir + "/t.toml", "-o", dir + "/out", "--no-figures", "--resume", "--shard", "0/2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("its sweep.toml defines different cells (cell_000 differs)"), std::string::npos) << r.err;
  // the same shard resumes (nothing to do) and keeps its records
  r = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures", "--resume", "--shard", "0/2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("(0 computed, 8 reused)"), std::string::npos) << r.err;
  // while another process holds the folder, nothing may write into it
  {
    const SweepFolderLock held(dir + "/out");
    r = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/out", "--no-figures", "--resume", "--shard", "0/2"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("'" + dir + "/out' is in use by another cipg process (pid " + std::to_string(getpid()) + ")"),
              std::string::npos)
        << r.err;
  }
  // --resume into an absent folder starts afresh (what a job array's first attempt does)
  r = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/fresh", "--no-figures", "--resume", "--shard", "1/2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("(8 computed, 0 reused)"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
