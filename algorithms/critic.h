#pragma once
// Linear critics V(s) = theta^T phi(s) (docs/algorithms.md): RLSTD, RC, RRC, FRRC and TD(0).
//
// Every least-squares critic keeps P, the inverse of its state matrix, as one dense matrix
// (n x n for RLSTD, 2n x 2n for the RC family) updated in place by general (non-symmetric)
// Sherman-Morrison steps  P <- P - (P u)(v^T P) / (1 + v^T P u).  Updates allocate nothing.
// A denominator whose magnitude falls below `min_denominator`, or a non-finite parameter, is a
// numerical fault: the critic records it (sample, step, value), refuses further updates until
// reset, and the caller decides what to do.

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "core/params.h"

namespace cipg {

/// A detected numerical fault of a critic (or an actor) update.
struct NumericalFault {
  enum class Kind { kNone, kSmallDenominator, kNonFinite };
  Kind kind = Kind::kNone;
  long long sample = -1;   ///< 0-based sample index since the last reset
  const char* step = "";   ///< which step of the update ("rank-2 u1 v1", "regularization", "theta", ...)
  int index = -1;          ///< coordinate of a regularization step, else -1
  double value = 0;        ///< the offending denominator or value

  /// True if a fault was recorded.
  explicit operator bool() const { return kind != Kind::kNone; }
  /// One line naming the kind, sample, step and value.
  std::string describe() const;
};

/// The five critics.
enum class CriticKind { kRlstd, kRc, kRrc, kFrrc, kTd0 };

/// Parameters of every critic; unused fields are ignored by a given kind.
struct CriticParams {
  enum class FrrcWeight { kLiteral, kTwoN };
  double xi = 1e-4;                 ///< l2 regularisation: P0 = I / xi [paper on the chain; OPEN on other tasks]
  double min_denominator = 1e-10;   ///< |1 + v^T P u| below this is a fault (Assumption 3)
  FrrcWeight frrc_weight = FrrcWeight::kTwoN;  ///< OPEN (frrc weight): 2n xi (default, the paper's Fig. 2 argument) or xi per update
  double td_alpha0 = 0.1;           ///< TD(0) step size alpha_t = alpha0 alpha_c / (alpha_c + t^(2/3)) [choice]
  double td_alpha_c = 1000;         ///< [choice]

  /// Registers the fields for listing, validation and assignment (names prefixed "critic_").
  void bind(ParamList& p);
};

/// The common interface of the critics.
class Critic {
 public:
  virtual ~Critic() = default;
  /// Short name ("rlstd", "rc", "rrc", "frrc", "td0").
  virtual const char* name() const = 0;
  /// Feature dimension n.
  int feature_dim() const { return n_; }
  /// Returns to the initial state (theta = 0, P = I / xi, counters 0, fault cleared).
  virtual void reset() = 0;
  /// Updates on one transition: features phi (n), reward r, discount g (gamma, or 0 at a terminal
  /// next state) and next features phi_next (n). Returns false, and records fault(), on a fault.
  virtual bool update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
                      const Eigen::Ref<const Eigen::VectorXd>& phi_next) = 0;
  /// Value weights theta (n).
  virtual Eigen::Ref<const Eigen::VectorXd> theta() const = 0;
  /// Every learned parameter: rho = [theta; w] (2n) for the RC family, theta (n) otherwise.
  virtual Eigen::Ref<const Eigen::VectorXd> weights() const = 0;
  /// V(phi) = theta^T phi.
  double value(const Eigen::Ref<const Eigen::VectorXd>& phi) const { return theta().dot(phi); }
  /// Samples consumed since the last reset.
  long long samples() const { return samples_; }
  /// The recorded fault (kind kNone if none).
  const NumericalFault& fault() const { return fault_; }

 protected:
  explicit Critic(int n) : n_(n) {}
  /// Records a fault at the current sample and returns false.
  bool fail(NumericalFault::Kind kind, const char* step, double value, int index = -1);
  int n_;
  long long samples_ = 0;
  NumericalFault fault_;
};

/// Recursive LSTD [Bradtke & Barto 1996]: theta_k = (xi I + sum phi d^T)^{-1} sum r phi, d = phi - g phi'.
class RlstdCritic final : public Critic {
 public:
  RlstdCritic(int n, const CriticParams& params);
  const char* name() const override { return "rlstd"; }
  void reset() override;
  bool update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
              const Eigen::Ref<const Eigen::VectorXd>& phi_next) override;
  Eigen::Ref<const Eigen::VectorXd> theta() const override { return theta_; }
  Eigen::Ref<const Eigen::VectorXd> weights() const override { return theta_; }
  /// P = A^{-1} (n x n).
  const Eigen::MatrixXd& inverse() const { return p_; }

 private:
  CriticParams params_;
  Eigen::MatrixXd p_;      // n x n
  Eigen::VectorXd theta_;  // n
  Eigen::VectorXd d_, q_;  // n work
  Eigen::RowVectorXd dp_;  // 1 x n work
};

