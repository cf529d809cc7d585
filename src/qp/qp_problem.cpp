/// @file qp_problem.cpp
/// QpProblem helpers, status names and the backend factory.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <string>

#include "asvp/qp.hpp"
#include "qp/active_set.hpp"

namespace asvp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// True when every entry of the matrix or vector is finite (0 * inf and 0 * NaN are NaN, and
/// a NaN makes the sum NaN; Eigen vectorises the sum).
template <typename Derived>
bool all_finite(const Eigen::PlainObjectBase<Derived>& m) {
  return m.size() == 0 || (m.array() * 0.0).sum() == 0.0;
}

/// A matrix with `rows` rows is usable with n columns; 0 x 0 stands for "no rows".
bool rows_fit(const Eigen::MatrixXd& m, Eigen::Index n) {
  return m.cols() == n || (m.rows() == 0 && m.cols() == 0);
}

}  // namespace

double QpProblem::max_violation(const Eigen::VectorXd& x) const {
  const Eigen::Index n = gradient.size();
  if (x.size() != n || !rows_fit(eq_matrix, n) || !rows_fit(in_matrix, n) ||
      eq_rhs.size() != eq_matrix.rows() || in_lower.size() != in_matrix.rows() ||
      in_upper.size() != in_matrix.rows()) {
    return kInf;
  }
  double worst = 0.0;
  if (eq_matrix.rows() > 0) {
    const Eigen::VectorXd ax = eq_matrix * x;
    for (Eigen::Index i = 0; i < ax.size(); ++i) {
      const double r = std::abs(ax(i) - eq_rhs(i));
      if (std::isnan(r)) {
        return kInf;
      }
      worst = std::max(worst, r);
    }
  }
  if (in_matrix.rows() > 0) {
    const Eigen::VectorXd ax = in_matrix * x;
    for (Eigen::Index i = 0; i < ax.size(); ++i) {
      if (std::isnan(ax(i))) {
        return kInf;
      }
      // > 0 when under the lower bound / over the upper bound; an infinite bound gives -inf.
      worst = std::max(worst, std::max(in_lower(i) - ax(i), ax(i) - in_upper(i)));
    }
  }
  return worst;
}

double QpProblem::objective(const Eigen::VectorXd& x) const {
  const Eigen::Index n = gradient.size();
  if (x.size() != n || hessian.rows() != n || hessian.cols() != n) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return 0.5 * x.dot(hessian * x) + gradient.dot(x);
}

std::string QpProblem::check() const {
  const Eigen::Index n = gradient.size();
  if (n <= 0) {
    return "the problem has no variables";
  }
  if (hessian.rows() != n || hessian.cols() != n) {
    return "the Hessian is " + std::to_string(hessian.rows()) + " x " +
           std::to_string(hessian.cols()) + ", expected " + std::to_string(n) + " x " +
           std::to_string(n);
  }
  if (!rows_fit(eq_matrix, n)) {
    return "the equality matrix has " + std::to_string(eq_matrix.cols()) + " columns, expected " +
           std::to_string(n);
  }
  if (eq_rhs.size() != eq_matrix.rows()) {
    return "the equality right-hand side has " + std::to_string(eq_rhs.size()) +
           " entries, expected " + std::to_string(eq_matrix.rows());
  }
  if (!rows_fit(in_matrix, n)) {
    return "the inequality matrix has " + std::to_string(in_matrix.cols()) +
           " columns, expected " + std::to_string(n);
  }
  if (in_lower.size() != in_matrix.rows() || in_upper.size() != in_matrix.rows()) {
    return "the inequality bounds have " + std::to_string(in_lower.size()) + " and " +
           std::to_string(in_upper.size()) + " entries, expected " +
           std::to_string(in_matrix.rows());
  }
  if (!all_finite(hessian)) {
    return "the Hessian has a non-finite entry";
  }
  if (!all_finite(gradient)) {
    return "the gradient has a non-finite entry";
  }
  if (!all_finite(eq_matrix)) {
    return "the equality matrix has a non-finite entry";
  }
  if (!all_finite(eq_rhs)) {
    return "the equality right-hand side has a non-finite entry";
  }
  if (!all_finite(in_matrix)) {
    return "the inequality matrix has a non-finite entry";
  }
  for (Eigen::Index i = 0; i < in_matrix.rows(); ++i) {
    const double lo = in_lower(i);
    const double up = in_upper(i);
    if (std::isnan(lo) || std::isnan(up)) {
      return "inequality row " + std::to_string(i) + " has a NaN bound";
    }
    if (lo == kInf || up == -kInf) {
      return "inequality row " + std::to_string(i) + " has a lower bound of +infinity or an " +
             "upper bound of -infinity";
    }
    if (lo > up) {
      return "inequality row " + std::to_string(i) + " has lower " + std::to_string(lo) +
             " > upper " + std::to_string(up);
    }
  }
  // Symmetry (both backends use the symmetric part; a grossly asymmetric H is a caller bug).
  const double scale = std::max(1.0, hessian.lpNorm<Eigen::Infinity>());
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      if (std::abs(hessian(i, j) - hessian(j, i)) > 1e-9 * scale) {
        return "the Hessian is not symmetric";
      }
    }
  }
  return {};
}

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max-iterations";
    case QpStatus::kNumericalError:
      return "numerical-error";
    case QpStatus::kInvalidProblem:
      return "invalid-problem";
  }
  return "unknown";
}

std::unique_ptr<QpSolver> make_qp_solver(QpBackend backend) {
  try {
    switch (backend) {
      case QpBackend::kClp:
        return detail::make_clp_solver();
      case QpBackend::kActiveSet:
        return detail::make_active_set_solver();
    }
    // An out-of-range enum value: the default backend.
    return detail::make_active_set_solver();
  } catch (...) {
    return nullptr;  // only on allocation failure
  }
}

}  // namespace asvp
