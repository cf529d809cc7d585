/// @file active_set.cpp
/// Dense Goldfarb-Idnani dual active-set QP solver.
///
/// Notation (Goldfarb & Idnani 1983): minimise 0.5 x'Hx + g'x s.t. a_i'x = b_i (equalities),
/// a_i'x >= b_i (inequalities). H = L L'. Invariants for the q active normals N:
///   J = L^{-T} Q,  J' N = [R; 0],  R upper triangular (q x q),  J J' = H^{-1}.
/// For a violated constraint p with normal a: d = J'a, the primal direction z = J2 d2
/// (J2, d2 = the trailing n - q columns / entries), the dual direction r = R^{-1} d1; the
/// full step t2 = -s_p / (z'a) = -s_p / |d2|^2 makes p active, the partial step t1 =
/// min u_j / r_j (r_j > 0, inequality j active) removes the blocking constraint. z = 0 and
/// no blocking constraint means the dual is unbounded: the problem is infeasible.

#include "qp/active_set.hpp"

#include <Eigen/Jacobi>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace asvp::detail {

namespace {

using Eigen::Index;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Relative size of round-off in a'x - b: a violation below kViolationRel * (|b| + |a|_1 |x|_inf)
/// is not one.
constexpr double kViolationRel = 1e-12;
/// A new normal whose component outside the active span is below this fraction of its length
/// (in the H^{-1} metric) counts as linearly dependent on the active constraints.
constexpr double kDependentRel = 1e-10;
/// A dependent constraint violated by at most this fraction of the feasibility tolerance is
/// treated as satisfied (round-off) rather than as a proof of infeasibility.
constexpr double kIgnoreFraction = 1e-2;
/// A Farkas certificate of infeasibility counts when its gap exceeds this fraction of the size
/// of the terms that cancel in it.
constexpr double kCertificateRel = 1e-9;
/// The final optimality check: reduced gradient and negative multipliers below this fraction
/// of the gradient / multiplier size.
constexpr double kOptimalityRel = 1e-6;

}  // namespace

QpSolution ActiveSetSolver::solve(const QpProblem& problem) {
  QpSolution out;
  (void)solve_into(problem, out);
  if (out.status != QpStatus::kSolved) out.x.resize(0);
  return out;
}

namespace {

/// A matrix with `rows` rows is usable with n columns; 0 x 0 stands for "no rows" (as
/// QpProblem::check()).
bool rows_fit(const Eigen::MatrixXd& m, Index n) {
  return m.cols() == n || (m.rows() == 0 && m.cols() == 0);
}

/// The dimension checks of QpProblem::check().
bool shape_ok(const QpProblem& p) {
  const Index n = p.gradient.size();
  return n > 0 && p.hessian.rows() == n && p.hessian.cols() == n && rows_fit(p.eq_matrix, n) &&
         p.eq_rhs.size() == p.eq_matrix.rows() && rows_fit(p.in_matrix, n) &&
         p.in_lower.size() == p.in_matrix.rows() && p.in_upper.size() == p.in_matrix.rows();
}

/// QpProblem::check()'s conditions on the vectors (g, b_eq, the bounds); its conditions on the
/// matrices hold for a known structure, whose matrices are those of a checked problem.
bool vectors_ok(const QpProblem& p) {
  if (!p.gradient.allFinite() || !p.eq_rhs.allFinite()) {
    return false;
  }
  for (Index i = 0; i < p.in_lower.size(); ++i) {
    const double lo = p.in_lower(i);
    const double up = p.in_upper(i);
    if (std::isnan(lo) || std::isnan(up) || lo == kInf || up == -kInf || lo > up) {
      return false;
    }
  }
  return true;
}

}  // namespace

QpStatus ActiveSetSolver::solve_into(const QpProblem& problem, QpSolution& out) {
  out.iterations = 0;
  try {
    Structure* known = nullptr;
    bool valid = shape_ok(problem);
    if (valid) {
      bound_kinds(problem, kinds_);
      known = reuse_structure ? find_structure(problem) : nullptr;
      valid = known != nullptr ? vectors_ok(problem) : problem.check().empty();
    }
    out.status = valid ? run(problem, known, out) : QpStatus::kInvalidProblem;
    if (out.status != QpStatus::kSolved) {
      // NaN, not resize(0): freeing the storage made the next solve into `out` allocate
      // (the planner's only solver allocations in steady state, 0.05 per cycle).
      out.x.setConstant(std::numeric_limits<double>::quiet_NaN());
      out.objective = 0.0;
    }
  } catch (...) {
    out.x.setConstant(std::numeric_limits<double>::quiet_NaN());
    out.objective = 0.0;
    out.iterations = 0;
    out.status = QpStatus::kNumericalError;
  }
  return out.status;
}

void ActiveSetSolver::bound_kinds(const QpProblem& p, std::vector<unsigned char>& kinds) {
  const Index rows = p.in_matrix.rows();
  kinds.resize(static_cast<std::size_t>(rows));
  for (Index i = 0; i < rows; ++i) {
    const double lo = p.in_lower(i);
    const double up = p.in_upper(i);
    kinds[static_cast<std::size_t>(i)] = static_cast<unsigned char>(
        (lo > -kInf ? 1 : 0) | (up < kInf ? 2 : 0) | (lo == up ? 4 : 0));
  }
}

namespace {

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}

}  // namespace

