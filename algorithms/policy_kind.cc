#include "algorithms/policy_kind.h"

#include <cmath>
#include <stdexcept>

#include "algorithms/gibbs_kind.h"
#include "core/error.h"

namespace cipg {

const Eigen::MatrixXd* PolicyData::array(std::string_view name) const {
  for (const auto& [n, a] : arrays)
    if (n == name) return &a;
  return nullptr;
}

bool PolicyData::operator==(const PolicyData& other) const {
  if (kind != other.kind || settings != other.settings || arrays.size() != other.arrays.size()) return false;
  for (size_t i = 0; i < arrays.size(); ++i) {
    const auto& [name, a] = arrays[i];
    const auto& [other_name, b] = other.arrays[i];
    if (name != other_name || a.rows() != b.rows() || a.cols() != b.cols() || a != b) return false;
  }
  return true;
}

bool Policy::probabilities(std::span<const double>, std::span<double>, std::span<double>) const { return false; }

size_t Policy::block_scratch_size(int) const { return 0; }

bool Policy::act_block(const ObservationBlock&, std::span<Rng>, bool, std::span<int>, std::span<double>) const {
  return false;
}

double Policy::parameter_norm() const { return std::numeric_limits<double>::quiet_NaN(); }

namespace {

std::deque<PolicyKindEntry>& registry() {
  static std::deque<PolicyKindEntry> entries = [] {
    std::deque<PolicyKindEntry> r;
    r.push_back(gibbs_policy_kind());
    return r;
  }();
  return entries;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> names;
  for (const auto& e : registry()) names.push_back(e.name);
  return names;
}

}  // namespace

const std::deque<PolicyKindEntry>& policy_kind_registry() { return registry(); }

void register_policy_kind(PolicyKindEntry entry) {
  if (entry.name.empty() || !entry.make)
    throw std::invalid_argument("register_policy_kind: a name and a factory are required");
  for (const auto& e : registry())
    if (e.name == entry.name)
      throw std::invalid_argument("register_policy_kind: '" + entry.name + "' is already registered");
  registry().push_back(std::move(entry));
}

const PolicyKindEntry& find_policy_kind(std::string_view name) {
  for (const auto& e : registry())
    if (e.name == name) return e;
  throw InputError("unknown policy kind '" + std::string(name) + "'; valid policy kinds: " + join_names(kind_names()));
}

std::unique_ptr<Policy> make_policy(const PolicyData& data, const PolicyContext& context) {
  return find_policy_kind(data.kind).make(data, context);
}

PolicyActor::PolicyActor(const Policy& policy, bool greedy, uint64_t seed)
    : policy_(policy), greedy_(greedy), rng_(seed), scratch_(static_cast<Eigen::Index>(policy.scratch_size())) {}

int PolicyActor::operator()(std::span<const double> obs) {
  const std::span<double> scratch(scratch_.data(), static_cast<size_t>(scratch_.size()));
  return greedy_ ? policy_.mode(obs, scratch) : policy_.act(obs, rng_, scratch);
}

}  // namespace cipg
