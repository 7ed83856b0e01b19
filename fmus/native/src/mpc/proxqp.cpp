// ProxQP dense workspaces, one per problem shape, kept for the run (ismpc/fmus/mpc/qp.py's
// ProxQpWorkspace: the same settings, the first equilibration kept, a fresh workspace when a
// warm-started solve does not converge).
#include <proxsuite/proxqp/dense/dense.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <tuple>

#include "ismpc/mpc/qp.hpp"

namespace ismpc::mpc {

namespace {

constexpr int kMaxInnerIterations = 100;
using QP = proxsuite::proxqp::dense::QP<double>;
using Key = std::tuple<Eigen::Index, Eigen::Index, Eigen::Index>;

}  // namespace

struct ProxQpWorkspace::Impl {
  double eps_abs;
  int max_iter;
  bool box, warm;
  std::map<Key, std::unique_ptr<QP>> qps;

  std::unique_ptr<QP> fresh(const Problem& p, const Key& key, const std::optional<MatrixXd>& A,
                            const std::optional<VectorXd>& b, int budget) {
    auto qp = box ? std::make_unique<QP>(p.n(), std::get<1>(key), 0, true)
                  : std::make_unique<QP>(std::get<0>(key), std::get<1>(key), std::get<2>(key));
    qp->settings.eps_abs = eps_abs;
    qp->settings.eps_rel = 0.0;
    qp->settings.max_iter = std::min(max_iter, budget);
    qp->settings.max_iter_in = kMaxInnerIterations;
    qp->settings.verbose = false;
    if (box)
      qp->init(p.H, p.g, A, b, std::nullopt, std::nullopt, std::nullopt, p.l, p.u);
    else
      qp->init(p.H, p.g, A, b, p.C, p.l, p.u);
    qp->solve();
    // warm starts only once a previous result exists
    if (warm) qp->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
    return qp;
  }
};

ProxQpWorkspace::ProxQpWorkspace(double eps_abs, int max_iter, bool box, bool warm_start)
    : impl_(new Impl{eps_abs, max_iter, box, warm_start, {}}) {}
ProxQpWorkspace::~ProxQpWorkspace() = default;
ProxQpWorkspace::ProxQpWorkspace(ProxQpWorkspace&&) noexcept = default;

Solution ProxQpWorkspace::solve(const Problem& p, int max_iter) {
  const int budget = max_iter < 0 ? 2 * impl_->max_iter : max_iter;
  if (budget <= 0) {
    Solution untried;
    untried.status = kBudgetSpent;
    return untried;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Key key{p.n(), p.A.rows(), p.C.rows()};
  std::optional<MatrixXd> A;
  std::optional<VectorXd> b;
  if (p.A.rows()) {
    auto [As, bs] = scaled_equalities(p.A, p.b);
    A = As;
    b = bs;
  }
  auto it = impl_->qps.find(key);
  QP* qp = nullptr;
  if (it == impl_->qps.end()) {
    qp = (impl_->qps[key] = impl_->fresh(p, key, A, b, budget)).get();
  } else {
    qp = it->second.get();
    // the first equilibration is kept: recomputing it each tick costs 3x the solve
    if (impl_->box)
      qp->update(p.H, p.g, A, b, std::nullopt, std::nullopt, std::nullopt, p.l, p.u, false);
    else
      qp->update(p.H, p.g, A, b, p.C, p.l, p.u, false);
    qp->settings.max_iter = std::min(impl_->max_iter, budget);
    qp->solve();
  }
  int spent = static_cast<int>(qp->results.info.iter_ext);
  if (qp->results.info.status != proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED && spent < budget) {
    // a warm start or an equilibration from a different problem can stall: a fresh workspace
    qp = (impl_->qps[key] = impl_->fresh(p, key, A, b, budget - spent)).get();
    spent += static_cast<int>(qp->results.info.iter_ext);
  }
  Solution s;
  s.iterations = spent;
  s.found = qp->results.info.status == proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED;
  switch (qp->results.info.status) {
    case proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED: s.status = "PROXQP_SOLVED"; break;
    case proxsuite::proxqp::QPSolverOutput::PROXQP_MAX_ITER_REACHED: s.status = "PROXQP_MAX_ITER_REACHED"; break;
    case proxsuite::proxqp::QPSolverOutput::PROXQP_PRIMAL_INFEASIBLE: s.status = "PROXQP_PRIMAL_INFEASIBLE"; break;
    case proxsuite::proxqp::QPSolverOutput::PROXQP_DUAL_INFEASIBLE: s.status = "PROXQP_DUAL_INFEASIBLE"; break;
    default: s.status = "PROXQP_NOT_SOLVED";
  }
  if (s.found) {
    s.x = qp->results.x;
    if (!s.x.allFinite()) { s.found = false; s.x = VectorXd(); }
  }
  s.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace ismpc::mpc