ActiveSetSolver::Structure* ActiveSetSolver::find_structure(const QpProblem& p) {
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    Structure& s = *structures_[k];
    if (s.bound_kind == kinds_ && same_bits(s.hessian, p.hessian) &&
        same_bits(s.eq_matrix, p.eq_matrix) && same_bits(s.in_matrix, p.in_matrix)) {
      // Most recently used first (keeps the planner's working set).
      std::rotate(structures_.begin(), structures_.begin() + static_cast<std::ptrdiff_t>(k),
                  structures_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      ++structure_reuses_;
      return structures_.front().get();
    }
  }
  return nullptr;
}

void ActiveSetSolver::fill_rhs(const QpProblem& p) {
  const Index m = m_e_ + m_i_;
  for (Index c = 0; c < m; ++c) {
    const RhsSource& src = con_src_[static_cast<std::size_t>(c)];
    const double b = src.side == 0 ? p.eq_rhs(src.row)
                                   : (src.side == 1 ? p.in_lower(src.row) : p.in_upper(src.row));
    con_rhs_(c) = con_sign_[static_cast<std::size_t>(c)] * b;
  }
}

void ActiveSetSolver::load_constraints(const QpProblem& p) {
  const Index n = n_;
  const Index m_eq_rows = p.eq_matrix.rows();
  const Index m_in_rows = p.in_matrix.rows();
  const Index rows = m_eq_rows + m_in_rows;

  // Sparse copy of the rows (equality rows first): one column-major pass into a column-wise
  // list, then regrouped by row.
  row_start_.assign(static_cast<std::size_t>(rows) + 1, 0);
  csc_row_.resize(static_cast<std::size_t>(rows * n));
  csc_value_.resize(static_cast<std::size_t>(rows * n));
  csc_start_.resize(static_cast<std::size_t>(n) + 1);
  std::size_t fill = 0;
  int* out_row = csc_row_.data();
  double* out_value = csc_value_.data();
  for (Index j = 0; j < n; ++j) {
    csc_start_[static_cast<std::size_t>(j)] = static_cast<int>(fill);
    // Written unconditionally, kept when non-zero (no unpredictable branch).
    const double* col_eq = p.eq_matrix.data() + j * m_eq_rows;
    for (Index i = 0; i < m_eq_rows; ++i) {
      out_row[fill] = static_cast<int>(i);
      out_value[fill] = col_eq[i];
      fill += col_eq[i] != 0.0 ? 1U : 0U;
    }
    const double* col_in = p.in_matrix.data() + j * m_in_rows;
    Index i = 0;
    for (; i + 4 <= m_in_rows; i += 4) {
      // Runs of zeros (most of a planner column) are skipped four at a time.
      if (col_in[i] == 0.0 && col_in[i + 1] == 0.0 && col_in[i + 2] == 0.0 &&
          col_in[i + 3] == 0.0) {
        continue;
      }
      for (Index t = i; t < i + 4; ++t) {
        out_row[fill] = static_cast<int>(m_eq_rows + t);
        out_value[fill] = col_in[t];
        fill += col_in[t] != 0.0 ? 1U : 0U;
      }
    }
    for (; i < m_in_rows; ++i) {
      out_row[fill] = static_cast<int>(m_eq_rows + i);
      out_value[fill] = col_in[i];
      fill += col_in[i] != 0.0 ? 1U : 0U;
    }
  }
  csc_start_[static_cast<std::size_t>(n)] = static_cast<int>(fill);
  for (std::size_t k = 0; k < fill; ++k) {
    ++row_start_[static_cast<std::size_t>(csc_row_[k]) + 1];
  }
  for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r) {
    row_start_[r + 1] += row_start_[r];
  }
  const std::size_t nnz = fill;
  row_index_.resize(nnz);
  row_value_.resize(nnz);
  row_fill_.assign(row_start_.begin(), row_start_.end() - 1);
  for (Index j = 0; j < n; ++j) {
    const auto end = static_cast<std::size_t>(csc_start_[static_cast<std::size_t>(j) + 1]);
    for (auto k = static_cast<std::size_t>(csc_start_[static_cast<std::size_t>(j)]); k < end;
         ++k) {
      const auto at = static_cast<std::size_t>(row_fill_[static_cast<std::size_t>(csc_row_[k])]++);
      row_index_[at] = static_cast<int>(j);
      row_value_[at] = csc_value_[k];
    }
  }

  // Constraints.
  Index m_e = m_eq_rows;
  Index m_i = 0;
  for (Index i = 0; i < m_in_rows; ++i) {
    const double lo = p.in_lower(i);
    const double up = p.in_upper(i);
    if (lo == up) {
      ++m_e;
    } else {
      m_i += (lo > -kInf ? 1 : 0) + (up < kInf ? 1 : 0);
    }
  }
  m_e_ = m_e;
  m_i_ = m_i;
  const Index m = m_e + m_i;
  con_row_.resize(static_cast<std::size_t>(m));
  con_sign_.resize(static_cast<std::size_t>(m));
  con_rhs_.resize(m);
  con_norm1_.resize(m);
  con_inv_norm2_.resize(m);
  scan_.clear();
  Index c = 0;
  con_src_.resize(static_cast<std::size_t>(m));
  auto append = [&](Index row, double sign, double b, int side, Index source_row) {
    const auto cs = static_cast<std::size_t>(c);
    con_row_[cs] = static_cast<int>(row);
    con_sign_[cs] = sign;
    con_src_[cs] = RhsSource{side, static_cast<int>(source_row)};
    con_rhs_(c) = sign * b;
    double n1 = 0.0;
    double n2 = 0.0;
    const auto end = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(row) + 1]);
    for (auto k = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(row)]); k < end;
         ++k) {
      n1 += std::abs(row_value_[k]);
      n2 += row_value_[k] * row_value_[k];
    }
    con_norm1_(c) = n1;
    con_inv_norm2_(c) = n2 > 0.0 ? 1.0 / std::sqrt(n2) : 0.0;
    return static_cast<int>(c++);
  };
  // Equalities (the rows with lower == upper among them), then the inequalities.
  for (Index i = 0; i < m_eq_rows; ++i) {
    append(i, 1.0, p.eq_rhs(i), 0, i);
  }
  for (Index i = 0; i < m_in_rows; ++i) {
    if (p.in_lower(i) == p.in_upper(i)) {
      append(m_eq_rows + i, 1.0, p.in_lower(i), 1, i);
    }
  }
  for (Index i = 0; i < m_in_rows; ++i) {
    const double lo = p.in_lower(i);
    const double up = p.in_upper(i);
    if (lo == up || (lo == -kInf && up == kInf)) {
      continue;
    }
    const int c_lo = lo > -kInf ? append(m_eq_rows + i, 1.0, lo, 1, i) : -1;
    const int c_up = up < kInf ? append(m_eq_rows + i, -1.0, up, 2, i) : -1;
    const auto row = static_cast<std::size_t>(m_eq_rows + i);
    ScanRow entry;
    entry.row = static_cast<int>(row);
    entry.c_lo = c_lo;
    entry.c_up = c_up;
    entry.begin = row_start_[row];
    entry.end = row_start_[row + 1];
    entry.first_col = entry.begin < entry.end ? row_index_[static_cast<std::size_t>(entry.begin)]
                                              : static_cast<int>(n);
    entry.last_col =
        entry.begin < entry.end ? row_index_[static_cast<std::size_t>(entry.end) - 1] : -1;
    scan_.push_back(entry);
  }
  in_state_.assign(static_cast<std::size_t>(m_i), kInactive);
}

