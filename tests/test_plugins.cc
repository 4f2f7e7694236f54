// Plug-ins through the real executable: the example plug-in of examples/plugin/ (built in the tree
// from the same source) registers an environment, a task, a policy kind and an algorithm with its
// own parameter, and every subcommand sees them; bad plug-ins are clear errors (exit 2), never a
// crash. The installed-package path is the consumer test (tests/plugin_consumer.cmake).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::read_text;
using testing::run_cipg;

const std::string kExample = CIPG_PLUGIN_EXAMPLE;

std::vector<std::string> with_plugin(std::vector<std::string> args) {
  args.insert(args.begin(), {"--plugin", kExample});
  return args;
}

TEST(Plugins, EverySubcommandSeesWhatThePluginRegistered) {
  const fs::path dir = testing::make_temp_dir("plugins");
  auto r = run_cipg(with_plugin({"algorithms", "--algorithm", "random-search"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("search_sigma = 0.5"), std::string::npos) << r.out;
  r = run_cipg(with_plugin({"envs", "--env", "puck"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("puck  [backend analytic]"), std::string::npos) << r.out;
  // the algorithm's own parameter set by -s and recorded in config.toml
  const std::string run = (dir / "search").string();
  r = run_cipg(with_plugin({"run", "--env", "puck", "--algorithm", "random-search", "-s", "search_sigma=0.3", "--runs",
                            "2", "--iterations", "3", "-q", "-o", run}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(run + "/config.toml").find("search_sigma = 0.3"), std::string::npos);
  // an algorithm without a critic measures no theta_norm: that figure is left out, without a gnuplot warning
  EXPECT_TRUE(fs::exists(fs::path(run) / "figures" / "mean_return.gp"));
  EXPECT_FALSE(fs::exists(fs::path(run) / "figures" / "theta_norm.gp"));
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("puck-analytic-random-search after 3 iterations (2 runs): mean_steps"), std::string::npos)
      << r.out;
  // its non-Gibbs policy kind is saved, loaded and rendered, and drives a rollout
  const std::string policy = run + "/policies/run_001.json";
  EXPECT_NE(read_text(policy).find("\"kind\": \"linear-argmax\""), std::string::npos);
  r = run_cipg(with_plugin({"render", "--env", "puck", "--policy", policy, "--width", "64", "--height", "48",
                            "--max-frames", "12", "-q", "-o", (dir / "puck.gif").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir / "puck.gif"), 100u);
  r = run_cipg(with_plugin({"rollout", "--env", "puck", "--policy", policy, "--max-steps", "5"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::parse_csv(r.out).size(), 7u);  // header and steps 0..5
  // an unknown key names the valid ones, the algorithm's own among them
  r = run_cipg(with_plugin({"run", "--env", "puck", "--algorithm", "random-search", "-s", "search_sigmaa=1", "-o",
                            (dir / "bad").string()}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("search_sigma"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("beta0"), std::string::npos) << "the actor-critics' keys are not the plug-in's: " << r.err;
  // swept by cipg sweep: each cell's configuration holds its value
  {
    std::ofstream(dir / "s.toml") << "env = \"puck\"\nalgorithm = \"random-search\"\nruns = 1\niterations = 2\n"
                                     "[sweep.grid]\nsearch_sigma = [0.1, 0.7]\n";
  }
  r = run_cipg(with_plugin({"sweep", (dir / "s.toml").string(), "-q", "--no-figures", "-o", (dir / "sweep").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(dir / "sweep" / "cell_000" / "config.toml").find("search_sigma = 0.1"), std::string::npos);
  EXPECT_NE(read_text(dir / "sweep" / "cell_001" / "config.toml").find("search_sigma = 0.7"), std::string::npos);
  // compared with cipg-rrc on the same task (CIPG_PLUGINS instead of --plugin)
  const std::string rrc = (dir / "rrc").string();
  ASSERT_EQ(setenv("CIPG_PLUGINS", ("/no/such/libmissing.so::" + kExample).c_str(), 1), 0);
  r = run_cipg({"run", "--env", "puck", "--algorithm", "cipg-rrc", "--runs", "2", "--iterations", "3", "-q", "-o", rrc});
  EXPECT_EQ(r.exit_code, 2) << "a missing plug-in in CIPG_PLUGINS is an error too";
  EXPECT_NE(r.err.find("plug-in '/no/such/libmissing.so' does not exist"), std::string::npos) << r.err;
  ASSERT_EQ(setenv("CIPG_PLUGINS", kExample.c_str(), 1), 0);
  r = run_cipg({"run", "--env", "puck", "--algorithm", "cipg-rrc", "--runs", "2", "--iterations", "3", "-q", "-o", rrc});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cipg({"compare", run, rrc, "--no-figures", "-o", (dir / "cmp").string()});
  unsetenv("CIPG_PLUGINS");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("random-search"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cipg-rrc"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

struct BadPlugin {
  std::string name, path, message;
};

class BadPlugins : public ::testing::TestWithParam<BadPlugin> {};

TEST_P(BadPlugins, AreOneClearErrorWithExitCode2) {
  const auto r = run_cipg({"--plugin", GetParam().path, "algorithms"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Plugins, BadPlugins,
    ::testing::Values(BadPlugin{"missing", "/no/such/libplugin.so", "plug-in '/no/such/libplugin.so' does not exist"},
                      BadPlugin{"not_a_library", std::string(CIPG_SOURCE_DIR) + "/README.md", "cannot be loaded"},
                      BadPlugin{"no_entry_point", CIPG_PLUGIN_NO_ENTRY,
                                "is not a cipg plug-in: it lacks the entry point 'cipg_plugin'"},
                      BadPlugin{"throwing", CIPG_PLUGIN_THROWING, "registration failed: the registration failed on purpose"},
                      BadPlugin{"duplicate", CIPG_PLUGIN_DUPLICATE, "register_algorithm: 'cipg-rrc' is already registered"},
                      BadPlugin{"other_version", CIPG_PLUGIN_OTHER_VERSION, "was built against cipg 0.0.1"}),
    [](const auto& test) { return test.param.name; });

TEST(Plugins, ThePluginOptionGoesBeforeTheSubcommand) {
  auto r = run_cipg({"algorithms", "--plugin", kExample});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--plugin goes before the subcommand"), std::string::npos) << r.err;
  r = run_cipg({"--plugin"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--plugin needs the path"), std::string::npos) << r.err;
  // loading the same plug-in twice registers it once
  r = run_cipg({"--plugin", kExample, "--plugin=" + kExample, "algorithms", "--algorithm", "random-search"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace cipg