/// RC, RRC and FRRC: recursive LSTD with gradient correction (paper eq. 14-20) solving
/// G_k rho = b_k for rho = [theta; w] (2n), with per-sample rank-2 term
///   u1 v1^T + u2 v2^T,  u1 = [phi; phi], v1 = [phi - g phi'; 0], u2 = [g phi'; phi], v2 = [0; phi],
/// b += [r phi; r phi] = r u1, and the regularisation of the variant after the rank-2 step:
///   RC   none:                            G_k = xi I + sum samples
///   RRC  xi e_j e_j^T for every j:        G_k = xi (k + 1) I + sum samples            (O(n^3))
///   FRRC w e_p e_p^T for one cyclic p:    G_k = xi I + sum samples + w sum_i e_{p_i} e_{p_i}^T
///        with w = xi (literal) or 2n xi (OPEN frrc weight)                              (O(n^2))
///
/// The Sherman-Morrison steps are those of eq. 17-18 (and 19-20), in the same order with the same
/// denominators, evaluated without re-reading P between them: with P u1, P u2, v1^T P and v2^T P
/// computed once,
///   den1 = 1 + v1^T P u1,             a1 = P u1 / den1,          b1 = v1^T P
///   D u2 = P u2 - a1 (b1 u2),         v2^T D = v2^T P - (v2^T P u1 / den1) b1
///   den2 = 1 + (v2^T D) u2,           a2 = D u2 / den2,          b2 = v2^T D
///   FRRC: D2 = D - a2 b2^T; den3 = 1 + w D2[p,p]; a3 = w D2[:,p] / den3; b3 = D2[p,:]
/// and P <- P - a1 b1^T - a2 b2^T (- a3 b3^T) in a single pass; then rho = P b.
class GradientCorrectionCritic final : public Critic {
 public:
  enum class Regularization { kNone, kEveryCoordinate, kCyclicCoordinate };
  GradientCorrectionCritic(int n, Regularization regularization, const CriticParams& params);
  const char* name() const override;
  void reset() override;
  bool update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
              const Eigen::Ref<const Eigen::VectorXd>& phi_next) override;
  Eigen::Ref<const Eigen::VectorXd> theta() const override { return rho_.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> weights() const override { return rho_; }
  /// P = G^{-1} (2n x 2n).
  const Eigen::MatrixXd& inverse() const { return p_; }
  /// b (2n).
  const Eigen::VectorXd& b() const { return b_; }
  /// Weight added per regularisation step (xi, or 2n xi for FRRC's 2n variant).
  double regularization_weight() const { return reg_weight_; }
  /// 0-based coordinate the next FRRC regularisation step will use.
  int next_coordinate() const { return next_p_; }

 private:
  bool check(double den, const char* step, int index = -1);
  CriticParams params_;
  Regularization regularization_;
  double reg_weight_;
  int next_p_ = 0;
  Eigen::MatrixXd p_;                  // P, 2n x 2n
  Eigen::VectorXd rho_, b_;            // 2n
  Eigen::VectorXd u1_, u2_;            // 2n work
  Eigen::VectorXd a1_, a2_, a3_;       // 2n work: column factors of the rank-1 terms
  Eigen::RowVectorXd b1_, b2_, b3_;    // 1 x 2n work: row factors
  Eigen::VectorXd d_;                  // n work
};

/// TD(0) [Sutton 1988], discounted: delta = r + g v^T phi' - v^T phi, v += alpha_t delta phi,
/// alpha_t = alpha0 alpha_c / (alpha_c + t^(2/3)), t = updates since reset (0 for the first).
class Td0Critic final : public Critic {
 public:
  Td0Critic(int n, const CriticParams& params);
  const char* name() const override { return "td0"; }
  void reset() override;
  bool update(const Eigen::Ref<const Eigen::VectorXd>& phi, double reward, double discount,
              const Eigen::Ref<const Eigen::VectorXd>& phi_next) override;
  Eigen::Ref<const Eigen::VectorXd> theta() const override { return v_; }
  Eigen::Ref<const Eigen::VectorXd> weights() const override { return v_; }
  /// The step size the next update will use.
  double next_step_size() const;

 private:
  CriticParams params_;
  Eigen::VectorXd v_;
};

/// Parses a critic name ("rlstd", "rc", "rrc", "frrc", "td0"); throws InputError listing them.
CriticKind parse_critic_kind(const std::string& name);
/// The name of a critic kind.
const char* critic_kind_name(CriticKind kind);
/// Builds a critic of `kind` over n features.
std::unique_ptr<Critic> make_critic(CriticKind kind, int n, const CriticParams& params);

}  // namespace cipg