double ActiveSetSolver::dot_row(Index r, const Eigen::VectorXd& v) const {
  const auto begin = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(r)]);
  const auto end = static_cast<std::size_t>(row_start_[static_cast<std::size_t>(r) + 1]);
  const double* val = row_value_.data();
  const int* idx = row_index_.data();
  const double* x = v.data();
  double sum = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    sum += val[k] * x[idx[k]];
  }
  return sum;
}

double ActiveSetSolver::dot_normal(Index c, const Eigen::VectorXd& v) const {
  const auto cs = static_cast<std::size_t>(c);
  return con_sign_[cs] * dot_row(con_row_[cs], v);
}

void ActiveSetSolver::compute_d(Index c) {
  const auto cs = static_cast<std::size_t>(c);
  const auto r = static_cast<std::size_t>(con_row_[cs]);
  const double sign = con_sign_[cs];
  const auto begin = static_cast<std::size_t>(row_start_[r]);
  const auto end = static_cast<std::size_t>(row_start_[r + 1]);
  const Index n = n_;
  if (begin == end) {
    d_.setZero();
    return;
  }
  // Column by column; a column whose non-zero rows miss the row's span contributes 0.
  const Index span_lo = row_index_[begin];
  const Index span_hi = row_index_[end - 1] + 1;
  for (Index k = 0; k < n; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (col_hi_[ks] <= span_lo || col_lo_[ks] >= span_hi) {
      d_(k) = 0.0;
      continue;
    }
    const double* col = j_.col(k).data();
    double sum = 0.0;
    for (std::size_t t = begin; t < end; ++t) {
      sum += row_value_[t] * col[row_index_[t]];
    }
    d_(k) = sign * sum;
  }
}

bool ActiveSetSolver::factorize(const Eigen::MatrixXd& hessian) {
  const Index n = n_;
  // The symmetric part 0.5 (H + H') is used throughout; its envelope: first_[i] = the first
  // column j <= i with a non-zero (i, j) or (j, i) entry.
  first_.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    Index f = i;
    for (Index j = 0; j < i; ++j) {
      if (hessian(j, i) != 0.0 || hessian(i, j) != 0.0) {
        f = j;
        break;
      }
    }
    first_[static_cast<std::size_t>(i)] = f;
  }
  // Row-oriented Cholesky: L(i,j) = (H(i,j) - sum_k L(i,k) L(j,k)) / L(j,j); the envelope of
  // L is that of H.
  l_.resize(n, n);
  double max_pivot = 0.0;
  double min_pivot = kInf;
  for (Index i = 0; i < n; ++i) {
    const Index fi = first_[static_cast<std::size_t>(i)];
    for (Index j = fi; j <= i; ++j) {
      const Index f = std::max(fi, first_[static_cast<std::size_t>(j)]);
      double sum = 0.5 * (hessian(j, i) + hessian(i, j));
      if (j > f) {
        sum -= l_.row(i).segment(f, j - f).dot(l_.row(j).segment(f, j - f));
      }
      if (j < i) {
        l_(i, j) = sum / l_(j, j);
      } else {
        if (!(sum > 0.0) || !std::isfinite(sum)) {
          return false;  // not positive definite
        }
        const double pivot = std::sqrt(sum);
        l_(i, i) = pivot;
        max_pivot = std::max(max_pivot, pivot);
        min_pivot = std::min(min_pivot, pivot);
      }
    }
  }
  // A pivot that is tiny against the largest makes J meaningless.
  if (!(min_pivot > 1e-10 * max_pivot)) {
    return false;
  }
  // J = L^{-T}: column i of J is row i of L^{-1}:
  //   J(:, i) = (e_i - sum_{k=first_i}^{i-1} L(i,k) J(:, k)) / L(i,i),  J(:, k) zero below k.
  j_.setZero(n, n);
  col_lo_.resize(static_cast<std::size_t>(n));
  col_hi_.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    auto col = j_.col(i);
    Index lo = i;
    for (Index k = first_[static_cast<std::size_t>(i)]; k < i; ++k) {
      const double lik = l_(i, k);
      if (lik != 0.0) {
        const Index klo = col_lo_[static_cast<std::size_t>(k)];
        col.segment(klo, k + 1 - klo).noalias() -= lik * j_.col(k).segment(klo, k + 1 - klo);
        lo = std::min(lo, klo);
      }
    }
    col(i) = 1.0;
    col.segment(lo, i + 1 - lo) /= l_(i, i);
    col_lo_[static_cast<std::size_t>(i)] = lo;
    col_hi_[static_cast<std::size_t>(i)] = i + 1;
  }
  return true;
}

