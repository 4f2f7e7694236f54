#include "benchmarks/cipg/commands.h"
#include "core/error.h"
#include "experiments/reproduce.h"
#include "experiments/runner.h"

namespace cipg::cli {

int run_reproduce(const ReproduceCliOptions& o) {
  require_input(o.seed >= 0, "reproduce: --seed must be a non-negative integer");
  require_input(o.threads >= 0, "reproduce: --threads must be 0 (all cores) or a positive integer");
  ReproduceOptions r;
  r.profile = o.profile;
  r.backend = o.backend;
  reproduce_profile(r.profile);  // validates the name before anything is written
  require_input(!(o.resume && o.out.empty()), "reproduce: --resume needs the --out folder of the interrupted run");
  r.out = o.out.empty() ? default_output_folder("reproduce-" + o.profile) : o.out;
  r.threads = o.threads;
  r.resume = o.resume;
  r.progress = o.progress;
  r.seed = static_cast<unsigned long long>(o.seed);
  r.command_line = o.command_line;
  install_interrupt_handlers();
  return reproduce(r);
}

}  // namespace cipg::cli
