#pragma once
/// @file qp.hpp
/// A dense convex QP and the solver interface with its backends.
///
///   minimise 0.5 x' H x + g' x   subject to   A_eq x = b_eq,   lower <= A_in x <= upper.
///
/// Rows of A_in may be one-sided (an infinite lower or upper value).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "asvp/params.hpp"

namespace asvp {

/// The problem data. H must be symmetric positive definite on the null space of A_eq (the
/// planner's Hessians are positive definite thanks to the regulariser).
struct QpProblem {
  Eigen::MatrixXd hessian;   ///< H, n x n.
  Eigen::VectorXd gradient;  ///< g, n.
  Eigen::MatrixXd eq_matrix; ///< A_eq, m_eq x n.
  Eigen::VectorXd eq_rhs;    ///< b_eq, m_eq.
  Eigen::MatrixXd in_matrix; ///< A_in, m_in x n.
  Eigen::VectorXd in_lower;  ///< m_in; -infinity for none.
  Eigen::VectorXd in_upper;  ///< m_in; +infinity for none.

  [[nodiscard]] int variables() const { return static_cast<int>(gradient.size()); }
  /// Largest violation of any equality or inequality at x (0 when feasible).
  [[nodiscard]] double max_violation(const Eigen::VectorXd& x) const;
  /// 0.5 x' H x + g' x.
  [[nodiscard]] double objective(const Eigen::VectorXd& x) const;
  /// Empty string when the dimensions agree and every entry is a number (bounds may be
  /// infinite, lower <= upper); otherwise what is wrong.
  [[nodiscard]] std::string check() const;
};

/// Outcome of a solve. Anything but kSolved carries no usable x.
enum class QpStatus : int {
  kSolved = 0,          ///< Optimal within tolerance; x satisfies every constraint.
  kInfeasible = 1,      ///< The constraints admit no point.
  kMaxIterations = 2,   ///< Iteration limit reached.
  kNumericalError = 3,  ///< Singular or ill-conditioned system; or the answer failed the check.
  kInvalidProblem = 4,  ///< Dimensions or values unusable (see QpProblem::check()).
};

/// "solved", "infeasible", ...
[[nodiscard]] const char* to_string(QpStatus status);

/// A solve's result.
struct QpSolution {
  QpStatus status = QpStatus::kNumericalError; ///< See QpStatus.
  Eigen::VectorXd x;       ///< The minimiser when kSolved.
  double objective = 0.0;  ///< 0.5 x' H x + g' x when kSolved.
  int iterations = 0;      ///< Backend-specific iteration count.
};

/// A QP solver. Implementations are deterministic and hold no global state; one instance may
/// keep workspaces between calls and is not thread-safe.
class QpSolver {
public:
  virtual ~QpSolver() = default;
  /// Solves the problem. Never throws; a solution reported kSolved has been checked against
  /// the constraints with `feasibility_tolerance`.
  [[nodiscard]] virtual QpSolution solve(const QpProblem& problem) = 0;
  /// The same solve into `out` (same status, x, objective, iterations, bit for bit), reusing
  /// the storage of out.x: no allocation once out.x has had the problem's size. Returns
  /// out.status.
  /// @warning When the status is not kSolved, out.x is no solution: the active-set backend
  /// keeps its storage (whatever its size) filled with NaN, so that a failed solve does not
  /// make the next one allocate; solve() and the default implementation leave it empty.
  virtual QpStatus solve_into(const QpProblem& problem, QpSolution& out) {
    out = solve(problem);
    return out.status;
  }
  /// "active-set" or "clp".
  [[nodiscard]] virtual const char* name() const = 0;

  double feasibility_tolerance = 1e-7; ///< Allowed violation of a solution [units of the rows].
};

/// A new solver of the given backend.
[[nodiscard]] std::unique_ptr<QpSolver> make_qp_solver(QpBackend backend);

}  // namespace asvp
