#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/io.h"
#include "envs/registry.h"

namespace cipg::cli {

ParamMap parse_assignments(const std::vector<std::string>& items, const std::string& option) {
  ParamMap out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(option + " '" + item + "' is not of the form key=value");
    const std::string key = item.substr(0, eq);
    if (out.count(key)) throw InputError(option + " sets '" + key + "' twice");
    out[key] = item.substr(eq + 1);
  }
  return out;
}

std::unique_ptr<Environment> make_cli_environment(const std::string& env, const std::string& backend,
                                                  const std::vector<std::string>& params, bool noise) {
  const EnvironmentEntry& entry = find_environment(env, backend);
  ParamMap values = parse_assignments(params, "--param");
  if (!noise)
    for (const auto& [k, v] : entry.noise_off) values[k] = v;
  return entry.make(values);
}

int run_envs(const EnvsOptions& o) {
  if (!o.env.empty()) find_environment(o.env, environment_backends(o.env).empty() ? "" : environment_backends(o.env)[0]);
  StandardOutput stdout_file;
  std::ostream& out = stdout_file.stream();
  for (const auto& e : environment_registry()) {
    if (!o.env.empty() && e.id != o.env) continue;
    if (o.markdown) {
      out << "### " << e.id << " (" << e.backend << ")\n\n" << e.summary << "\n\n";
      out << "| parameter | default | unit | valid | meaning |\n|---|---|---|---|---|\n";
      for (const auto& p : e.params())
        out << "| `" << p.name << "` | " << p.default_text << " | " << p.unit << " | " << p.valid_values()
                  << " | " << p.doc << " |\n";
      out << '\n';
    } else {
      out << e.id << "  [backend " << e.backend << "]  " << e.summary << '\n';
      for (const auto& p : e.params())
        out << "    " << p.name << " = " << p.default_text << (p.unit.empty() ? "" : " " + p.unit) << "    "
                  << p.doc << "; " << p.valid_values() << '\n';
    }
  }
  stdout_file.commit();
  return 0;
}

}  // namespace cipg::cli
