#include "algorithms/critic.h"

#include <cmath>

#include "core/error.h"

namespace cipg {

std::string NumericalFault::describe() const {
  if (kind == Kind::kNone) return "none";
  std::string what = kind == Kind::kSmallDenominator ? "near-zero Sherman-Morrison denominator" : "non-finite value";
  std::string where = std::string(step) + (index >= 0 ? " (coordinate " + std::to_string(index) + ")" : "");
  return what + " " + format_double(value) + " at sample " + std::to_string(sample) + ", step " + where;
}

void CriticParams::bind(ParamList& p) {
  p.real("critic_xi", xi, "", "l2 regularisation parameter xi (P0 = I/xi)", {1e-300, 1e300});
  p.real("critic_min_denominator", min_denominator, "", "fault when |1 + v^T P u| falls below it", {1e-300, 1});
  p.enumeration("critic_frrc_weight", frrc_weight, {"literal", "2n"},
                "FRRC weight per update: 2n xi (default; RRC's total ridge, the paper's Fig. 2 argument) or xi (literal) (OPEN)");
  p.real("critic_td_alpha0", td_alpha0, "", "TD(0) step-size scale alpha0", {0, 1e6});
  p.real("critic_td_alpha_c", td_alpha_c, "", "TD(0) step-size constant alpha_c", {1e-12, 1e12});
}

namespace {

// P -= a b^T for a column-major P, one contiguous pass per column. Plain loops that the compiler
// vectorises: at these sizes (P is 20-26 wide) they beat Eigen's expression and outer-product
// paths by 25-35% (measured, docs/algorithms.md).
void rank1_update(Eigen::MatrixXd& p, const Eigen::VectorXd& a, const Eigen::RowVectorXd& b) {
  const Eigen::Index rows = p.rows();
  const double* av = a.data();
  for (Eigen::Index c = 0; c < p.cols(); ++c) {
    double* col = p.data() + c * rows;
    const double bc = b(c);
    for (Eigen::Index r = 0; r < rows; ++r) col[r] -= bc * av[r];
  }
}

// P -= a1 b1^T + a2 b2^T (+ a3 b3^T if a3 is given), in one pass over P.
void rank_update(Eigen::MatrixXd& p, const Eigen::VectorXd& a1, const Eigen::RowVectorXd& b1, const Eigen::VectorXd& a2,
                 const Eigen::RowVectorXd& b2, const Eigen::VectorXd* a3, const Eigen::RowVectorXd* b3) {
  const Eigen::Index rows = p.rows();
  const double *x1 = a1.data(), *x2 = a2.data(), *x3 = a3 ? a3->data() : nullptr;
  for (Eigen::Index c = 0; c < p.cols(); ++c) {
    double* col = p.data() + c * rows;
    const double y1 = b1(c), y2 = b2(c);
    if (x3) {
      const double y3 = (*b3)(c);
      for (Eigen::Index r = 0; r < rows; ++r) col[r] -= y1 * x1[r] + y2 * x2[r] + y3 * x3[r];
    } else {
      for (Eigen::Index r = 0; r < rows; ++r) col[r] -= y1 * x1[r] + y2 * x2[r];
    }
  }
}

}  // namespace

bool Critic::fail(NumericalFault::Kind kind, const char* step, double value, int index) {
  fault_.kind = kind;
  fault_.sample = samples_;
  fault_.step = step;
  fault_.index = index;
  fault_.value = value;
  return false;
}

// ---------------------------------------------------------------------------------------------
RlstdCritic::RlstdCritic(int n, const CriticParams& params)
    : Critic(n), params_(params), p_(n, n), theta_(n), d_(n), q_(n), dp_(n) {
  reset();
}

void RlstdCritic::reset() {
  p_.setIdentity();
  p_ /= params_.xi;
  theta_.setZero();
  samples_ = 0;
  fault_ = {};
}

bool RlstdCritic::update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
                         const Eigen::Ref<const Eigen::VectorXd>& phi_next) {
  if (fault_) return false;
  d_ = phi - discount * phi_next;
  q_.noalias() = p_ * phi;                 // q = P phi
  const double den = 1.0 + d_.dot(q_);     // 1 + d^T P phi
  if (!(std::fabs(den) >= params_.min_denominator))
    return fail(std::isfinite(den) ? NumericalFault::Kind::kSmallDenominator : NumericalFault::Kind::kNonFinite,
                "rank-1 phi d", den);
  const double error = reward - d_.dot(theta_);
  q_ /= den;                               // k = P phi / (1 + d^T P phi)
  theta_ += error * q_;                    // theta += k (r - d^T theta)
  dp_.noalias() = d_.transpose() * p_;     // d^T P
  rank1_update(p_, q_, dp_);               // P -= k d^T P
  if (!std::isfinite(theta_.sum())) return fail(NumericalFault::Kind::kNonFinite, "theta", theta_.sum());
  ++samples_;  // counted once it succeeded: a fault names the 0-based index of the failing sample
  return true;
}

