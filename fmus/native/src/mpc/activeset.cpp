// The exact active-set solver of QP-xy (ismpc/fmus/mpc/activeset.py has the method).
#include <chrono>
#include <cmath>
#include <vector>

#include "ismpc/mpc/qp.hpp"
#include "ismpc/mpc/timeline.hpp"

namespace ismpc::mpc {

namespace {

enum { SOLVED = 0, FAILED = 1, MAX_ITER = 2 };
const char* kStatus[] = {"ACTIVESET_SOLVED", "ACTIVESET_FAILED", "ACTIVESET_MAX_ITER"};

}  // namespace

bool cholesky(const MatrixXd& H, Factor& out) {
  // envelope (profile) Cholesky: L is zero left of each row's first non-zero of H
  const Eigen::Index n = H.rows();
  out.L = MatrixXd::Zero(n, n);
  out.first.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index f = i;
    for (Eigen::Index j = 0; j < i; ++j)
      if (H(i, j) != 0.0) { f = j; break; }
    out.first[i] = static_cast<int>(f);
  }
  MatrixXd& L = out.L;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index fi = out.first[i];
    for (Eigen::Index j = fi; j <= i; ++j) {
      double s = H(i, j);
      for (Eigen::Index k = std::max<Eigen::Index>(fi, out.first[j]); k < j; ++k) s -= L(i, k) * L(j, k);
      if (j < i) L(i, j) = s / L(j, j);
      else if (s > 1e-14) L(i, i) = std::sqrt(s);
      else return false;
    }
  }
  return true;
}

VectorXd cho_solve(const Factor& f, const VectorXd& r) {
  const MatrixXd& L = f.L;
  const Eigen::Index n = L.rows();
  VectorXd y = r;
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = r
    double s = y[i];
    for (Eigen::Index j = f.first[i]; j < i; ++j) s -= L(i, j) * y[j];
    y[i] = s / L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // L' x = y, row by row of L
    y[i] /= L(i, i);
    const double xi = y[i];
    for (Eigen::Index j = f.first[i]; j < i; ++j) y[j] -= L(i, j) * xi;
  }
  return y;
}

ActiveSetResult solve_active_set(const Problem& p, const Factor& factor, const BoolVec* guess_lo,
                                 const BoolVec* guess_hi, int max_iter, double tol, double eq_tol) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index m = p.C.rows(), n = p.H.rows(), n_eq = p.A.rows();
  BoolVec at_lo = guess_lo ? *guess_lo : BoolVec::Constant(m, false);
  BoolVec at_hi = guess_hi ? BoolVec(*guess_hi && !at_lo) : BoolVec::Constant(m, false);
  BoolVec pinned(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    pinned[i] = p.l[i] >= p.u[i];  // rows fixed to one value are always held
    if (pinned[i]) { at_lo[i] = true; at_hi[i] = false; }
  }
  auto done = [&](int code, const VectorXd& x) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ActiveSetResult r{Solution{code == SOLVED ? x : VectorXd(), code == SOLVED, kStatus[code], ms}, at_lo, at_hi};
    if (code != FAILED) r.at_lo = at_lo && !pinned;
    return r;
  };
  const VectorXd x0 = -cho_solve(factor, p.g);
  VectorXd x = x0;
  for (int it = 0; it < max_iter; ++it) {
    std::vector<Eigen::Index> work;
    for (Eigen::Index i = 0; i < m; ++i)
      if (at_lo[i] || at_hi[i]) work.push_back(i);
    const Eigen::Index k = n_eq + static_cast<Eigen::Index>(work.size());
    VectorXd lam = VectorXd::Zero(k);
    if (k > 0) {
      MatrixXd E(k, n);
      VectorXd e(k);
      E.topRows(n_eq) = p.A;
      e.head(n_eq) = p.b;
      for (std::size_t r = 0; r < work.size(); ++r) {
        const Eigen::Index i = work[r];
        E.row(n_eq + static_cast<Eigen::Index>(r)) = p.C.row(i);
        e[n_eq + static_cast<Eigen::Index>(r)] = at_lo[i] ? p.l[i] : p.u[i];
      }
      MatrixXd Y(n, k);
      for (Eigen::Index c = 0; c < k; ++c) Y.col(c) = cho_solve(factor, E.row(c).transpose());
      Factor Ls;
      if (!cholesky(E * Y, Ls)) return done(FAILED, x0);  // dependent working rows
      lam = cho_solve(Ls, E * x0 - e);
      x = x0 - Y * lam;
    } else {
      x = x0;
    }
    const VectorXd cx = p.C * x;
    BoolVec low(m), out(m), bad = BoolVec::Constant(m, false);
    for (Eigen::Index i = 0; i < m; ++i) {
      low[i] = cx[i] < p.l[i] - tol;
      out[i] = low[i] || cx[i] > p.u[i] + tol;
    }
    for (std::size_t r = 0; r < work.size(); ++r) {
      const Eigen::Index i = work[r];
      if (out[i]) return done(FAILED, x0);  // the working rows are not met: near-singular
      // multiplier signs: <= 0 at a lower bound, >= 0 at an upper one; a pinned row either
      const double li = lam[n_eq + static_cast<Eigen::Index>(r)];
      bad[i] = !pinned[i] && ((at_lo[i] && li > tol) || (at_hi[i] && li < -tol));
    }
    if (!out.any() && !bad.any()) {
      if (!x.allFinite()) return done(FAILED, x0);
      if (n_eq && (p.A * x - p.b).cwiseAbs().maxCoeff() > eq_tol) return done(FAILED, x0);
      return done(SOLVED, x);
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      if (bad[i]) at_lo[i] = at_hi[i] = false;
      if (out[i]) { at_lo[i] = low[i]; at_hi[i] = !low[i]; }
    }
  }
  return done(MAX_ITER, x0);
}

std::pair<BoolVec, BoolVec> shifted_working_set(const BoolVec& prev_lo, const BoolVec& prev_hi,
                                                const VectorXd& l, const VectorXd& u, int zmp_rows,
                                                bool second_axis_rows) {
  const Eigen::Index m = prev_lo.size();
  BoolVec lo = prev_lo, hi = prev_hi;
  const int blocks = second_axis_rows ? 2 : 1;
  for (int blk = 0; blk < blocks; ++blk) {
    const int off = blk * zmp_rows;
    for (int i = 0; i < zmp_rows - 1; ++i) {
      lo[off + i] = prev_lo[off + i + 1];
      hi[off + i] = prev_hi[off + i + 1];
    }
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    lo[i] = lo[i] && l[i] > -INF / 2;
    hi[i] = hi[i] && u[i] < INF / 2;
  }
  return {lo, hi};
}

std::pair<MatrixXd, VectorXd> scaled_equalities(const MatrixXd& A, const VectorXd& b) {
  MatrixXd As = A;
  VectorXd bs = b;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double size = A.row(i).cwiseAbs().maxCoeff();
    if (size > 1e8) {
      As.row(i) /= size;
      bs[i] /= size;
    }
  }
  return {As, bs};
}

}  // namespace ismpc::mpc
