#include "paper/readings.h"

namespace cipg {

const std::vector<Reading>& paper_readings() {
  static const std::vector<Reading> readings = {
      {"as-written", "as written (beta_t by sample, stochastic evaluation)", "defaults", {}, true},
      {"iteration-clock",
       "iteration clock (beta_t by iteration)",
       "beta_clock = iteration",
       {{"beta_clock", "iteration"}},
       true},
      // greedy pendulum policies balance for the whole 3000-step episode: 100 episodes x 31
      // evaluations x 20 runs per experiment, too long on Bullet for the default job
      {"greedy", "greedy evaluation", "eval_greedy = true", {{"eval_greedy", "true"}}, false},
      {"iteration-clock-greedy",
       "iteration clock, greedy evaluation",
       "beta_clock = iteration, eval_greedy = true",
       {{"beta_clock", "iteration"}, {"eval_greedy", "true"}},
       false},
      // t restarts with the critic at every iteration (also admissible under eq. 10); with stochastic
      // evaluation it is a row of the sensitivity section (the car), not a whole reading
      {"restart-clock-greedy",
       "restart clock (beta_t by sample since the iteration began), greedy evaluation",
       "beta_clock = restart, eval_greedy = true",
       {{"beta_clock", "restart"}, {"eval_greedy", "true"}},
       false},
  };
  return readings;
}

std::string reading_variant(const Reading& reading) {
  return reading.id == paper_readings().front().id ? std::string() : "readings/" + reading.id;
}

}  // namespace cipg
