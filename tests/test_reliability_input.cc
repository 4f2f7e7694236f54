// Reliability of input: every file cipg writes reads back exactly over the full range of each
// value (seeds up to 2^64 - 1, reals to DBL_MAX and the denormals, -0.0), out-of-range and
// malformed flag values are refused, and nesting and size are bounded before any parser runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "algorithms/algorithm.h"
#include "algorithms/features.h"
#include "core/error.h"
#include "core/params.h"
#include "envs/registry.h"
#include "experiments/results_io.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;

const std::vector<std::string> kSeeds = {"0",
                                         "1",
                                         "9007199254740991",     // 2^53 - 1
                                         "9007199254740992",     // 2^53
                                         "9007199254740993",     // 2^53 + 1
                                         "9223372036854775807",  // 2^63 - 1
                                         "9223372036854775808",  // 2^63
                                         "18446744073709551615"};  // 2^64 - 1

const std::vector<double> kReals = {0.0,
                                    -0.0,
                                    1.0,
                                    -1.0,
                                    0.1,
                                    1e-308,
                                    DBL_MIN,
                                    std::numeric_limits<double>::denorm_min(),
                                    -std::numeric_limits<double>::denorm_min(),
                                    2.2250738585072009e-308,  // the largest denormal
                                    DBL_MAX,
                                    -DBL_MAX,
                                    9223372036854775808.0,    // 2^63: its shortest text is 19 digits
                                    -9223372036854775808.0,
                                    1.2345678901234567e19,    // 20 digits, beyond int64
                                    123456789012345680.0,
                                    9007199254740993.0,
                                    1e300,
                                    1e-300};

// Candidate texts for a parameter: the boundary values of its kind and of its range. Values the
// parameter refuses are skipped by the callers.
std::vector<std::string> candidates(const ParamSpec& s) {
  std::vector<std::string> out;
  switch (s.kind) {
    case ParamSpec::Kind::kInteger:
      if (s.unsigned64) return kSeeds;
      for (long long v : {static_cast<long long>(INT_MIN), INT_MIN + 1LL, -1LL, 0LL, 1LL, 2LL,
                          static_cast<long long>(INT_MAX), 2000000000LL})
        out.push_back(std::to_string(v));
      if (std::isfinite(s.range.min)) out.push_back(std::to_string(static_cast<long long>(s.range.min)));
      if (std::isfinite(s.range.max)) out.push_back(std::to_string(static_cast<long long>(s.range.max)));
      return out;
    case ParamSpec::Kind::kReal:
      for (double v : kReals) out.push_back(format_double(v));
      for (double b : {s.range.min, s.range.max}) {
        if (!std::isfinite(b)) continue;
        out.push_back(format_double(b));
        out.push_back(format_double(std::nextafter(b, 0.0)));
        out.push_back(format_double(std::nextafter(b, b < 0 ? -DBL_MAX : DBL_MAX)));
      }
      return out;
    case ParamSpec::Kind::kBoolean:
      return {"true", "false"};
    case ParamSpec::Kind::kChoice:
      return s.choices;
  }
  return out;
}

// The resolved values of a spec as text (format_double is exact and tells -0 from 0).
std::vector<std::pair<std::string, std::string>> resolved(ExperimentSpec spec) {
  ParamList list;
  spec.bind(list);
  auto values = list.ordered_values();
  for (const auto& kv : find_environment(spec.env, spec.backend).resolve(spec.env_params))
    values.emplace_back("env_params." + kv.first, kv.second);
  return values;
}

// Writes `spec` as config.toml text, reads it back, and expects the same resolved experiment.
void expect_round_trip(const ExperimentSpec& spec, const std::string& what) {
  const std::string text = experiment_config_toml(spec);
  ExperimentSpec back;
  try {
    back = parse_experiment_config(text, "roundtrip.toml");
  } catch (const InputError& e) {
    ADD_FAILURE() << what << ": the written configuration does not read back: " << e.what() << "\n" << text;
    return;
  }
  EXPECT_EQ(back.env, spec.env) << what;
  EXPECT_EQ(back.backend, spec.backend) << what;
  EXPECT_EQ(back.algorithm, spec.algorithm) << what;
  EXPECT_EQ(resolved(back), resolved(spec)) << what;
  EXPECT_EQ(experiment_config_toml(back), text) << what;
}

