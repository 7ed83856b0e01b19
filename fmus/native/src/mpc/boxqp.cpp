#include <chrono>
#include <cmath>

#include "ismpc/mpc/qp.hpp"

namespace ismpc::mpc {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Lower Cholesky factor of H on the free variables (dense); false when not positive definite.
bool free_factor(const MatrixXd& H, const std::vector<Eigen::Index>& free, Factor& out) {
  const Eigen::Index n = static_cast<Eigen::Index>(free.size());
  MatrixXd Hff(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index c = 0; c < n; ++c) Hff(a, c) = H(free[a], free[c]);
  Eigen::LLT<MatrixXd> llt(Hff);
  if (llt.info() != Eigen::Success) return false;
  out.L = llt.matrixL();
  out.first = VectorXi::Zero(n);
  return true;
}

}  // namespace

std::pair<Solution, BoolVec> solve_box_qp(const Problem& p, const BoolVec* active_lo, bool shift_guess,
                                          int max_iter, double tol) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index n = p.H.rows();
  BoolVec pinned(n);
  for (Eigen::Index i = 0; i < n; ++i) pinned[i] = p.l[i] >= p.u[i];
  BoolVec guess = BoolVec::Constant(n, false);
  if (active_lo != nullptr && active_lo->size() == n) {
    guess = *active_lo;
    if (shift_guess)
      for (Eigen::Index i = 0; i + 1 < n; ++i) guess[i] = (*active_lo)[i + 1];
    guess = guess && !pinned;
  }
  BoolVec at_lo = guess, at_hi = BoolVec::Constant(n, false);
  Factor L;
  for (int it = 0; it < max_iter; ++it) {
    VectorXd x = VectorXd::Zero(n);
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (pinned[i] || at_lo[i]) x[i] = p.l[i];
      else if (at_hi[i]) x[i] = p.u[i];
      else free.push_back(i);
    }
    if (!free.empty()) {
      const VectorXd rhs = -(p.g + p.H * x);  // x is zero on the free variables here
      if (!free_factor(p.H, free, L)) return {Solution{VectorXd(), false, "BOXQP_MAX_ITER", ms_since(t0)}, guess};
      VectorXd r(static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) r[static_cast<Eigen::Index>(k)] = rhs[free[k]];
      const VectorXd xf = cho_solve(L, r);
      for (std::size_t k = 0; k < free.size(); ++k) x[free[k]] = xf[static_cast<Eigen::Index>(k)];
    }
    const VectorXd grad = p.H * x + p.g;
    bool done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const bool is_free = !(pinned[i] || at_lo[i] || at_hi[i]);
      if (is_free && x[i] < p.l[i] - tol) { at_lo[i] = true; done = false; }
      else if (is_free && x[i] > p.u[i] + tol) { at_hi[i] = true; done = false; }
      else if (at_lo[i] && grad[i] < -tol) { at_lo[i] = false; done = false; }  // multiplier >= 0
      else if (at_hi[i] && grad[i] > tol) { at_hi[i] = false; done = false; }
    }
    if (done) return {Solution{x, true, "BOXQP_SOLVED", ms_since(t0)}, at_lo};
  }
  return {Solution{VectorXd(), false, "BOXQP_MAX_ITER", ms_since(t0)}, at_lo};
}

}  // namespace ismpc::mpc
