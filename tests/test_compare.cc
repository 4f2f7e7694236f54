// `cipg compare` against statistics computed by hand: result folders written here with known
// final-iteration values; the mean, the interquartile mean (with the boundary weighting for n not
// a multiple of 4), the probability of improvement, the diverged runs left out, and the refusal of
// folders run under another protocol.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "experiments/compare.h"
#include "experiments/config_file.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;

// A complete result folder of mountain_car/c-pg with 2 iterations whose final mean_return of run r
// is finals[r] (runs listed in `diverged` are marked so); earlier iterations hold finals[r] - 10.
void write_folder(const fs::path& dir, const std::string& algorithm, const std::vector<double>& finals,
                  const std::vector<int>& diverged = {}, int eval_episodes = 5) {
  fs::create_directories(dir);
  const ExperimentSpec spec =
      make_experiment("mountain_car", "analytic", algorithm, {},
                      {{"runs", std::to_string(finals.size())}, {"iterations", "2"},
                       {"eval_episodes", std::to_string(eval_episodes)}});
  std::ofstream(dir / "config.toml") << experiment_config_toml(spec);
  std::ofstream raw(dir / "raw.csv");
  raw << "run,seed,iteration,samples,status,mean_steps,success_rate,mse_vstar,mse_vpi,theta_norm,u_norm,mean_return\n";
  for (size_t r = 0; r < finals.size(); ++r) {
    const bool bad = std::find(diverged.begin(), diverged.end(), static_cast<int>(r)) != diverged.end();
    for (int it = 0; it <= 2; ++it) {
      const double ret = it == 2 ? finals[r] : finals[r] - 10;
      raw << r << ",1," << it << ',' << it * 1000 << ',' << (bad ? "diverged" : "ok") << ',' << -ret << ",1,,,1,1,"
          << ret << '\n';
    }
  }
  std::ofstream(dir / "STATUS") << "complete\n";
}

// The rows of a CSV file as column name -> cell.
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& file) {
  const auto table = testing::parse_csv(testing::read_text(file));
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t i = 1; i < table.size(); ++i) {
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < table[0].size() && c < table[i].size(); ++c) row[table[0][c]] = table[i][c];
    rows.push_back(row);
  }
  return rows;
}

// final.csv rows "label,metric" -> (runs, mean, iqm)
std::map<std::string, std::vector<double>> read_final(const fs::path& out) {
  std::map<std::string, std::vector<double>> rows;
  for (const auto& row : csv_rows(out / "final.csv"))
    rows[row.at("algorithm") + "," + row.at("metric")] = {std::stod(row.at("runs")), std::stod(row.at("mean")),
                                                          std::stod(row.at("iqm")), std::stod(row.at("mean_lo")),
                                                          std::stod(row.at("mean_hi"))};
  return rows;
}

