#pragma once
// The one policy interface of the suite, and the registry of policy kinds.
//
// What evaluation, policy files, `cipg render --policy`, `cipg rollout --policy`, records and the
// exact-value errors need of a learned policy, and nothing more:
//   - act(obs, rng): an action for an observation, drawn with the caller's RNG;
//   - mode(obs): the greedy action (for a continuous-action kind, its mean);
//   - probabilities(obs): pi(.|obs), optionally (the chain's V^pi needs it);
//   - data(): its kind's name and parameters, from which make_policy rebuilds it exactly.
// A kind may add a fast path over a block of lanes (act_block: the SIMD Gibbs policy); callers
// fall back to one act() per lane otherwise. Policies are immutable while they act: every method
// is const, and the scratch memory they need (scratch_size(), block_scratch_size()) is the
// caller's, one block per thread, so acting allocates nothing and threads share one policy.
//
// Actions are discrete indices in [0, num_actions()) today. Continuous actions (Box action
// spaces, a linear-Gaussian kind) will add an act that writes a real vector beside these; the
// data(), the registry, the policy files and the evaluation's fallback path do not depend on
// the action type.

#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "algorithms/features.h"
#include "core/params.h"
#include "core/rng.h"
#include "envs/environment.h"

namespace cipg {

/// What a policy is made of, for policy files and records: its registered kind, named text
/// settings, and named real arrays (each rows x cols). make_policy(data, context) rebuilds it.
struct PolicyData {
  std::string kind;  ///< a registered policy kind ("gibbs")
  ParamMap settings;  ///< kind-specific settings as text (may be empty)
  std::vector<std::pair<std::string, Eigen::MatrixXd>> arrays;  ///< kind-specific arrays, in the kind's order

  /// The array named `name`, or null.
  const Eigen::MatrixXd* array(std::string_view name) const;
  /// True if kind, settings and arrays are equal (arrays bit for bit).
  bool operator==(const PolicyData& other) const;
};

/// Observations of a block of lanes: rows[c][i] = component c of lane i, for lanes [0, count);
/// every row holds `stride` doubles (a multiple of 16).
struct ObservationBlock {
  std::span<const double* const> rows;
  int count = 0;
  int stride = 0;
};

/// A learned (or scripted) policy over an environment's observations; see the file comment.
class Policy {
 public:
  virtual ~Policy() = default;

  /// Number of discrete actions it chooses among.
  virtual int num_actions() const = 0;
  /// Doubles of scratch act(), mode() and probabilities() need (the caller's, one block per thread).
  virtual size_t scratch_size() const { return 0; }
  /// Draws an action for observation `obs` with `rng`.
  virtual int act(std::span<const double> obs, Rng& rng, std::span<double> scratch) const = 0;
  /// The greedy action for `obs` (the mode; lowest index on ties).
  virtual int mode(std::span<const double> obs, std::span<double> scratch) const = 0;
  /// Writes pi(.|obs) (num_actions()) and returns true, or returns false if the kind has no
  /// action probabilities.
  virtual bool probabilities(std::span<const double> obs, std::span<double> probs, std::span<double> scratch) const;

  /// Doubles of scratch act_block() needs for blocks of `stride` lanes.
  virtual size_t block_scratch_size(int stride) const;
  /// A fast path over a block of lanes: writes actions[i] for lanes i in [0, obs.count), drawn with
  /// rngs[i] (the mode when `mode` is true), and returns true; returns false without acting if the
  /// kind has none (callers then call act() lane by lane).
  virtual bool act_block(const ObservationBlock& obs, std::span<Rng> rngs, bool mode, std::span<int> actions,
                         std::span<double> scratch) const;

  /// Its kind and parameters (make_policy rebuilds an equal policy from them).
  virtual PolicyData data() const = 0;
  /// The Euclidean norm of its parameters, recorded per iteration as u_norm (NaN if it has none).
  virtual double parameter_norm() const;
  /// An independent copy.
  virtual std::unique_ptr<Policy> clone() const = 0;
};

/// What a kind may need to rebuild a policy beside its data: the environment it acts in and the
/// feature map of the experiment it came from (the task's features; a kind need not use them).
struct PolicyContext {
  const EnvSpec* env = nullptr;
  std::shared_ptr<const FeatureMap> features;
};

/// One registered policy kind.
struct PolicyKindEntry {
  std::string name;     ///< PolicyData::kind
  std::string summary;  ///< one line for listings
  /// Rebuilds a policy from its data; throws InputError naming what is wrong (a missing array, a
  /// size that does not fit the environment).
  std::function<std::unique_ptr<Policy>(const PolicyData& data, const PolicyContext& context)> make;
};

/// Every registered policy kind, in registration order ("gibbs" first); references stay valid.
const std::deque<PolicyKindEntry>& policy_kind_registry();
/// Adds a policy kind; throws std::invalid_argument if the name is taken or empty or it has no factory.
void register_policy_kind(PolicyKindEntry entry);
/// The kind named `name`; an unknown name is an InputError listing the valid ones.
const PolicyKindEntry& find_policy_kind(std::string_view name);
/// Rebuilds the policy `data` describes (find_policy_kind(data.kind).make).
std::unique_ptr<Policy> make_policy(const PolicyData& data, const PolicyContext& context);

/// An action and the RNG-free mode of `policy` for `obs`, with scratch kept between calls: a
/// convenience for callers that act one observation at a time (render, rollout, tests).
class PolicyActor {
 public:
  /// Acts with `policy` (kept by reference), sampling with an RNG seeded `seed`, or greedily.
  PolicyActor(const Policy& policy, bool greedy, uint64_t seed);
  /// The action for `obs`.
  int operator()(std::span<const double> obs);

 private:
  const Policy& policy_;
  bool greedy_;
  Rng rng_;
  Eigen::VectorXd scratch_;
};

}  // namespace cipg
