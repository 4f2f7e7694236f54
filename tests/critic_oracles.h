#pragma once
// Explicit (batch) solutions of the critics' linear systems, for oracle tests.

#include <vector>

#include <Eigen/Dense>

#include "core/rng.h"

namespace cipg::testing {

/// One transition of a feature stream.
struct FeatureSample {
  Eigen::VectorXd phi, phi_next;
  double reward = 0;
  double discount = 0;
};

/// A random well-conditioned stream: phi, phi' ~ U[-1, 1]^n, r ~ U[-1, 1], discount `gamma`.
inline std::vector<FeatureSample> random_stream(int n, int k, double gamma, uint64_t seed) {
  Rng rng(seed);
  std::vector<FeatureSample> out(static_cast<size_t>(k));
  for (auto& s : out) {
    s.phi.resize(n);
    s.phi_next.resize(n);
    for (int i = 0; i < n; ++i) s.phi(i) = rng.uniform(-1, 1);
    for (int i = 0; i < n; ++i) s.phi_next(i) = rng.uniform(-1, 1);
    s.reward = rng.uniform(-1, 1);
    s.discount = gamma;
  }
  return out;
}

/// RLSTD: A = xi I + sum phi d^T, b = sum r phi over the first k samples; returns A^{-1} b.
inline Eigen::VectorXd rlstd_batch(const std::vector<FeatureSample>& s, int k, double xi) {
  const auto n = s[0].phi.size();
  Eigen::MatrixXd a = xi * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < k; ++i) {
    a += s[i].phi * (s[i].phi - s[i].discount * s[i].phi_next).transpose();
    b += s[i].reward * s[i].phi;
  }
  return a.fullPivLu().solve(b);
}

/// The RC-family system after k samples, G = diag_reg + sum of the rank-2 sample terms, b = sum [r phi; r phi].
struct GcSystem {
  Eigen::MatrixXd g;
  Eigen::VectorXd b;
};

/// Sum of the sample terms [[phi d^T, g phi' phi^T], [phi d^T, phi phi^T]] plus `reg` (2n x 2n).
inline GcSystem gc_system(const std::vector<FeatureSample>& s, int k, const Eigen::MatrixXd& reg) {
  const auto n = s[0].phi.size();
  GcSystem sys{reg, Eigen::VectorXd::Zero(2 * n)};
  for (int i = 0; i < k; ++i) {
    const Eigen::VectorXd d = s[i].phi - s[i].discount * s[i].phi_next;
    sys.g.topLeftCorner(n, n) += s[i].phi * d.transpose();
    sys.g.topRightCorner(n, n) += s[i].discount * s[i].phi_next * s[i].phi.transpose();
    sys.g.bottomLeftCorner(n, n) += s[i].phi * d.transpose();
    sys.g.bottomRightCorner(n, n) += s[i].phi * s[i].phi.transpose();
    sys.b.head(n) += s[i].reward * s[i].phi;
    sys.b.tail(n) += s[i].reward * s[i].phi;
  }
  return sys;
}

/// rho = G^{-1} b of a system.
inline Eigen::VectorXd solve(const GcSystem& sys) { return sys.g.fullPivLu().solve(sys.b); }

}  // namespace cipg::testing
