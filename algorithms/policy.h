#pragma once
// The Gibbs (softmax) actor of the paper (eq. 22, 29; docs/algorithms.md).
//
// State-action features put phi_s (n) into the block of action a of an (n m)-vector, so the
// logits are l_a = u_a^T phi_s with u = [u_1; ...; u_m] stored as an n x m matrix U (column a = u_a):
//   pi_u(a|s) = exp(l_a - max_b l_b) / sum_b exp(l_b - max_b l_b)
//   psi(s, a) = phi_sa - sum_b pi_u(b|s) phi_sb     (compatible features; block b = (1[b=a] - pi_b) phi_s)
// psi is the gradient of log pi_u(a|s) with respect to u.

#include <Eigen/Dense>

#include "core/rng.h"

namespace cipg {

/// A Gibbs policy over block state-action features with parameters U (n x m).
class GibbsPolicy {
 public:
  /// A policy over n state features and m actions with U = 0 (uniform).
  GibbsPolicy(int n, int m) : u_(Eigen::MatrixXd::Zero(n, m)) {}

  /// Number of state features n.
  int feature_dim() const { return static_cast<int>(u_.rows()); }
  /// Number of actions m.
  int num_actions() const { return static_cast<int>(u_.cols()); }
  /// Parameters U (n x m), column a = u_a.
  const Eigen::MatrixXd& parameters() const { return u_; }
  /// Mutable parameters U (n x m).
  Eigen::MatrixXd& parameters() { return u_; }

  /// Writes pi(.|s) (m) for state features phi (n).
  void probabilities(const Eigen::Ref<const Eigen::VectorXd>& phi, Eigen::Ref<Eigen::VectorXd> probs) const;
  /// Draws an action from probabilities `probs` (m) with one uniform draw of `rng`.
  static int sample(const Eigen::Ref<const Eigen::VectorXd>& probs, Rng& rng);
  /// The most probable action (lowest index on ties).
  int greedy(const Eigen::Ref<const Eigen::VectorXd>& phi) const;
  /// Writes pi(.|s) of lanes [0, count) into `probs` (m rows, `stride` apart) from the feature block
  /// `phi` (n rows, `stride` apart, a multiple of 16); SIMD across lanes (logits summed over
  /// features in ascending order, Highway exp), so it may differ from probabilities() by rounding.
  void probabilities_batch(const double* phi, int stride, int count, double* probs) const;
  /// Writes the most probable action of lanes [0, count) (lowest index on ties); `scratch` holds
  /// m * stride doubles.
  void greedy_batch(const double* phi, int stride, int count, int* actions, double* scratch) const;
  /// Draws an action from lane `lane` of a probability block (m rows, `stride` apart) with one
  /// uniform draw of `rng`, by the rule of sample().
  static int sample_lane(const double* probs, int stride, int m, int lane, Rng& rng);
  /// Writes psi(s, a) as an n x m matrix (block b in column b) given pi(.|s) `probs`.
  void compatible_features(const Eigen::Ref<const Eigen::VectorXd>& phi, int action,
                           const Eigen::Ref<const Eigen::VectorXd>& probs, Eigen::Ref<Eigen::MatrixXd> psi) const;
  /// U += step * psi(s, a), without forming psi: column b += step (1[b=a] - probs_b) phi.
  void ascend(const Eigen::Ref<const Eigen::VectorXd>& phi, int action, const Eigen::Ref<const Eigen::VectorXd>& probs,
              double step);

 private:
  Eigen::MatrixXd u_;
};

}  // namespace cipg
