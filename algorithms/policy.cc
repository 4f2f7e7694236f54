#include "algorithms/policy.h"

#include <cmath>

#include "algorithms/batch_kernels.h"

namespace cipg {

void GibbsPolicy::probabilities(const Eigen::Ref<const Eigen::VectorXd>& phi, Eigen::Ref<Eigen::VectorXd> probs) const {
  const int m = num_actions();
  // logits l_a = u_a^T phi, as m dot products (a general GEMV costs more at these sizes)
  int top = 0;
  for (int a = 0; a < m; ++a) {
    probs(a) = u_.col(a).dot(phi);
    if (probs(a) > probs(top)) top = a;
  }
  const double top_logit = probs(top);
  double total = 0;
  for (int a = 0; a < m; ++a) {
    probs(a) = a == top ? 1.0 : std::exp(probs(a) - top_logit);  // exp(0) = 1 exactly
    total += probs(a);
  }
  probs /= total;
}

namespace {

// The first action whose cumulative probability exceeds the uniform draw x (the last one otherwise).
int inverse_cdf(const double* probs, long stride, int m, double x) {
  double cumulative = 0;
  for (int a = 0; a < m - 1; ++a) {
    cumulative += probs[a * stride];
    if (x < cumulative) return a;
  }
  return m - 1;
}

}  // namespace

int GibbsPolicy::sample(const Eigen::Ref<const Eigen::VectorXd>& probs, Rng& rng) {
  return inverse_cdf(probs.data(), probs.innerStride(), static_cast<int>(probs.size()), rng.uniform());
}

int GibbsPolicy::sample_lane(const double* probs, int stride, int m, int lane, Rng& rng) {
  return inverse_cdf(probs + lane, stride, m, rng.uniform());
}

void GibbsPolicy::probabilities_batch(const double* phi, int stride, int count, double* probs) const {
  batch_kernels::gibbs_probabilities(u_.data(), feature_dim(), num_actions(), phi, probs, stride, count);
}

void GibbsPolicy::greedy_batch(const double* phi, int stride, int count, int* actions, double* scratch) const {
  batch_kernels::gibbs_greedy(u_.data(), feature_dim(), num_actions(), phi, actions, scratch, stride, count);
}

int GibbsPolicy::greedy(const Eigen::Ref<const Eigen::VectorXd>& phi) const {
  int best = 0;
  double best_logit = u_.col(0).dot(phi);
  for (int a = 1; a < num_actions(); ++a) {
    const double l = u_.col(a).dot(phi);
    if (l > best_logit) {
      best_logit = l;
      best = a;
    }
  }
  return best;
}

void GibbsPolicy::compatible_features(const Eigen::Ref<const Eigen::VectorXd>& phi, int action,
                                      const Eigen::Ref<const Eigen::VectorXd>& probs,
                                      Eigen::Ref<Eigen::MatrixXd> psi) const {
  for (int b = 0; b < num_actions(); ++b) psi.col(b) = ((b == action ? 1.0 : 0.0) - probs(b)) * phi;
}

void GibbsPolicy::ascend(const Eigen::Ref<const Eigen::VectorXd>& phi, int action,
                         const Eigen::Ref<const Eigen::VectorXd>& probs, double step) {
  for (int b = 0; b < num_actions(); ++b) u_.col(b) += (step * ((b == action ? 1.0 : 0.0) - probs(b))) * phi;
}

}  // namespace cipg
