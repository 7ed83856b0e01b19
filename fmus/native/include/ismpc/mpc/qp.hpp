// QP problems and the exact solvers of the IS-MPC (the C++ twins of ismpc/fmus/mpc/qp.py,
// boxqp.py and activeset.py): min 1/2 x'Hx + g'x  s.t.  A x = b,  l <= C x <= u.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <memory>
#include <string>
#include <tuple>

namespace ismpc::mpc {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Eigen::VectorXi;
using BoolVec = Eigen::Array<bool, Eigen::Dynamic, 1>;

struct Problem {
  MatrixXd H;
  VectorXd g;
  MatrixXd A;
  VectorXd b;
  MatrixXd C;
  VectorXd l, u;
  Eigen::Index n() const { return H.rows(); }
};

struct Solution {
  VectorXd x;
  bool found = false;
  std::string status;
  double solve_ms = 0;
  int iterations = 0;  // ProxQP outer iterations spent
};

// Box QP (C the identity) by block principal pivoting (boxqp.py): the solution and the final
// lower-active set; shift_guess moves the guess one sample earlier first.
std::pair<Solution, BoolVec> solve_box_qp(const Problem& p, const BoolVec* active_lo,
                                          bool shift_guess, int max_iter = 50, double tol = 1e-10);

// Envelope Cholesky factor (activeset.py): L, where each row starts, and ok.
struct Factor {
  MatrixXd L;
  VectorXi first;
};
bool cholesky(const MatrixXd& H, Factor& out);
VectorXd cho_solve(const Factor& f, const VectorXd& r);

// The active-set solver of QP-xy (activeset.py) from a guess of the working rows.
struct ActiveSetResult {
  Solution solution;
  BoolVec at_lo, at_hi;
};
ActiveSetResult solve_active_set(const Problem& p, const Factor& factor, const BoolVec* guess_lo,
                                 const BoolVec* guess_hi, int max_iter = 12, double tol = 1e-10,
                                 double eq_tol = 1e-8);
// Last tick's working rows as this tick's guess (the ZMP rows one sample earlier).
std::pair<BoolVec, BoolVec> shifted_working_set(const BoolVec& prev_lo, const BoolVec& prev_hi,
                                                const VectorXd& l, const VectorXd& u, int zmp_rows,
                                                bool second_axis_rows);

// A x = b with every row whose largest |coefficient| exceeds 1e8 divided by it.
std::pair<MatrixXd, VectorXd> scaled_equalities(const MatrixXd& A, const VectorXd& b);

// ProxQP outer iterations the QP-xy stage may spend in one tick over every fallback solve
// (qp.py's XY_ITERATIONS_PER_TICK): two full solves; a problem left untried has kBudgetSpent.
constexpr int kXyIterationsPerTick = 400;
inline constexpr const char* kBudgetSpent = "PROXQP_BUDGET_SPENT";

// ProxQP dense workspaces kept for the whole run, one per problem shape (qp.py's
// ProxQpWorkspace): the fallback of the exact solvers.
class ProxQpWorkspace {
 public:
  ProxQpWorkspace(double eps_abs, int max_iter, bool box, bool warm_start);
  ~ProxQpWorkspace();
  ProxQpWorkspace(ProxQpWorkspace&&) noexcept;
  // max_iter: the outer iterations this call may spend over its tries (< 0: the workspace's
  // own bound per try); with none left the problem is not tried.
  Solution solve(const Problem& p, int max_iter = -1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ismpc::mpc