// ---------------------------------------------------------------------------------------------
GradientCorrectionCritic::GradientCorrectionCritic(int n, Regularization regularization, const CriticParams& params)
    : Critic(n),
      params_(params),
      regularization_(regularization),
      reg_weight_(regularization == Regularization::kCyclicCoordinate &&
                          params.frrc_weight == CriticParams::FrrcWeight::kTwoN
                      ? 2.0 * n * params.xi
                      : params.xi),
      p_(2 * n, 2 * n),
      rho_(2 * n),
      b_(2 * n),
      u1_(2 * n),
      u2_(2 * n),
      a1_(2 * n),
      a2_(2 * n),
      a3_(2 * n),
      b1_(2 * n),
      b2_(2 * n),
      b3_(2 * n),
      d_(n) {
  reset();
}

const char* GradientCorrectionCritic::name() const {
  switch (regularization_) {
    case Regularization::kNone:
      return "rc";
    case Regularization::kEveryCoordinate:
      return "rrc";
    case Regularization::kCyclicCoordinate:
      return "frrc";
  }
  return "?";
}

void GradientCorrectionCritic::reset() {
  p_.setIdentity();
  p_ /= params_.xi;
  rho_.setZero();
  b_.setZero();
  next_p_ = 0;
  samples_ = 0;
  fault_ = {};
}

bool GradientCorrectionCritic::check(double den, const char* step, int index) {
  if (std::fabs(den) >= params_.min_denominator) return true;
  return fail(std::isfinite(den) ? NumericalFault::Kind::kSmallDenominator : NumericalFault::Kind::kNonFinite, step,
              den, index);
}

bool GradientCorrectionCritic::update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
                                      const Eigen::Ref<const Eigen::VectorXd>& phi_next) {
  if (fault_) return false;
  const int n = n_, n2 = 2 * n_;
  u1_.head(n) = phi;
  u1_.tail(n) = phi;
  u2_.head(n) = discount * phi_next;
  u2_.tail(n) = phi;
  d_ = phi - discount * phi_next;
  a1_.noalias() = p_ * u1_;                     // P u1
  a2_.noalias() = p_ * u2_;                     // P u2
  b1_.noalias() = d_.transpose() * p_.topRows(n);      // v1^T P, v1 = [d; 0]
  b2_.noalias() = phi.transpose() * p_.bottomRows(n);  // v2^T P, v2 = [0; phi]

  // eq. 17: first Sherman-Morrison step
  const double den1 = 1.0 + b1_.dot(u1_);
  if (!check(den1, "rank-2 u1 v1")) return false;
  a1_ /= den1;
  // eq. 18 on D = P - a1 b1: D u2 and v2^T D from the vectors already computed
  const double v2_p_u1 = b2_.dot(u1_);
  a2_.noalias() -= b1_.dot(u2_) * a1_;
  b2_.noalias() -= (v2_p_u1 / den1) * b1_;
  const double den2 = 1.0 + b2_.dot(u2_);
  if (!check(den2, "rank-2 u2 v2")) return false;
  a2_ /= den2;

  b_.noalias() += reward * u1_;

  bool cyclic = regularization_ == Regularization::kCyclicCoordinate;
  if (cyclic) {
    // eq. 20 on D2 = D - a2 b2: its column and row p and diagonal entry from the factors
    const int p = next_p_;
    a3_ = p_.col(p) - b1_(p) * a1_ - b2_(p) * a2_;
    b3_ = p_.row(p) - a1_(p) * b1_ - a2_(p) * b2_;
    const double den3 = 1.0 + reg_weight_ * a3_(p);
    if (!check(den3, "regularization", p)) return false;
    a3_ *= reg_weight_ / den3;
    next_p_ = (p + 1) % n2;
  }
  // one pass over P for all rank-1 terms
  rank_update(p_, a1_, b1_, a2_, b2_, cyclic ? &a3_ : nullptr, cyclic ? &b3_ : nullptr);

  if (regularization_ == Regularization::kEveryCoordinate) {
    // eq. 19: P <- P - xi P[:,j] P[j,:] / (1 + xi P[j,j]) for j = 1..2n, in order
    for (int j = 0; j < n2; ++j) {
      const double den = 1.0 + reg_weight_ * p_(j, j);
      if (!check(den, "regularization", j)) return false;
      a3_ = p_.col(j) * (reg_weight_ / den);
      b3_ = p_.row(j);
      rank1_update(p_, a3_, b3_);
    }
  }
  // rho_k = P_k b_k, as the paper computes it: an O(n) recursive update of rho is cheaper but
  // drifts from P b by eps |P| |b| per step, which at xi = 1e-7 (|P| ~ 1e7) costs 400x accuracy
  rho_.noalias() = p_ * b_;
  if (!std::isfinite(rho_.sum())) return fail(NumericalFault::Kind::kNonFinite, "rho", rho_.sum());
  ++samples_;  // counted once it succeeded: a fault names the 0-based index of the failing sample
  return true;
}

