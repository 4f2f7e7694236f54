#include "experiments/headline.h"

#include <cstdio>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/io.h"
#include "experiments/config_file.h"
#include "experiments/metrics.h"
#include "experiments/tables.h"

namespace cipg {
namespace {

std::string short_number(const std::string& cell) {
  if (cell.empty()) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", std::stod(cell));
  return text;
}

}  // namespace

std::string experiment_headline(const std::filesystem::path& dir) {
  const ExperimentSpec spec = load_experiment_config(dir / "config.toml");
  std::istringstream summary(read_file(dir / "summary.csv", "summary table"));
  std::string header_line, line, last;
  std::getline(summary, header_line);
  while (std::getline(summary, line))
    if (!line.empty()) last = line;
  const std::vector<std::string> header = split_csv_line(header_line), row = split_csv_line(last);
  require_input(!last.empty() && row.size() == header.size(),
                "summary table '" + (dir / "summary.csv").string() + "' has no complete last row");
  auto cell = [&](const std::string& column) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return row[i];
    throw InputError("summary table '" + (dir / "summary.csv").string() + "' has no column '" + column + "'");
  };
  std::string text = spec.name() + " after " + cell("iteration") + " iterations (" + cell("runs_used") + " runs";
  if (cell("runs_excluded") != "0") text += ", " + cell("runs_excluded") + " diverged and left out";
  text += "):";
  const char* separator = " ";
  for (const MetricInfo& m : task_metrics(spec.task(), false)) {
    const std::string name = m.name;
    if (name == "theta_norm") continue;  // a critic statistic, not a result
    text += separator + name + " " + short_number(cell(name + "_mean")) + " [" + short_number(cell(name + "_lo")) +
            ", " + short_number(cell(name + "_hi")) + "]";
    separator = ", ";
  }
  return text;
}

}  // namespace cipg
