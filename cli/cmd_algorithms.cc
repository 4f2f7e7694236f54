// `cipg algorithms`: every registered algorithm with its own parameters, like `cipg envs`.
#include <ostream>

#include "algorithms/algorithm.h"
#include "cli/commands.h"
#include "core/io.h"

namespace cipg::cli {
namespace {

void list_params(std::ostream& out, const std::vector<ParamSpec>& specs, bool markdown) {
  if (markdown) {
    out << "| parameter | default | unit | valid | meaning |\n|---|---|---|---|---|\n";
    for (const auto& p : specs)
      out << "| `" << p.name << "` | " << p.default_text << " | " << p.unit << " | " << p.valid_values() << " | "
          << p.doc << " |\n";
    out << '\n';
    return;
  }
  for (const auto& p : specs)
    out << "    " << p.name << " = " << p.default_text << (p.unit.empty() ? "" : " " + p.unit) << "    " << p.doc
        << "; " << p.valid_values() << '\n';
}

}  // namespace

int run_algorithms(const AlgorithmsOptions& o) {
  if (!o.algorithm.empty()) find_algorithm(o.algorithm);  // an unknown name lists the valid ones
  StandardOutput stdout_file;
  std::ostream& out = stdout_file.stream();
  for (const auto& e : algorithm_registry()) {
    if (!o.algorithm.empty() && e.name != o.algorithm) continue;
    const std::vector<ParamSpec> specs = algorithm_param_specs(e);
    if (o.markdown) {
      out << "### " << e.name << "\n\n" << e.summary << "\n\n";
      if (specs.empty()) out << "No parameters of its own.\n\n";
    } else {
      out << e.name << "  " << e.summary << '\n';
      if (specs.empty()) out << "    (no parameters of its own)\n";
    }
    list_params(out, specs, o.markdown);
  }
  // the protocol's parameters, shared by every algorithm (the task's values: `cipg run --list-params`)
  ParamList protocol;
  ProtocolParams defaults;
  defaults.bind(protocol);
  if (o.markdown) {
    out << "### every algorithm: the task protocol's parameters\n\nDefaults here; each task sets its own "
           "(`cipg run --env ID --algorithm NAME --list-params`).\n\n";
  } else {
    out << "every algorithm  the task protocol's parameters (each task sets its own: cipg run --list-params)\n";
  }
  list_params(out, protocol.specs(), o.markdown);
  stdout_file.commit();
  return 0;
}

}  // namespace cipg::cli
