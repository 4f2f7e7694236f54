// `cipg compare DIR...`: result folders of one task side by side (experiments/compare.h).
#include <iostream>

#include "cli/commands.h"
#include "core/io.h"
#include "experiments/compare.h"

namespace cipg::cli {

int run_compare(const CompareCliOptions& o) {
  std::vector<std::filesystem::path> dirs(o.dirs.begin(), o.dirs.end());
  const std::string out = o.out.empty() ? default_output_folder("compare") : o.out;
  CompareOptions options;
  options.metric = o.metric;
  options.figures = o.figures;
  const Comparison c = compare_folders(dirs, out, options);
  for (const auto& w : c.warnings) std::cerr << "cipg: warning: " << w << '\n';
  StandardOutput stdout_file;
  stdout_file.stream() << c.summary << "(the report: " << (std::filesystem::path(out) / "compare.md").string()
                       << "; probability of improvement and every metric there)\n";
  stdout_file.commit();
  return 0;
}

}  // namespace cipg::cli
