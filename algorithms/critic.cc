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
  p.real("critic_min_denominator", min_denominator, "", "fault when |1 + v^T P u| falls below it", {0, 1});
  p.enumeration("critic_frrc_weight", frrc_weight, {"literal", "2n"},
                "FRRC weight per update: xi (literal) or 2n xi (OPEN)");
  p.real("critic_td_alpha0", td_alpha0, "", "TD(0) step-size scale alpha0", {0, 1e6});
  p.real("critic_td_alpha_c", td_alpha_c, "", "TD(0) step-size constant alpha_c", {1e-12, 1e12});
}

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
  p_.noalias() -= q_ * dp_;                // P -= k d^T P
  ++samples_;
  if (!std::isfinite(theta_.sum())) return fail(NumericalFault::Kind::kNonFinite, "theta", theta_.sum());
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
      d_(n),
      u_(2 * n),
      pu_(2 * n),
      col_(2 * n),
      vp_(2 * n),
      row_(2 * n) {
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

bool GradientCorrectionCritic::sherman_morrison(const char* step) {
  // P <- P - (P u)(v^T P) / (1 + v^T P u), with pu_ = P u and vp_ = v^T P already computed;
  // v^T P u is evaluated as (v^T P) u.
  const double den = 1.0 + vp_.dot(u_);
  if (!(std::fabs(den) >= params_.min_denominator))
    return fail(std::isfinite(den) ? NumericalFault::Kind::kSmallDenominator : NumericalFault::Kind::kNonFinite, step,
                den);
  pu_ /= den;
  p_.noalias() -= pu_ * vp_;
  return true;
}

bool GradientCorrectionCritic::regularize(int j) {
  // adds w e_j e_j^T to G:  P <- P - w P[:,j] P[j,:] / (1 + w P[j,j])
  const double den = 1.0 + reg_weight_ * p_(j, j);
  if (!(std::fabs(den) >= params_.min_denominator))
    return fail(std::isfinite(den) ? NumericalFault::Kind::kSmallDenominator : NumericalFault::Kind::kNonFinite,
                "regularization", den, j);
  col_ = p_.col(j) * (reg_weight_ / den);
  row_ = p_.row(j);
  p_.noalias() -= col_ * row_;
  return true;
}

bool GradientCorrectionCritic::update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
                                      const Eigen::Ref<const Eigen::VectorXd>& phi_next) {
  if (fault_) return false;
  const int n = n_;
  // rank-1 step 1: u1 = [phi; phi], v1 = [phi - g phi'; 0]
  u_.head(n) = phi;
  u_.tail(n) = phi;
  pu_.noalias() = p_ * u_;
  d_ = phi - discount * phi_next;
  vp_.noalias() = d_.transpose() * p_.topRows(n);
  if (!sherman_morrison("rank-2 u1 v1")) return false;
  // rank-1 step 2: u2 = [g phi'; phi], v2 = [0; phi]
  u_.head(n) = discount * phi_next;
  pu_.noalias() = p_ * u_;
  vp_.noalias() = phi.transpose() * p_.bottomRows(n);
  if (!sherman_morrison("rank-2 u2 v2")) return false;
  // sustained regularisation
  if (regularization_ == Regularization::kEveryCoordinate) {
    for (int j = 0; j < 2 * n; ++j)
      if (!regularize(j)) return false;
  } else if (regularization_ == Regularization::kCyclicCoordinate) {
    if (!regularize(next_p_)) return false;
    next_p_ = (next_p_ + 1) % (2 * n);
  }
  b_.head(n) += reward * phi;
  b_.tail(n) += reward * phi;
  rho_.noalias() = p_ * b_;
  ++samples_;
  if (!std::isfinite(rho_.sum())) return fail(NumericalFault::Kind::kNonFinite, "rho", rho_.sum());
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
  ++samples_;
  if (!std::isfinite(v_.sum())) return fail(NumericalFault::Kind::kNonFinite, "v", v_.sum());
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