// ---------------------------------------------------------------------------------------------
Td0Critic::Td0Critic(int n, const CriticParams& params) : Critic(n), params_(params), v_(n) { reset(); }

void Td0Critic::reset() {
  v_.setZero();
  samples_ = 0;
  fault_ = {};
}

double Td0Critic::next_step_size() const {
  return params_.td_alpha0 * params_.td_alpha_c /
         (params_.td_alpha_c + std::pow(static_cast<double>(samples_), 2.0 / 3.0));
}

bool Td0Critic::update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
                       const Eigen::Ref<const Eigen::VectorXd>& phi_next) {
  if (fault_) return false;
  const double delta = reward + discount * v_.dot(phi_next) - v_.dot(phi);
  v_ += (next_step_size() * delta) * phi;
  if (!std::isfinite(v_.sum())) return fail(NumericalFault::Kind::kNonFinite, "v", v_.sum());
  ++samples_;  // counted once it succeeded: a fault names the 0-based index of the failing sample
  return true;
}

// ---------------------------------------------------------------------------------------------
CriticKind parse_critic_kind(const std::string& name) {
  for (CriticKind k : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0})
    if (name == critic_kind_name(k)) return k;
  throw InputError("unknown critic '" + name + "'; valid critics: rlstd, rc, rrc, frrc, td0");
}

const char* critic_kind_name(CriticKind kind) {
  switch (kind) {
    case CriticKind::kRlstd:
      return "rlstd";
    case CriticKind::kRc:
      return "rc";
    case CriticKind::kRrc:
      return "rrc";
    case CriticKind::kFrrc:
      return "frrc";
    case CriticKind::kTd0:
      return "td0";
  }
  return "?";
}

std::unique_ptr<Critic> make_critic(CriticKind kind, int n, const CriticParams& params) {
  using R = GradientCorrectionCritic::Regularization;
  switch (kind) {
    case CriticKind::kRlstd:
      return std::make_unique<RlstdCritic>(n, params);
    case CriticKind::kRc:
      return std::make_unique<GradientCorrectionCritic>(n, R::kNone, params);
    case CriticKind::kRrc:
      return std::make_unique<GradientCorrectionCritic>(n, R::kEveryCoordinate, params);
    case CriticKind::kFrrc:
      return std::make_unique<GradientCorrectionCritic>(n, R::kCyclicCoordinate, params);
    case CriticKind::kTd0:
      return std::make_unique<Td0Critic>(n, params);
  }
  throw std::logic_error("make_critic: unknown kind");
}

}  // namespace cipg
