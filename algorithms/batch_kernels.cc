#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "algorithms/batch_kernels.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "algorithms/batch_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace cipg::batch_kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void RbfFactors(const double* obs, double inv_scale, const double* centers, int num_centers, double inv_two_sigma_sq,
                double* out, int stride, int count) {
  const hn::ScalableTag<double> d;
  const auto scale = hn::Set(d, inv_scale), width = hn::Set(d, inv_two_sigma_sq);
  const int n = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += n) {
    const auto z = hn::Mul(hn::LoadU(d, obs + i), scale);
    for (int k = 0; k < num_centers; ++k) {
      // exp(-diff * diff * inv_two_sigma_sq), as the scalar RbfFeatures::compute orders it
      const auto diff = hn::Sub(z, hn::Set(d, centers[k]));
      hn::StoreU(hn::Exp(d, hn::Mul(hn::Mul(hn::Neg(diff), diff), width)), d, out + static_cast<long>(k) * stride + i);
    }
  }
}

void MultiplyRows(const double* a, const double* b, double* out, int count) {
  const hn::ScalableTag<double> d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += n) hn::StoreU(hn::Mul(hn::LoadU(d, a + i), hn::LoadU(d, b + i)), d, out + i);
}

// logits row a = sum_k u(k, a) phi[k], k ascending, into out (m rows)
template <class D>
void Logits(D d, const double* u, int n, int m, const double* phi, double* out, int stride, int i) {
  for (int a = 0; a < m; ++a) {
    const double* col = u + static_cast<long>(a) * n;
    auto acc = hn::Mul(hn::Set(d, col[0]), hn::LoadU(d, phi + i));
    for (int k = 1; k < n; ++k) acc = hn::Add(acc, hn::Mul(hn::Set(d, col[k]), hn::LoadU(d, phi + static_cast<long>(k) * stride + i)));
    hn::StoreU(acc, d, out + static_cast<long>(a) * stride + i);
  }
}

void GibbsProbabilities(const double* u, int n, int m, const double* phi, double* probs, int stride, int count) {
  const hn::ScalableTag<double> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += lanes) {
    Logits(d, u, n, m, phi, probs, stride, i);
    auto top = hn::LoadU(d, probs + i);
    for (int a = 1; a < m; ++a) top = hn::Max(top, hn::LoadU(d, probs + static_cast<long>(a) * stride + i));
    // exp(l_a - top); the top logit gives exp(0) = 1 exactly, as in the scalar policy
    auto total = hn::Zero(d);
    for (int a = 0; a < m; ++a) {
      double* row = probs + static_cast<long>(a) * stride + i;
      const auto e = hn::Exp(d, hn::Sub(hn::LoadU(d, row), top));
      hn::StoreU(e, d, row);
      total = hn::Add(total, e);
    }
    for (int a = 0; a < m; ++a) {
      double* row = probs + static_cast<long>(a) * stride + i;
      hn::StoreU(hn::Div(hn::LoadU(d, row), total), d, row);
    }
  }
}

void GibbsGreedy(const double* u, int n, int m, const double* phi, int* actions, double* scratch, int stride,
                 int count) {
  const hn::ScalableTag<double> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < count; i += lanes) Logits(d, u, n, m, phi, scratch, stride, i);
  for (int i = 0; i < count; ++i) {
    int best = 0;
    for (int a = 1; a < m; ++a)
      if (scratch[static_cast<long>(a) * stride + i] > scratch[static_cast<long>(best) * stride + i]) best = a;
    actions[i] = best;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace cipg::batch_kernels
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace cipg::batch_kernels {

HWY_EXPORT(RbfFactors);
HWY_EXPORT(MultiplyRows);
HWY_EXPORT(GibbsProbabilities);
HWY_EXPORT(GibbsGreedy);

void rbf_factors(const double* obs, double inv_scale, const double* centers, int num_centers, double inv_two_sigma_sq,
                 double* out, int stride, int count) {
  HWY_DYNAMIC_DISPATCH(RbfFactors)(obs, inv_scale, centers, num_centers, inv_two_sigma_sq, out, stride, count);
}
void multiply_rows(const double* a, const double* b, double* out, int count) {
  HWY_DYNAMIC_DISPATCH(MultiplyRows)(a, b, out, count);
}
void gibbs_probabilities(const double* u, int n, int m, const double* phi, double* probs, int stride, int count) {
  HWY_DYNAMIC_DISPATCH(GibbsProbabilities)(u, n, m, phi, probs, stride, count);
}
void gibbs_greedy(const double* u, int n, int m, const double* phi, int* actions, double* scratch, int stride,
                  int count) {
  HWY_DYNAMIC_DISPATCH(GibbsGreedy)(u, n, m, phi, actions, scratch, stride, count);
}

}  // namespace cipg::batch_kernels
#endif  // HWY_ONCE
