#pragma once
// SIMD kernels of the batched features and policy (Google Highway, runtime dispatch). Blocks are
// structure-of-arrays: row r of a block holds one quantity for every lane, rows `stride` apart, and
// kernels compute lanes [0, count) in whole vectors (stride is a multiple of 16, so the padding
// absorbs the tail). Each lane's arithmetic is element-wise and in a fixed order, so its result does
// not depend on count, stride or its lane index. Not installed: used by features.cc and policy.cc.

namespace cipg::batch_kernels {

/// out[k][i] = exp(-(z_i - centers[k])^2 * inv_two_sigma_sq) with z_i = obs[i] * inv_scale, for the
/// `num_centers` centres (out: num_centers rows).
void rbf_factors(const double* obs, double inv_scale, const double* centers, int num_centers, double inv_two_sigma_sq,
                 double* out, int stride, int count);
/// out[i] = a[i] * b[i] (one row).
void multiply_rows(const double* a, const double* b, double* out, int count);
/// Gibbs probabilities: logits l_a = sum_k u(k, a) phi[k] (k ascending, separate multiply and add)
/// with u column-major n x m, then exp(l_a - max_b l_b) / sum_b; probs: m rows.
void gibbs_probabilities(const double* u, int n, int m, const double* phi, double* probs, int stride, int count);
/// Greedy actions: the first action of largest logit per lane (logits as in gibbs_probabilities).
void gibbs_greedy(const double* u, int n, int m, const double* phi, int* actions, double* scratch, int stride,
                  int count);

}  // namespace cipg::batch_kernels
