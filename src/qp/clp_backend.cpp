/// @file clp_backend.cpp
/// QP backend on COIN-OR CLP: the quadratic primal simplex (ClpSimplexNonlinear, reached
/// through ClpSimplex::primal() when the objective is quadratic), scaling off, log level 0.

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "ClpSimplex.hpp"
#include "CoinFinite.hpp"
#include "qp/active_set.hpp"

namespace asvp::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// CLP's infinity for a bound.
double clp_bound(double v) {
  if (v == kInf) {
    return COIN_DBL_MAX;
  }
  if (v == -kInf) {
    return -COIN_DBL_MAX;
  }
  return v;
}

class ClpSolver final : public QpSolver {
public:
  [[nodiscard]] QpSolution solve(const QpProblem& problem) override;
  [[nodiscard]] const char* name() const override { return "clp"; }

private:
  QpStatus run(const QpProblem& problem, QpSolution& out);

  // Workspaces (column-wise constraint matrix and lower triangle of H).
  std::vector<CoinBigIndex> a_start_;
  std::vector<int> a_index_;
  std::vector<double> a_value_;
  std::vector<CoinBigIndex> h_start_;
  std::vector<int> h_index_;
  std::vector<double> h_value_;
  std::vector<double> col_lower_;
  std::vector<double> col_upper_;
  std::vector<double> row_lower_;
  std::vector<double> row_upper_;
};

QpSolution ClpSolver::solve(const QpProblem& problem) {
  QpSolution out;
  try {
    if (!problem.check().empty()) {
      out.status = QpStatus::kInvalidProblem;
      return out;
    }
    out.status = run(problem, out);
    if (out.status != QpStatus::kSolved) {
      out.x.resize(0);
      out.objective = 0.0;
    }
  } catch (...) {
    out = QpSolution{};
    out.status = QpStatus::kNumericalError;
  }
  return out;
}

QpStatus ClpSolver::run(const QpProblem& p, QpSolution& out) {
  const int n = p.variables();
  const Eigen::Index m_eq = p.eq_matrix.rows();
  const Eigen::Index m_in = p.in_matrix.rows();
  const int m = static_cast<int>(m_eq + m_in);

  // Constraint matrix by columns: the equality rows first, then the inequality rows.
  a_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  a_index_.clear();
  a_value_.clear();
  for (int j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m_eq; ++i) {
      const double v = p.eq_matrix(i, j);
      if (v != 0.0) {
        a_index_.push_back(static_cast<int>(i));
        a_value_.push_back(v);
      }
    }
    for (Eigen::Index i = 0; i < m_in; ++i) {
      const double v = p.in_matrix(i, j);
      if (v != 0.0) {
        a_index_.push_back(static_cast<int>(m_eq + i));
        a_value_.push_back(v);
      }
    }
    a_start_[static_cast<std::size_t>(j) + 1] = static_cast<CoinBigIndex>(a_index_.size());
  }
  row_lower_.resize(static_cast<std::size_t>(m));
  row_upper_.resize(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m_eq; ++i) {
    row_lower_[static_cast<std::size_t>(i)] = p.eq_rhs(i);
    row_upper_[static_cast<std::size_t>(i)] = p.eq_rhs(i);
  }
  for (Eigen::Index i = 0; i < m_in; ++i) {
    row_lower_[static_cast<std::size_t>(m_eq + i)] = clp_bound(p.in_lower(i));
    row_upper_[static_cast<std::size_t>(m_eq + i)] = clp_bound(p.in_upper(i));
  }
  col_lower_.assign(static_cast<std::size_t>(n), -COIN_DBL_MAX);
  col_upper_.assign(static_cast<std::size_t>(n), COIN_DBL_MAX);

  // CLP's quadratic objective 0.5 x'Qx takes one triangle: an off-diagonal entry counts for
  // both (i, j) and (j, i). Lower triangle of the symmetric part of H, column by column.
  h_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  h_index_.clear();
  h_value_.clear();
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      const double v = 0.5 * (p.hessian(i, j) + p.hessian(j, i));
      if (v != 0.0) {
        h_index_.push_back(i);
        h_value_.push_back(v);
      }
    }
    h_start_[static_cast<std::size_t>(j) + 1] = static_cast<CoinBigIndex>(h_index_.size());
  }

  // A fresh model per solve: no state carries over between calls (determinism).
  ClpSimplex model;
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.loadProblem(n, m, a_start_.data(), a_index_.data(), a_value_.data(), col_lower_.data(),
                    col_upper_.data(), p.gradient.data(), row_lower_.data(), row_upper_.data());
  model.loadQuadraticObjective(n, h_start_.data(), h_index_.data(), h_value_.data());
  model.scaling(0);
  model.setMaximumIterations(100000);
  model.primal();

  out.iterations = model.numberIterations();
  const int status = model.status();
  switch (status) {
    case 0:
      break;
    case 1:
      return QpStatus::kInfeasible;
    case 3:
      return QpStatus::kMaxIterations;
    default:  // 2 (dual infeasible: impossible for a positive definite H), 4, 5, -1
      return QpStatus::kNumericalError;
  }
  const double* sol = model.getColSolution();
  if (sol == nullptr) {
    return QpStatus::kNumericalError;
  }
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(sol, n);
  if (!x.allFinite() || !(p.max_violation(x) <= feasibility_tolerance)) {
    return QpStatus::kNumericalError;
  }
  out.x = std::move(x);
  out.objective = p.objective(out.x);
  return QpStatus::kSolved;
}

}  // namespace

std::unique_ptr<QpSolver> make_clp_solver() { return std::make_unique<ClpSolver>(); }

}  // namespace asvp::detail