void ActiveSetSolver::refine() {
  const Index q = q_;
  if (q == 0) {
    return;
  }
  // Residuals of the active constraints, then x += J1 R^{-T} res (N'J1 = R', so the active
  // constraints hold afterwards; the correction is the smallest in the H metric).
  for (Index j = 0; j < q; ++j) {
    const Index c = active_[static_cast<std::size_t>(j)];
    z_(j) = con_rhs_(c) - dot_normal(c, x_);
  }
  r_.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(z_.head(q));
  x_.noalias() += j_.leftCols(q) * z_.head(q);
  dirty_lo_ = 0;
  dirty_hi_ = n_;
}

bool ActiveSetSolver::optimality_holds(const QpProblem& p) {
  const Index n = n_;
  const Index q = q_;
  // y = J'(Hx + g): its trailing part is the reduced gradient (zero at a stationary point),
  // R^{-1} times its leading part the multipliers (>= 0 on the inequalities).
  work_.noalias() = p.hessian * x_;
  work_.noalias() += p.hessian.transpose() * x_;
  work_ *= 0.5;
  z_.noalias() = j_.transpose() * work_;  // J'Hx
  d_.noalias() = j_.transpose() * p.gradient;
  const double scale = std::max({z_.lpNorm<Eigen::Infinity>(), d_.lpNorm<Eigen::Infinity>(), 1e-300});
  d_ += z_;
  if (n > q && !(d_.tail(n - q).lpNorm<Eigen::Infinity>() <= kOptimalityRel * scale)) {
    return false;
  }
  if (q == 0) {
    return true;
  }
  r_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(d_.head(q));
  double u_scale = 0.0;
  for (Index j = 0; j < q; ++j) {
    u_scale = std::max(u_scale, std::abs(d_(j)));
  }
  for (Index j = q_eq_; j < q; ++j) {
    if (!(d_(j) >= -kOptimalityRel * u_scale)) {
      return false;
    }
  }
  return true;
}

void ActiveSetSolver::primal_direction() {
  const Index n = n_;
  z_.setZero();
  Index lo = n;
  Index hi = 0;
  for (Index k = q_; k < n; ++k) {
    const double dk = d_(k);
    if (dk != 0.0) {
      const Index klo = col_lo_[static_cast<std::size_t>(k)];
      const Index khi = col_hi_[static_cast<std::size_t>(k)];
      if (khi > klo) {
        z_.segment(klo, khi - klo).noalias() += dk * j_.col(k).segment(klo, khi - klo);
        lo = std::min(lo, klo);
        hi = std::max(hi, khi);
      }
    }
  }
  z_lo_ = lo;
  z_hi_ = std::max(lo, hi);
}