// config.toml: every experiment parameter and every environment parameter of every environment
// (all backends), over its boundary values, and every choice, reads back to the same experiment.
TEST(RoundTrip, ConfigurationOverTheFullRangeOfEveryParameter) {
  int checked = 0, checked_wide = 0;
  for (const auto& entry : environment_registry()) {
    for (const std::string& algorithm : algorithm_names()) {
      const ExperimentSpec base = make_experiment(entry.id, entry.backend, algorithm, {}, {});
      expect_round_trip(base, entry.id + "/" + entry.backend + "/" + algorithm);
      if (algorithm != algorithm_names().front()) continue;  // the parameters are the same for every algorithm
      ExperimentSpec probe = base;
      ParamList list;
      probe.bind(list);
      for (const ParamSpec& s : list.specs()) {
        for (const std::string& value : candidates(s)) {
          ExperimentSpec spec;
          try {
            spec = make_experiment(entry.id, entry.backend, algorithm, {}, {{s.name, value}});
          } catch (const InputError&) {
            continue;  // outside the parameter's range, or refused with the others
          }
          expect_round_trip(spec, entry.id + "/" + entry.backend + ": " + s.name + " = " + value);
          ++checked;
          if (s.unsigned64 && value.size() >= 19 && value > "9223372036854775807") ++checked_wide;
        }
      }
      for (const ParamSpec& s : entry.params()) {
        for (const std::string& value : candidates(s)) {
          ExperimentSpec spec;
          try {
            spec = make_experiment(entry.id, entry.backend, algorithm, {{s.name, value}}, {});
          } catch (const InputError&) {
            continue;
          }
          expect_round_trip(spec, entry.id + "/" + entry.backend + ": env_params." + s.name + " = " + value);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
  EXPECT_GT(checked_wide, 0);
}

// A seed from 2^63 on is written as a TOML string (TOML integers are int64); smaller seeds stay
// bare integers, as before. Both forms read back.
TEST(RoundTrip, WideSeedsAreTomlStrings) {
  ExperimentSpec spec = make_experiment("chain", "analytic", "c-pg", {}, {{"seed", "18446744073709551615"}});
  EXPECT_NE(experiment_config_toml(spec).find("\nseed = \"18446744073709551615\"\n"), std::string::npos);
  spec = make_experiment("chain", "analytic", "c-pg", {}, {{"seed", "9223372036854775807"}});
  EXPECT_NE(experiment_config_toml(spec).find("\nseed = 9223372036854775807\n"), std::string::npos);
  const std::string head = "env = \"chain\"\nalgorithm = \"c-pg\"\n";
  EXPECT_EQ(parse_experiment_config(head + "seed = \"9223372036854775808\"\n", "s.toml").seed, 9223372036854775808ULL);
  EXPECT_EQ(parse_experiment_config(head + "seed = \"5\"\n", "s.toml").seed, 5u);
  EXPECT_EQ(parse_experiment_config(head + "seed = 5\n", "s.toml").seed, 5u);
  for (const char* bad : {"seed = -1", "seed = \"18446744073709551616\"", "seed = \"0x10\"", "seed = \"\"",
                          "seed = \"-1\"", "seed = 1.5"}) {
    try {
      parse_experiment_config(head + bad + "\n", "s.toml");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.toml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("18446744073709551615"), std::string::npos) << e.what();
    }
  }
}

void expect_same_bits(double a, double b, const std::string& what) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_EQ(std::bit_cast<uint64_t>(a), std::bit_cast<uint64_t>(b)) << what << ": " << a << " vs " << b;
}

Eigen::MatrixXd boundary_matrix(Eigen::Index rows, Eigen::Index cols) {
  Eigen::MatrixXd u(rows, cols);
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i % rows, i / rows) = kReals[static_cast<size_t>(i) % kReals.size()];
  return u;
}

// Policy files: the embedded configuration (every seed) and the matrix (every boundary real) read
// back exactly.
TEST(RoundTrip, PolicyFilesOverTheFullRange) {
  const std::string dir = make_temp_dir("roundtrip_policy");
  for (const std::string& seed : kSeeds) {
    const ExperimentSpec spec = make_experiment("chain", "analytic", "cipg-rrc", {}, {{"seed", seed}});
    const auto env = make_environment(spec.env, spec.backend, spec.env_params);
    const auto features = make_feature_map(spec.features, env->spec());
    RunResult r;
    r.run = 7;
    r.seed = run_seed(spec, 7);
    r.iterations.resize(1);
    r.iterations[0].iteration = INT_MAX;
    const Eigen::MatrixXd u = boundary_matrix(features->dim(), env->spec().num_actions());
    r.final_policy = PolicyData{"gibbs", {}, {{"u", u}}};
    const fs::path path = policy_file_path(dir, 7);
    fs::create_directories(path.parent_path());
    write_policy_file(path, spec, r);
    PolicyFile back;
    ASSERT_NO_THROW(back = read_policy_file(path)) << seed;
    EXPECT_EQ(back.spec.seed, spec.seed) << seed;
    EXPECT_EQ(resolved(back.spec), resolved(spec)) << seed;
    EXPECT_EQ(back.run, 7);
    EXPECT_EQ(back.iterations, INT_MAX);
    ASSERT_NE(back.policy.array("u"), nullptr);
    const Eigen::MatrixXd& read_u = *back.policy.array("u");
    ASSERT_EQ(read_u.rows(), u.rows());
    ASSERT_EQ(read_u.cols(), u.cols());
    for (Eigen::Index i = 0; i < read_u.size(); ++i)
      expect_same_bits(read_u(i % read_u.rows(), i / read_u.rows()), u(i % read_u.rows(), i / read_u.rows()),
                       "u[" + std::to_string(i) + "]");
  }
  fs::remove_all(dir);
}

// Run records (JSON): a u64 seed is exact over its whole range, every double is exact (a metric that
// is not finite reads back as NaN), the integers at their limits.
TEST(RoundTrip, RunRecordsOverTheFullRange) {
  for (const std::string& seed : kSeeds) {
    const ExperimentSpec spec = make_experiment("chain", "analytic", "c-pg", {}, {{"seed", seed}});
    RunResult r;
    r.run = 3;
    r.seed = std::stoull(seed);
    r.diverged = true;
    r.fault_text = "a \"quoted\" fault\nwith a newline \\ and \x01";
    r.fault.iteration = INT_MAX;
    r.fault.fault.sample = LLONG_MAX;
    r.fault.source = "critic";
    r.train_cpu_seconds = DBL_MAX;
    r.eval_cpu_seconds = std::numeric_limits<double>::denorm_min();
    for (size_t k = 0; k < kReals.size(); ++k) {
      IterationMetrics m;
      m.iteration = static_cast<int>(k);
      m.samples = k == 0 ? LLONG_MIN : LLONG_MAX;
      m.mean_steps = kReals[k];
      m.success_rate = kReals[(k + 1) % kReals.size()];
      m.mse_vstar = k == 0 ? std::numeric_limits<double>::quiet_NaN() : kReals[(k + 2) % kReals.size()];
      m.mse_vpi = kReals[(k + 3) % kReals.size()];
      m.theta_norm = kReals[(k + 4) % kReals.size()];
      m.u_norm = kReals[(k + 5) % kReals.size()];
      m.train_cpu_seconds = kReals[(k + 6) % kReals.size()];
      m.left_probability = kReals;
      r.iterations.push_back(m);
    }
    const Eigen::MatrixXd u = boundary_matrix(5, 2);
    r.final_policy = PolicyData{"gibbs", {}, {{"u", u}}};
    const std::string text = run_record_json(spec, r);
    RunResult back;
    ASSERT_NO_THROW(back = parse_run_record(text, spec, "record")) << seed;
    EXPECT_EQ(back.seed, r.seed) << seed;
    EXPECT_EQ(back.run, r.run);
    EXPECT_EQ(back.diverged, r.diverged);
    EXPECT_EQ(back.fault_text, r.fault_text);
    EXPECT_EQ(back.fault.iteration, r.fault.iteration);
    EXPECT_EQ(back.fault.fault.sample, r.fault.fault.sample);
    EXPECT_EQ(back.fault.source, r.fault.source);
    expect_same_bits(back.train_cpu_seconds, r.train_cpu_seconds, "train_cpu_seconds");
    expect_same_bits(back.eval_cpu_seconds, r.eval_cpu_seconds, "eval_cpu_seconds");
    ASSERT_EQ(back.iterations.size(), r.iterations.size());
    for (size_t k = 0; k < r.iterations.size(); ++k) {
      const auto &a = back.iterations[k], &b = r.iterations[k];
      EXPECT_EQ(a.iteration, b.iteration);
      EXPECT_EQ(a.samples, b.samples);
      for (auto [x, y] : {std::pair{a.mean_steps, b.mean_steps}, {a.success_rate, b.success_rate},
                          {a.mse_vstar, b.mse_vstar}, {a.mse_vpi, b.mse_vpi}, {a.theta_norm, b.theta_norm},
                          {a.u_norm, b.u_norm}, {a.train_cpu_seconds, b.train_cpu_seconds}})
        expect_same_bits(x, y, "iteration " + std::to_string(k));
      ASSERT_EQ(a.left_probability.size(), b.left_probability.size());
      for (size_t i = 0; i < a.left_probability.size(); ++i)
        expect_same_bits(a.left_probability[i], b.left_probability[i], "left_probability");
    }
    ASSERT_NE(back.final_policy.array("u"), nullptr);
    for (Eigen::Index i = 0; i < u.size(); ++i)
      expect_same_bits((*back.final_policy.array("u"))(i % 5, i / 5), u(i % 5, i / 5), "final_policy");
  }
}

// ---- the real executable

// A seed of 2^64 - 1: the run's config.toml, records and policies read back (run --config, --resume,
// rollout --policy), and a sweep whose cells get seeds >= 2^63 writes policies that read back.
TEST(WideSeeds, EveryFileOfARunReadsBack) {
  const std::string dir = make_temp_dir("wide_seeds");
  const std::vector<std::string> run = {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "2", "--iterations",
                                        "2", "-s", "eval_episodes=2", "--seed", "18446744073709551615", "--no-progress",
                                        "-o", dir + "/s"};
  auto r = run_cipg(run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(dir + "/s/config.toml").find("\nseed = \"18446744073709551615\"\n"), std::string::npos);
  r = run_cipg({"rollout", "--env", "chain", "--policy", dir + "/s/policies/run_000.json", "--max-steps", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  auto again = run;
  again.push_back("--resume");
  r = run_cipg(again);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 computed, 2 reused"), std::string::npos) << r.err;
  r = run_cipg({"run", "--config", dir + "/s/config.toml", "--no-progress", "-o", dir + "/again"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir + "/again/raw.csv"), read_text(dir + "/s/raw.csv"));

  // a sweep: derived cell seeds cover the whole range; a seed axis and sweep.random.seed take strings
  std::ofstream(dir + "/sweep.toml") << "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 1\niterations = 1\n"
                                        "eval_episodes = 1\n[sweep.grid]\ncritic_xi = [1e-3, 1e-2, 1e-1, 1, 10, 100]\n"
                                        "[sweep.random]\nsamples = 1\nseed = \"18446744073709551615\"\n"
                                        "[sweep.random.uniform]\nbeta0 = [0.1, 0.2]\n";
  r = run_cipg({"sweep", dir + "/sweep.toml", "--no-figures", "--no-progress", "-o", dir + "/sw"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int wide = 0;
  for (int c = 0; c < 6; ++c) {
    const std::string cell = dir + "/sw/cell_00" + std::to_string(c);
    wide += read_text(cell + "/config.toml").find("\nseed = \"") != std::string::npos ? 1 : 0;
    r = run_cipg({"rollout", "--env", "chain", "--policy", cell + "/policies/run_000.json", "--max-steps", "2"});
    EXPECT_EQ(r.exit_code, 0) << cell << ": " << r.err;
  }
  EXPECT_GT(wide, 0) << "no cell seed >= 2^63; pick other axis values";
  std::ofstream(dir + "/seeds.toml") << "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 1\niterations = 1\n"
                                        "[sweep.grid]\nseed = [\"18446744073709551615\", 3]\n";
  r = run_cipg({"sweep", dir + "/seeds.toml", "--list-cells"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("18446744073709551615"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

struct BadFlag {
  std::string name;
  std::vector<std::string> args;
  std::string message;
};
void PrintTo(const BadFlag& b, std::ostream* os) { *os << b.name; }
class BadFlags : public ::testing::TestWithParam<BadFlag> {};

// Out-of-range seeds are refused (not clamped or wrapped), as are hexadecimal integers and empty
// values: exit 2, a message naming the flag and what is valid, nothing written.
TEST_P(BadFlags, AreRefusedWithExit2) {
  const std::string dir = make_temp_dir("bad_flags");
  std::vector<std::string> args;
  for (auto a : GetParam().args) {
    if (const auto at = a.find("@DIR"); at != std::string::npos) a.replace(at, 4, dir);
    args.push_back(a);
  }
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

const std::vector<std::string> kRun = {"run", "--env", "chain", "--algorithm", "c-pg", "--no-progress"};
std::vector<std::string> run_with(std::vector<std::string> extra) {
  auto args = kRun;
  if (std::find(extra.begin(), extra.end(), "-o") == extra.end()) extra.insert(extra.end(), {"-o", "@DIR/o"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

INSTANTIATE_TEST_SUITE_P(
    Flags, BadFlags,
    ::testing::Values(
        BadFlag{"run_seed_beyond_u64", run_with({"--seed", "18446744073709551621"}),
                "'seed' = '18446744073709551621' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"run_set_seed_beyond_u64", run_with({"-s", "seed=18446744073709551616"}),
                "'seed' = '18446744073709551616' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"run_set_seed_negative", run_with({"-s", "seed=-1"}), "'seed' = '-1' is invalid"},
        BadFlag{"rollout_seed_negative", {"rollout", "--env", "chain", "--actions", "1", "--seed", "-1"},
                "--seed: '-1' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"rollout_seed_beyond_u64", {"rollout", "--env", "chain", "--actions", "1", "--seed", "18446744073709551621"},
                "--seed: '18446744073709551621' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"rollout_seed_hex", {"rollout", "--env", "chain", "--actions", "1", "--seed", "0x10"},
                "--seed: '0x10' is"},
        BadFlag{"render_seed_negative", {"render", "--env", "chain", "--actions", "1", "--seed", "-1", "-o", "@DIR/x.gif"},
                "--seed: '-1' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"reproduce_seed_beyond_type", {"reproduce", "--profile", "tiny", "--seed", "18446744073709551621", "-o", "@DIR/o"},
                "--seed: '18446744073709551621' is invalid; expected an integer in [0, 18446744073709551615]"},
        BadFlag{"reproduce_seed_negative", {"reproduce", "--profile", "tiny", "--seed", "-1", "-o", "@DIR/o"},
                "--seed: '-1' is invalid"},
        BadFlag{"run_runs_hex", run_with({"--runs", "0x10"}), "--runs: '0x10' is not a decimal integer"},
        BadFlag{"run_iterations_binary", run_with({"--iterations", "0b11"}), "--iterations: '0b11' is not a decimal integer"},
        BadFlag{"run_threads_hex", run_with({"-j", "0X2"}), "--threads: '0X2' is not a decimal integer"},
        BadFlag{"run_seed_empty", run_with({"--seed", ""}), "--seed: an empty value is not accepted"},
        BadFlag{"run_out_empty", run_with({"-o", ""}), "--out: an empty value is not accepted"},
        BadFlag{"run_config_empty", {"run", "--config", "", "-o", "@DIR/o"}, "--config: an empty value is not accepted"},
        BadFlag{"run_runs_empty", run_with({"--runs", ""}), "--runs: an empty value is not accepted"},
        BadFlag{"rollout_state_empty", {"rollout", "--env", "chain", "--state", "", "--actions", "1"},
                "--state: an empty value is not accepted"},
        BadFlag{"rollout_out_empty", {"rollout", "--env", "chain", "--actions", "1", "-o", ""},
                "--out: an empty value is not accepted"},
        BadFlag{"sweep_out_empty", {"sweep", "@DIR/none.toml", "-o", ""}, "--out: an empty value is not accepted"},
        BadFlag{"config_is_a_folder", {"run", "--config", "@DIR", "-o", "@DIR/o"}, "is a folder; expected a file"}),
    [](const ::testing::TestParamInfo<BadFlag>& param_info) { return param_info.param.name; });

// Leading zeros are decimal (CLI11 alone reads 010 as octal 8).
TEST(Flags, LeadingZerosAreDecimal) {
  const std::string dir = make_temp_dir("leading_zeros");
  const auto a = run_cipg({"rollout", "--env", "pendulum", "--seed", "010", "--actions", "1*3"});
  const auto b = run_cipg({"rollout", "--env", "pendulum", "--seed", "10", "--actions", "1*3"});
  const auto octal = run_cipg({"rollout", "--env", "pendulum", "--seed", "8", "--actions", "1*3"});
  EXPECT_NE(a.out, octal.out);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  auto r = run_cipg(run_with({"--runs", "03", "--iterations", "1", "-s", "eval_episodes=1", "-o", dir + "/o"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(dir + "/o/config.toml").find("\nruns = 3\n"), std::string::npos);
  fs::remove_all(dir);
}

// ---- bounded nesting and size

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

struct DeepInput {
  std::string name;
  std::string file_name;
  std::string content;
  std::vector<std::string> args;  // @FILE is the file
  std::string message;
};
void PrintTo(const DeepInput& d, std::ostream* os) { *os << d.name; }
class DeepInputs : public ::testing::TestWithParam<DeepInput> {};

const std::string kHead = "env = \"chain\"\nalgorithm = \"c-pg\"\n";
std::string policy_with_config(const std::string& config) {
  std::string escaped;
  for (char c : config) escaped += c == '\n' ? std::string("\\n") : c == '"' ? std::string("\\\"") : std::string(1, c);
  return "{\"format\": \"cipg-policy-1\", \"config\": \"" + escaped +
         "\", \"run\": 0, \"iterations\": 1, \"u\": {\"rows\": 1, \"cols\": 1, \"column_major\": [0]}}";
}

// 40000 levels (the depth at which toml++ overflowed the stack): exit 2 naming the file, no crash.
TEST_P(DeepInputs, AreRefusedBeforeParsing) {
  const std::string dir = make_temp_dir("deep");
  const std::string file = dir + "/" + GetParam().file_name;
  std::ofstream(file) << GetParam().content;
  std::vector<std::string> args;
  for (auto a : GetParam().args) {
    if (const auto at = a.find("@FILE"); at != std::string::npos) a.replace(at, 5, file);
    if (const auto at = a.find("@DIR"); at != std::string::npos) a.replace(at, 4, dir);
    args.push_back(a);
  }
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Nesting, DeepInputs,
    ::testing::Values(
        DeepInput{"config_dotted_key", "c.toml", kHead + "a" + repeat(".a", 40000) + " = 1\n",
                  {"run", "--config", "@FILE", "-o", "@DIR/o"}, "nested deeper than 64 levels (line 3)"},
        DeepInput{"config_table_header", "c.toml", kHead + "[a" + repeat(".a", 40000) + "]\n",
                  {"run", "--config", "@FILE", "-o", "@DIR/o"}, "nested deeper than 64 levels (line 3)"},
        DeepInput{"config_arrays", "c.toml", kHead + "a = " + repeat("[", 40000) + repeat("]", 40000) + "\n",
                  {"run", "--config", "@FILE", "-o", "@DIR/o"}, "nested deeper than 64 levels"},
        DeepInput{"config_inline_tables", "c.toml", kHead + "a = " + repeat("{b=", 40000) + "1" + repeat("}", 40000) + "\n",
                  {"run", "--config", "@FILE", "-o", "@DIR/o"}, "nested deeper than 64 levels"},
        DeepInput{"config_just_over", "c.toml", kHead + "[a" + repeat(".a", 64) + "]\n",
                  {"run", "--config", "@FILE", "-o", "@DIR/o"}, "nested deeper than 64 levels"},
        DeepInput{"sweep_dotted_key", "s.toml", kHead + "[sweep.grid]\nx" + repeat(".x", 40000) + " = [1]\n",
                  {"sweep", "@FILE", "--list-cells"}, "nested deeper than 64 levels (line 4)"},
        DeepInput{"sweep_table_header", "s.toml", kHead + "[sweep" + repeat(".grid", 40000) + "]\n",
                  {"sweep", "@FILE", "--list-cells"}, "nested deeper than 64 levels"},
        DeepInput{"policy_embedded_config", "p.json", policy_with_config(kHead + "a" + repeat(".a", 40000) + " = 1\n"),
                  {"rollout", "--env", "chain", "--policy", "@FILE"}, "nested deeper than 64 levels"},
        DeepInput{"policy_json", "p.json", "{\"format\": \"cipg-policy-1\", \"x\": " + repeat("[", 100000) + repeat("]", 100000) + "}",
                  {"rollout", "--env", "chain", "--policy", "@FILE"}, "nested deeper than 64 levels (line 1)"}),
    [](const ::testing::TestParamInfo<DeepInput>& param_info) { return param_info.param.name; });

// A run record nested 100000 deep is named on --resume, not crashed on.
TEST(Nesting, DeepRunRecordIsNamedOnResume) {
  const std::string dir = make_temp_dir("deep_record");
  auto args = run_with({"--runs", "2", "--iterations", "1", "-s", "eval_episodes=1", "-o", dir + "/o"});
  ASSERT_EQ(run_cipg(args).exit_code, 0);
  std::ofstream(dir + "/o/runs/run_001.json") << repeat("[", 100000) << repeat("]", 100000);
  args.push_back("--resume");
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("run_001.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nested deeper than 64 levels"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// Nesting that cipg's own files use (4 levels in a sweep file, dotted keys in inline tables) is fine,
// and so are brackets, dots and '#' inside strings and comments.
TEST(Nesting, OrdinaryNestingIsAccepted) {
  const std::string text = kHead + "# a comment with [[[[ and a.b.c.d.e.f\n"
                                    "[env_params] # [x.y.z]\n"
                                    "success_probability = 0.9\n";
  EXPECT_NO_THROW(parse_experiment_config(text, "ok.toml"));
  std::string deep_string = kHead + "[env_params]\nreward_timing = \"" + repeat("[a.", 1000) + "\"\n";
  try {
    parse_experiment_config(deep_string, "str.toml");
    ADD_FAILURE() << "a bad choice was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nested"), std::string::npos) << e.what();  // refused as a value
  }
  deep_string = kHead + "[env_params]\nreward_timing = '''\n" + repeat("[a.'b'.\"", 1000) + "'''\n";
  try {
    parse_experiment_config(deep_string, "str.toml");
    ADD_FAILURE() << "a bad choice was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nested"), std::string::npos) << e.what();
  }
}

// Input size is bounded before reading: /dev/zero as a config, sweep or policy file is refused
// after 16 MiB, quickly, without reading on until memory runs out; so is a 17 MiB file.
TEST(Size, DevZeroAndHugeFilesAreRefused) {
  const std::string dir = make_temp_dir("size");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "--config", "/dev/zero", "-o", dir + "/o"},
           {"sweep", "/dev/zero", "--list-cells"},
           {"rollout", "--env", "chain", "--policy", "/dev/zero"}}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_cipg(args);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'/dev/zero' is larger than 16 MiB"), std::string::npos) << r.err;
  }
  {
    std::ofstream big(dir + "/big.toml");
    big << kHead;
    const std::string line = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 17 * 1024; ++i) big << line;
  }
  const auto r = run_cipg({"run", "--config", dir + "/big.toml", "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("big.toml' is larger than 16 MiB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/o"));
  fs::remove_all(dir);
}

// ---- errors in a file's values name the file

TEST(FileErrors, EnvironmentParametersNameTheFile) {
  const std::string dir = make_temp_dir("env_param_file");
  std::ofstream(dir + "/F.toml") << kHead << "[env_params]\nnum_states = 1\n";
  auto r = run_cipg({"run", "--config", dir + "/F.toml", "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + "/F.toml: env_params.num_states: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'num_states' = '1' is invalid; expected an integer in [2, 10000]"), std::string::npos) << r.err;
  std::ofstream(dir + "/G.toml") << kHead << "gamma = 3\n";
  r = run_cipg({"run", "--config", dir + "/G.toml", "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + "/G.toml: parameter 'gamma' = '3' is invalid"), std::string::npos) << r.err;
  // a combination the file alone gets wrong names it too
  std::ofstream(dir + "/H.toml") << "env = \"pendulum\"\nalgorithm = \"c-pg\"\n[env_params]\nfailure_angle = 0.1\n";
  r = run_cipg({"run", "--config", dir + "/H.toml", "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + "/H.toml: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("start_range (0.2) must not exceed failure_angle (0.1)"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