TEST(Compare, FinalStatisticsAreTheHandComputedOnes) {
  const fs::path dir = testing::make_temp_dir("compare");
  write_folder(dir / "a", "c-pg", {-100, -90, -80, -70});
  write_folder(dir / "b", "rlstd-pg", {-95, -85, -85, -60});
  // six runs, run 5 diverged (its -1000 must not count): {0, 1, 2, 10, 20}
  write_folder(dir / "c", "cipg-rrc", {10, 0, 20, 2, 1, -1000}, {5});
  CompareOptions options;
  options.figures = false;
  const Comparison c = compare_folders({dir / "a", dir / "b", dir / "c"}, dir / "out", options);
  const auto rows = read_final(dir / "out");
  // mean_return, higher is better; n = 4: IQM = (x_(2) + x_(3)) / 2
  EXPECT_EQ(rows.at("c-pg,mean_return")[0], 4);
  EXPECT_DOUBLE_EQ(rows.at("c-pg,mean_return")[1], -85);
  EXPECT_DOUBLE_EQ(rows.at("c-pg,mean_return")[2], -85);
  EXPECT_DOUBLE_EQ(rows.at("rlstd-pg,mean_return")[1], -81.25);
  EXPECT_DOUBLE_EQ(rows.at("rlstd-pg,mean_return")[2], -85);
  // n = 5 (the diverged run left out): mean 6.6; IQM = 2 * integral_{1/4}^{3/4} Q = 0.3 x_(2) + 0.4 x_(3) + 0.3 x_(4)
  EXPECT_EQ(rows.at("cipg-rrc,mean_return")[0], 5);
  EXPECT_DOUBLE_EQ(rows.at("cipg-rrc,mean_return")[1], 6.6);
  EXPECT_NEAR(rows.at("cipg-rrc,mean_return")[2], 0.3 * 1 + 0.4 * 2 + 0.3 * 10, 1e-12);
  for (const auto& [key, v] : rows)  // every interval holds its mean
    if (key.find("mean_return") != std::string::npos) {
      EXPECT_LE(v[3], v[1]) << key;
      EXPECT_GE(v[4], v[1]) << key;
    }
  // mean_steps (= -return here) on a reach task: lower is better, so the same order
  EXPECT_DOUBLE_EQ(rows.at("c-pg,mean_steps")[1], 85);
  // P(c-pg better than rlstd-pg): 7 of the 16 pairs, no ties; the reverse 9 of 16
  std::map<std::string, double> p;
  for (const auto& row : csv_rows(dir / "out" / "improvement.csv"))
    p[row.at("row") + ">" + row.at("column")] = std::stod(row.at("probability"));
  EXPECT_DOUBLE_EQ(p.at("c-pg>rlstd-pg"), 7.0 / 16);
  EXPECT_DOUBLE_EQ(p.at("rlstd-pg>c-pg"), 9.0 / 16);
  // cipg-rrc {0, 1, 2, 10, 20} against c-pg {-100, ..., -70}: every pair
  EXPECT_DOUBLE_EQ(p.at("cipg-rrc>c-pg"), 1.0);
  EXPECT_NE(c.markdown.find("| cipg-rrc | 5 | 6.6 ["), std::string::npos) << c.markdown;
  EXPECT_NE(c.summary.find("mean_return at iteration 2 (higher is better)"), std::string::npos) << c.summary;
  // --metric mean_steps: lower is better, so P(c-pg better) is still 7/16
  options.metric = "mean_steps";
  compare_folders({dir / "a", dir / "b"}, dir / "out_steps", options);
  p.clear();
  for (const auto& row : csv_rows(dir / "out_steps" / "improvement.csv"))
    p[row.at("row") + ">" + row.at("column")] = std::stod(row.at("probability"));
  EXPECT_DOUBLE_EQ(p.at("c-pg>rlstd-pg"), 7.0 / 16);
  fs::remove_all(dir);
}

TEST(Compare, RefusesAnotherProtocolAndWhatIsNotAResult) {
  const fs::path dir = testing::make_temp_dir("compare_refuse");
  write_folder(dir / "a", "c-pg", {1, 2});
  write_folder(dir / "b", "c-pg", {1, 2}, {}, 7);
  CompareOptions options;
  options.figures = false;
  try {
    compare_folders({dir / "a", dir / "b"}, dir / "out", options);
    ADD_FAILURE() << "different evaluation protocols were compared";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("eval_episodes: 5 in the first, 7 in the other"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "a" / "STATUS") << "incomplete: 1 of 2 runs missing\n";
  EXPECT_THROW(compare_folders({dir / "a"}, dir / "out", options), InputError);
  EXPECT_THROW(compare_folders({dir / "missing"}, dir / "out", options), InputError);
  options.metric = "mse_vstar";  // not reported by mountain_car
  EXPECT_THROW(compare_folders({dir / "b"}, dir / "out", options), InputError);
  // the executable: exit 2 and one message; the same folder twice gets two labels
  auto r = testing::run_cipg({"compare", (dir / "a").string(), (dir / "b").string(), "-o", (dir / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("is not complete"), std::string::npos) << r.err;
  r = testing::run_cipg({"compare", (dir / "b").string(), (dir / "b").string(), "-o", (dir / "o2").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("c-pg (b)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "o2" / "compare.md"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