void ActiveSetSolver::add_active(Index id, double multiplier) {
  const Index q = q_;
  const Index n = n_;
  if (n - q > 1) {
    // Bring the largest entry of d(q..) to position q by swapping columns of J (an orthogonal
    // change of the trailing basis): the reflector then mixes only the columns with d != 0,
    // which keeps J sparse for the planner's block-structured problems.
    Index k_max = q;
    double d_max = std::abs(d_(q));
    for (Index k = q + 1; k < n; ++k) {
      if (std::abs(d_(k)) > d_max) {
        d_max = std::abs(d_(k));
        k_max = k;
      }
    }
    if (k_max != q) {
      j_.col(q).swap(j_.col(k_max));
      std::swap(d_(q), d_(k_max));
      std::swap(col_lo_[static_cast<std::size_t>(q)], col_lo_[static_cast<std::size_t>(k_max)]);
      std::swap(col_hi_[static_cast<std::size_t>(q)], col_hi_[static_cast<std::size_t>(k_max)]);
    }
    // Reflector P = I - tau v v', v = (1, d(q+1..n-1) / (d(q) - beta)), with P d(q..) =
    // (beta, 0, ..., 0); then J(:, q..) <- J(:, q..) P keeps J'N = [R; 0].
    const double alpha = d_(q);
    const double sigma = d_.tail(n - q - 1).squaredNorm();
    if (sigma > 0.0) {
      const double norm = std::sqrt(alpha * alpha + sigma);
      const double beta = alpha > 0.0 ? -norm : norm;
      const double tau = (beta - alpha) / beta;
      const double scale = 1.0 / (alpha - beta);
      // Rows touched: the union of the non-zero row ranges of the columns involved.
      Index lo = col_lo_[static_cast<std::size_t>(q)];
      Index hi = col_hi_[static_cast<std::size_t>(q)];
      for (Index k = q + 1; k < n; ++k) {
        if (d_(k) != 0.0) {
          lo = std::min(lo, col_lo_[static_cast<std::size_t>(k)]);
          hi = std::max(hi, col_hi_[static_cast<std::size_t>(k)]);
        }
      }
      if (hi > lo) {
        const Index len = hi - lo;
        // w = J(:, q..) v
        auto w = work_.segment(lo, len);
        w = j_.col(q).segment(lo, len);
        for (Index k = q + 1; k < n; ++k) {
          const double vk = d_(k) * scale;
          if (vk != 0.0) {
            w.noalias() += vk * j_.col(k).segment(lo, len);
          }
        }
        w *= tau;
        j_.col(q).segment(lo, len) -= w;
        col_lo_[static_cast<std::size_t>(q)] = lo;
        col_hi_[static_cast<std::size_t>(q)] = hi;
        for (Index k = q + 1; k < n; ++k) {
          const double vk = d_(k) * scale;
          if (vk != 0.0) {
            j_.col(k).segment(lo, len).noalias() -= vk * w;
            col_lo_[static_cast<std::size_t>(k)] = lo;
            col_hi_[static_cast<std::size_t>(k)] = hi;
          }
        }
      }
      d_(q) = beta;
      d_.tail(n - q - 1).setZero();
    }
  }
  r_.col(q).head(q + 1) = d_.head(q + 1);
  u_(q) = multiplier;
  active_[static_cast<std::size_t>(q)] = id;
  q_ = q + 1;
}

void ActiveSetSolver::drop_active(Index k) {
  const Index q = q_;
  const Index id = active_[static_cast<std::size_t>(k)];
  if (id >= m_e_) {
    in_state_[static_cast<std::size_t>(id - m_e_)] = kInactive;
  }
  for (Index j = k; j + 1 < q; ++j) {
    r_.col(j).head(j + 2) = r_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j + 1)];
  }
  // R is now upper Hessenberg from column k on; restore the triangle with Givens rotations
  // of rows (j, j+1), applied to the columns j, j+1 of J as well (J'N = R stays true).
  for (Index j = k; j + 1 < q; ++j) {
    Eigen::JacobiRotation<double> rot;
    double diag = 0.0;
    rot.makeGivens(r_(j, j), r_(j + 1, j), &diag);
    r_(j, j) = diag;
    r_(j + 1, j) = 0.0;
    const Index rest = q - 2 - j;  // columns j+1 .. q-2
    if (rest > 0) {
      auto rows = r_.block(j, j + 1, 2, rest);
      rows.applyOnTheLeft(0, 1, rot.adjoint());
    }
    const auto a = static_cast<std::size_t>(j);
    const Index lo = std::min(col_lo_[a], col_lo_[a + 1]);
    const Index hi = std::max(col_hi_[a], col_hi_[a + 1]);
    if (hi > lo) {
      auto rows_of_j = j_.middleRows(lo, hi - lo);
      rows_of_j.applyOnTheRight(j, j + 1, rot);
      col_lo_[a] = col_lo_[a + 1] = lo;
      col_hi_[a] = col_hi_[a + 1] = hi;
    }
  }
  q_ = q - 1;
}

void ActiveSetSolver::swap_workspaces(Structure::Workspaces& w) {
  j_.swap(w.j);
  r_.swap(w.r);
  z_.swap(w.z);
  work_.swap(w.work);
  d_.swap(w.d);
  step_r_.swap(w.step_r);
  u_.swap(w.u);
  x_.swap(w.x);
  con_rhs_.swap(w.con_rhs);
  con_norm1_.swap(w.con_norm1);
  con_inv_norm2_.swap(w.con_inv_norm2);
  row_ax_.swap(w.row_ax);
  hx_.swap(w.hx);
  scan_lo_.swap(w.scan_lo);
  scan_up_.swap(w.scan_up);
}

QpStatus ActiveSetSolver::run(const QpProblem& p, Structure* known, QpSolution& out) {
  const Index n = p.variables();
  n_ = n;
  out.iterations = 0;
  // A known structure brings its own workspaces (already of its sizes: Eigen reallocates on
  // every change of size, and the planner alternates QPs of different sizes); they go back to
  // it on every return. The values in them are all overwritten before they are read.
  struct SwapBack {
    ActiveSetSolver* solver;
    Structure::Workspaces* w;
    ~SwapBack() {
      if (w != nullptr) solver->swap_workspaces(*w);
    }
  } swap_back{this, known != nullptr ? &known->workspaces : nullptr};
  if (known != nullptr) {
    swap_workspaces(known->workspaces);
  }
  z_.resize(n);
  work_.resize(n);

  // ---- structure: known (restore) or new (factorise, load, remember).
  Structure* record = nullptr;  // where the equality phase is recorded
  if (known != nullptr) {
    row_start_ = known->row_start;
    row_index_ = known->row_index;
    row_value_ = known->row_value;
    m_e_ = known->m_e;
    m_i_ = known->m_i;
    con_row_ = known->con_row;
    con_sign_ = known->con_sign;
    con_src_ = known->con_src;
    con_norm1_ = known->con_norm1;
    con_inv_norm2_ = known->con_inv_norm2;
    scan_ = known->scan;
    con_rhs_.resize(m_e_ + m_i_);
    fill_rhs(p);
    in_state_.assign(static_cast<std::size_t>(m_i_), kInactive);
    if (!known->equalities_known) {
      j_ = known->j0;
      col_lo_ = known->col_lo0;
      col_hi_ = known->col_hi0;
      record = known;
    }
  } else {
    if (!factorize(p.hessian)) {
      return QpStatus::kNumericalError;
    }
    load_constraints(p);
    if (reuse_structure) {
      std::unique_ptr<Structure> entry;
      if (structures_.size() >= kStructureCache) {
        entry = std::move(structures_.back());
        structures_.pop_back();
      } else {
        entry = std::make_unique<Structure>();
      }
      Structure& s = *entry;
      s.hessian = p.hessian;
      s.eq_matrix = p.eq_matrix;
      s.in_matrix = p.in_matrix;
      s.bound_kind = kinds_;
      s.row_start = row_start_;
      s.row_index = row_index_;
      s.row_value = row_value_;
      s.m_e = m_e_;
      s.m_i = m_i_;
      s.con_row = con_row_;
      s.con_sign = con_sign_;
      s.con_src = con_src_;
      s.con_norm1 = con_norm1_;
      s.con_inv_norm2 = con_inv_norm2_;
      s.scan = scan_;
      s.j0 = j_;
      s.col_lo0 = col_lo_;
      s.col_hi0 = col_hi_;
      s.equalities_known = false;
      structures_.insert(structures_.begin(), std::move(entry));
      known = structures_.front().get();
      record = known;
      // The workspaces this solve sizes go to the new structure on return (the solver keeps the
      // evicted entry's): otherwise its first reuse would resize workspaces of another
      // structure's sizes, a steady-state allocation (tests/alloc, second pass).
      swap_back.w = &known->workspaces;
    }
  }
  const Index m_e = m_e_;
  const Index m_i = m_i_;
  // Unconstrained minimiser -H^{-1} g = -J J' g (J = L^{-T} of the factorisation).
  const Eigen::MatrixXd& j0 = known != nullptr ? known->j0 : j_;
  z_.noalias() = j0.triangularView<Eigen::Upper>().transpose() * p.gradient;
  x_.noalias() = j0.triangularView<Eigen::Upper>() * z_;
  x_ = -x_;

  r_.resize(n, n);
  d_.resize(n);
  step_r_.resize(n);
  u_.resize(n);
  active_.assign(static_cast<std::size_t>(n), 0);
  q_ = 0;
  q_eq_ = 0;

  const long long auto_limit = 10LL * (static_cast<long long>(n) + m_i) + 100LL;
  const long long limit = max_iterations > 0 ? max_iterations : auto_limit;
  long long iterations = 0;
  auto report_iterations = [&]() {
    out.iterations = static_cast<int>(std::min<long long>(iterations, 1LL << 30));
  };
  auto threshold = [&](Index c, double xinf) {
    return kViolationRel * (std::abs(con_rhs_(c)) + con_norm1_(c) * xinf);
  };

  // ---- equalities: always a full step, never removed.
  if (known != nullptr && known->equalities_known) {
    // Replay: the recorded directions, the right-hand sides of this problem.
    j_ = known->j_eq;
    r_ = known->r_eq;
    col_lo_ = known->col_lo_eq;
    col_hi_ = known->col_hi_eq;
    active_ = known->active_eq;
    Index pos = 0;
    for (Index e = 0; e < m_e; ++e) {
      const EqualityStep& step = known->steps[static_cast<std::size_t>(e)];
      const double s = dot_normal(e, x_) - con_rhs_(e);
      if (!step.step) {
        const double ignore = std::max(threshold(e, x_.lpNorm<Eigen::Infinity>()),
                                       kIgnoreFraction * feasibility_tolerance);
        if (std::abs(s) <= ignore) {
          continue;
        }
        report_iterations();
        return QpStatus::kInfeasible;
      }
      if (++iterations > limit) {
        --iterations;
        report_iterations();
        return QpStatus::kMaxIterations;
      }
      const double t = -s / step.d2sq;
      x_.segment(step.z_lo, step.z_hi - step.z_lo).noalias() +=
          t * known->step_z.col(pos).segment(step.z_lo, step.z_hi - step.z_lo);
      u_(pos) = t;
      ++pos;
    }
    q_ = pos;
    q_eq_ = pos;
  } else {
    if (record != nullptr) {
      record->steps.assign(static_cast<std::size_t>(m_e), EqualityStep{});
      record->step_z.resize(n, std::max<Index>(1, std::min(m_e, n)));
    }
    for (Index e = 0; e < m_e; ++e) {
      const double s = dot_normal(e, x_) - con_rhs_(e);
      const double ignore =
          std::max(threshold(e, x_.lpNorm<Eigen::Infinity>()), kIgnoreFraction * feasibility_tolerance);
      if (q_ >= n) {
        if (std::abs(s) <= ignore) {
          continue;
        }
        report_iterations();
        return QpStatus::kInfeasible;
      }
      compute_d(e);
      const Index tail = n - q_;
      const double d2sq = d_.tail(tail).squaredNorm();
      if (!(d2sq > kDependentRel * kDependentRel * d_.squaredNorm())) {
        // Dependent on the equalities already active (or a zero row): redundant or inconsistent.
        if (std::abs(s) <= ignore) {
          continue;
        }
        report_iterations();
        return QpStatus::kInfeasible;
      }
      if (++iterations > limit) {
        --iterations;
        report_iterations();
        return QpStatus::kMaxIterations;
      }
      primal_direction();
      const double t = -s / d2sq;
      x_.segment(z_lo_, z_hi_ - z_lo_).noalias() += t * z_.segment(z_lo_, z_hi_ - z_lo_);
      if (record != nullptr) {
        record->steps[static_cast<std::size_t>(e)] = EqualityStep{true, d2sq, z_lo_, z_hi_};
        record->step_z.col(q_) = z_;
      }
      add_active(e, t);
      ++q_eq_;
    }
    if (record != nullptr) {
      record->j_eq = j_;
      record->r_eq = r_;
      record->col_lo_eq = col_lo_;
      record->col_hi_eq = col_hi_;
      record->active_eq = active_;
      record->q_eq = q_eq_;
      record->equalities_known = true;
    }
  }

  // ---- inequalities: the dual method.
  row_ax_.setZero(static_cast<Index>(row_start_.size()) - 1);
  dirty_lo_ = 0;
  dirty_hi_ = n;
  const auto scan_rows = static_cast<Index>(scan_.size());
  scan_lo_.resize(scan_rows);
  scan_up_.resize(scan_rows);
  for (Index k = 0; k < scan_rows; ++k) {
    const ScanRow& e = scan_[static_cast<std::size_t>(k)];
    // con_rhs_ of an upper side is -b (sign included); negating it back is exact.
    scan_lo_(k) = e.c_lo >= 0 ? con_rhs_(e.c_lo) : -kInf;
    scan_up_(k) = e.c_up >= 0 ? -con_rhs_(e.c_up) : kInf;
  }
  for (;;) {
    const double xinf = x_.lpNorm<Eigen::Infinity>();
    Index p_id = -1;
    double worst = 0.0;
    auto consider = [&](int c, double s) {
      if (c < 0 || s >= 0.0 || in_state_[static_cast<std::size_t>(c - m_e)] != kInactive) {
        return true;
      }
      if (s >= -threshold(c, xinf)) {
        return true;
      }
      if (con_inv_norm2_(c) == 0.0) {
        return false;  // 0 >= b with b > 0: no x satisfies this row
      }
      const double v = -s * con_inv_norm2_(c);
      if (v > worst) {
        worst = v;
        p_id = c;
      }
      return true;
    };
    // a'x changes only for rows touching a variable that moved since the last scan; the
    // product is dot_row()'s, inline.
    const int* idx = row_index_.data();
    const double* val = row_value_.data();
    const double* xv = x_.data();
    const double* rhs = con_rhs_.data();
    double* row_ax = row_ax_.data();
    const double* lo = scan_lo_.data();
    const double* up = scan_up_.data();
    for (Index r = 0; r < scan_rows; ++r) {
      const ScanRow& e = scan_[static_cast<std::size_t>(r)];
      double ax = row_ax[e.row];
      if (e.last_col >= dirty_lo_ && e.first_col < dirty_hi_) {
        double sum = 0.0;
        for (int k = e.begin; k < e.end; ++k) {
          sum += val[k] * xv[idx[k]];
        }
        ax = sum;
        row_ax[e.row] = sum;
      }
      // Most rows hold on both sides: one test for both (false for NaN), the per-side logic
      // for the others.
      if (ax >= lo[r] && ax <= up[r]) {
        continue;
      }
      if (e.c_lo >= 0) {
        const double s_lo = ax - rhs[e.c_lo];
        if (!(s_lo >= 0.0) && !consider(e.c_lo, s_lo)) {
          report_iterations();
          return QpStatus::kInfeasible;
        }
      }
      if (e.c_up >= 0) {
        const double s_up = -ax - rhs[e.c_up];
        if (!(s_up >= 0.0) && !consider(e.c_up, s_up)) {
          report_iterations();
          return QpStatus::kInfeasible;
        }
      }
    }
    dirty_lo_ = n;
    dirty_hi_ = 0;
    if (p_id < 0) {
      break;  // primal feasible (and dual feasible throughout): optimal
    }

    double u_p = 0.0;
    for (;;) {
      if (++iterations > limit) {
        --iterations;
        report_iterations();
        return QpStatus::kMaxIterations;
      }
      const double s = dot_normal(p_id, x_) - con_rhs_(p_id);
      compute_d(p_id);
      const Index q = q_;
      const Index q_in = q - q_eq_;
      // Dual direction of the active inequalities (the trailing triangle of R suffices).
      if (q_in > 0) {
        step_r_.head(q_in) = d_.segment(q_eq_, q_in);
        r_.block(q_eq_, q_eq_, q_in, q_in)
            .triangularView<Eigen::Upper>()
            .solveInPlace(step_r_.head(q_in));
      }
      double t1 = kInf;
      Index k_drop = -1;
      for (Index j = 0; j < q_in; ++j) {
        const double rj = step_r_(j);
        if (rj > 0.0) {
          const double ratio = u_(q_eq_ + j) / rj;
          if (ratio < t1) {
            t1 = ratio;
            k_drop = q_eq_ + j;
          }
        }
      }
      const Index tail = n - q;
      const double d2sq = tail > 0 ? d_.tail(tail).squaredNorm() : 0.0;
      const bool dependent = !(d2sq > kDependentRel * kDependentRel * d_.squaredNorm());
      const double t2 = dependent ? kInf : -s / d2sq;

      if (k_drop < 0 && dependent) {
        // a_p = N r with r <= 0 on the active inequalities: the dual is unbounded, i.e. the
        // problem is infeasible -- unless the violation is drift of x off the active
        // constraints (degenerate vertices with ill-conditioned R). Re-anchor x on the active
        // constraints first, then test the Farkas certificate on the data, not on x:
        //   every feasible x has a_p'x = sum r_j a_j'x <= sum r_j b_j =: beta, so the
        //   violation of p is at least delta = b_p - beta.
        refine();
        const double s_new = dot_normal(p_id, x_) - con_rhs_(p_id);
        step_r_.head(q) = d_.head(q);
        r_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(step_r_.head(q));
        if (-s_new <= threshold(p_id, x_.lpNorm<Eigen::Infinity>())) {
          if (u_p != 0.0) {
            u_.head(q).noalias() += u_p * step_r_.head(q);  // as below
          }
          break;  // satisfied after all: scan again
        }
        double beta = 0.0;
        double scale = std::abs(con_rhs_(p_id));
        for (Index j = 0; j < q; ++j) {
          const double term = step_r_(j) * con_rhs_(active_[static_cast<std::size_t>(j)]);
          beta += term;
          scale += std::abs(term);
        }
        const double delta = con_rhs_(p_id) - beta;
        if (delta > std::max(kCertificateRel * scale, kIgnoreFraction * feasibility_tolerance)) {
          report_iterations();
          return QpStatus::kInfeasible;
        }
        // Implied by the active constraints up to round-off: not a real violation. A
        // multiplier p gathered in partial steps moves to the active constraints that imply
        // it (u_p a_p = u_p N r); the final optimality check catches a sign problem.
        if (u_p != 0.0) {
          u_.head(q).noalias() += u_p * step_r_.head(q);
        }
        in_state_[static_cast<std::size_t>(p_id - m_e)] = kIgnored;
        break;
      }
      if (dependent) {
        // Dual step only; the blocking constraint leaves.
        u_.segment(q_eq_, q_in).noalias() -= t1 * step_r_.head(q_in);
        u_p += t1;
        drop_active(k_drop);
        continue;
      }
      primal_direction();
      const bool full = t2 <= t1;
      const double t = full ? t2 : t1;
      x_.segment(z_lo_, z_hi_ - z_lo_).noalias() += t * z_.segment(z_lo_, z_hi_ - z_lo_);
      dirty_lo_ = std::min(dirty_lo_, z_lo_);
      dirty_hi_ = std::max(dirty_hi_, z_hi_);
      if (q_in > 0) {
        u_.segment(q_eq_, q_in).noalias() -= t * step_r_.head(q_in);
      }
      u_p += t;
      if (full) {
        add_active(p_id, u_p);
        in_state_[static_cast<std::size_t>(p_id - m_e)] = kActive;
        break;
      }
      drop_active(k_drop);
    }
  }

  report_iterations();
  if (!x_.allFinite()) {
    return QpStatus::kNumericalError;
  }
  double violation = max_violation(p);
  if (!(violation <= kIgnoreFraction * feasibility_tolerance)) {
    // Drift off the active constraints: re-anchor and keep the better point.
    work_ = x_;
    refine();
    const double refined = max_violation(p);
    if (refined < violation) {
      violation = refined;
    } else {
      x_ = work_;
    }
  }
  if (!(violation <= feasibility_tolerance)) {
    return QpStatus::kNumericalError;
  }
  if (!optimality_holds(p)) {
    return QpStatus::kNumericalError;
  }
  out.x = x_;  // storage of out.x reused when the size matches
  // QpProblem::objective(x_), without its temporary.
  hx_.noalias() = p.hessian * x_;
  out.objective = 0.5 * x_.dot(hx_) + p.gradient.dot(x_);
  return QpStatus::kSolved;
}

double ActiveSetSolver::max_violation(const QpProblem& p) {
  // QpProblem::max_violation(x_) on the sparse copy of the rows (the equality rows first, then
  // the inequality rows): each a'x sums the same non-zero products in the same column order as
  // the dense product, which only adds exact zeros, so the values are the same.
  double worst = 0.0;
  const Index m_eq_rows = p.eq_matrix.rows();
  for (Index i = 0; i < m_eq_rows; ++i) {
    const double r = std::abs(dot_row(i, x_) - p.eq_rhs(i));
    if (std::isnan(r)) {
      return kInf;
    }
    worst = std::max(worst, r);
  }
  for (Index i = 0; i < p.in_matrix.rows(); ++i) {
    const double ax = dot_row(m_eq_rows + i, x_);
    if (std::isnan(ax)) {
      return kInf;
    }
    worst = std::max(worst, std::max(p.in_lower(i) - ax, ax - p.in_upper(i)));
  }
  return worst;
}

std::unique_ptr<QpSolver> make_active_set_solver() {
  return std::make_unique<ActiveSetSolver>();
}

}  // namespace asvp::detail
