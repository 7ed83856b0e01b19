// The whole-body IK (whole_body_ik.hpp) on a pinocchio::Model; the same operations, in the same
// order, as ismpc/fmus/kinematics/ik.py.
#include "ismpc/kinematics/whole_body_ik.hpp"

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/spatial.hpp>
#include <proxsuite/proxqp/dense/dense.hpp>

#include <algorithm>
#include <cmath>

#include "../common/pinocchio_model.hpp"
#include "ismpc/common/plan.hpp"

namespace ismpc::kinematics {

namespace {

constexpr double kUnbounded = 1e20;   // bound of the base's coordinates in the box
constexpr double kBoxSlack = 1e-12;   // an unconstrained step this far outside the box is inside
constexpr double kGramRegularisation = 1e-9;

Eigen::Vector3d log3(const Eigen::Matrix3d& r) { return pinocchio::log3(r); }

Eigen::Matrix<double, 6, 1> pose_error(const Pose& current, const Pose& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation_m - current.translation_m;
  e.tail<3>() = log3(target.rotation * current.rotation.transpose());
  return e;
}

}  // namespace

double TaskErrors::max_position_m() const { return std::max({com_m, left_sole_m, right_sole_m}); }
double TaskErrors::max_rotation_rad() const {
  return std::max({left_sole_rad, right_sole_rad, torso_rad, waist_rad});
}

struct WholeBodyIk::Impl {
  pinocchio::Model model;
  pinocchio::Data data;
  IkWeights weights;
  pinocchio::FrameIndex left = 0, right = 0, torso = 0;
  std::optional<pinocchio::FrameIndex> waist;
  VectorXd lower, upper, reference;
  std::unique_ptr<proxsuite::proxqp::dense::QP<double>> qp;

  struct Residuals {
    Eigen::Vector3d com, torso, waist;
    Eigen::Matrix<double, 6, 1> left, right;
    VectorXd posture;
  };

  Residuals residuals(const VectorXd& q, const TaskKinematics& kin, const IkTargets& t) const {
    Residuals r;
    r.com = t.com_position_m - kin.com_m;
    r.left = pose_error(kin.left_sole, t.left_sole);
    r.right = pose_error(kin.right_sole, t.right_sole);
    r.torso = log3(t.torso_rotation * kin.torso_rotation.transpose());
    r.posture = (t.posture_rad ? *t.posture_rad : reference) - q.tail(q.size() - 7);
    if (kin.waist_rotation) {
      const Eigen::Matrix3d& target = t.waist_rotation ? *t.waist_rotation : t.torso_rotation;
      r.waist = log3(target * kin.waist_rotation->transpose());
    }
    return r;
  }

  VectorXd row_weights(double left_scale, double right_scale) const {
    const IkWeights& w = weights;
    VectorXd rw(waist ? 21 : 18);
    rw.head<3>().setConstant(w.com);
    rw.segment<3>(3).setConstant(left_scale * w.foot_position);
    rw.segment<3>(6).setConstant(left_scale * w.foot_rotation);
    rw.segment<3>(9).setConstant(right_scale * w.foot_position);
    rw.segment<3>(12).setConstant(right_scale * w.foot_rotation);
    rw.segment<3>(15).setConstant(w.torso);
    if (waist) rw.segment<3>(18).setConstant(w.waist);
    return rw;
  }

  MatrixXd stacked_jacobian(const TaskKinematics& kin) const {
    MatrixXd j(waist ? 21 : 18, model.nv);
    j << kin.com_jacobian, kin.left_sole_jacobian, kin.right_sole_jacobian, kin.torso_jacobian;
    if (waist) j.bottomRows<3>() = kin.waist_jacobian;
    return j;
  }

  VectorXd solve_boxed(const MatrixXd& h, const VectorXd& g, const VectorXd& lo, const VectorXd& up) {
    using proxsuite::proxqp::dense::QP;
    const std::optional<MatrixXd> none_m;
    const std::optional<VectorXd> none_v;
    if (!qp) {
      qp = std::make_unique<QP<double>>(h.rows(), 0, 0, true);
      qp->settings.eps_abs = 1e-10;
      qp->settings.eps_rel = 0.0;
      qp->init(h, g, none_m, none_v, none_m, none_v, none_v, lo, up);
      qp->solve();
      // warm starts once a previous result exists (before it, the result's storage is not a start)
      qp->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
    } else {
      qp->update(h, g, none_m, none_v, none_m, none_v, none_v, lo, up, false);
      qp->solve();
    }
    VectorXd x = qp->results.x;
    if (qp->results.info.status != proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED || !x.allFinite())
      x = h.partialPivLu().solve(-g);  // the clamped unconstrained step (clipped by the caller)
    return x;
  }
};

WholeBodyIk::WholeBodyIk(const estimator::ModelDescription& description, const std::string& left_sole_frame,
                         const std::string& right_sole_frame, const std::string& torso_frame,
                         const VectorXd& lower_rad, const VectorXd& upper_rad,
                         const VectorXd& reference_posture_rad, const IkWeights& weights,
                         const std::optional<std::string>& waist_frame)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.model = build_pinocchio_model(description);
  if (s.model.njoints < 2 || s.model.joints[1].shortname() != "JointModelFreeFlyer")
    throw ConfigError("the IK model needs a free-flyer root joint");
  for (pinocchio::JointIndex j = 2; j < static_cast<pinocchio::JointIndex>(s.model.njoints); ++j)
    if (s.model.nqs[j] != 1 || s.model.nvs[j] != 1)
      throw ConfigError("joint '" + s.model.names[j] + "' has " + std::to_string(s.model.nqs[j]) +
                        " coordinates: only revolute/prismatic actuated joints are supported");
  s.data = pinocchio::Data(s.model);
  s.weights = weights;
  auto frame = [&](const std::string& name, const char* role) {
    if (!s.model.existFrame(name))
      throw ConfigError("frame '" + name + "' (" + role + ") is not in the model");
    return s.model.getFrameId(name);
  };
  s.left = frame(left_sole_frame, "left");
  s.right = frame(right_sole_frame, "right");
  s.torso = frame(torso_frame, "torso");
  if (waist_frame) s.waist = frame(*waist_frame, "waist");
  const int n = s.model.nq - 7;
  if (lower_rad.size() != n || upper_rad.size() != n)
    throw ConfigError("joint limits of " + std::to_string(lower_rad.size()) + " and " +
                      std::to_string(upper_rad.size()) + " values for a model of " + std::to_string(n) +
                      " actuated joints");
  s.lower = lower_rad;
  s.upper = upper_rad;
  if ((s.lower.array() > s.upper.array()).any())
    throw ConfigError("a joint has lower limit above its upper limit: fix the URDF <limit>");
  set_reference_posture_rad(reference_posture_rad.size() ? reference_posture_rad : VectorXd::Zero(n));
}

WholeBodyIk::~WholeBodyIk() = default;
WholeBodyIk::WholeBodyIk(WholeBodyIk&&) noexcept = default;

int WholeBodyIk::nq() const { return impl_->model.nq; }
int WholeBodyIk::nv() const { return impl_->model.nv; }
const VectorXd& WholeBodyIk::lower_rad() const { return impl_->lower; }
const VectorXd& WholeBodyIk::upper_rad() const { return impl_->upper; }
const VectorXd& WholeBodyIk::reference_posture_rad() const { return impl_->reference; }

void WholeBodyIk::set_reference_posture_rad(const VectorXd& posture_rad) {
  if (posture_rad.size() != impl_->lower.size())
    throw ConfigError("a posture of " + std::to_string(posture_rad.size()) + " joints for a model of " +
                      std::to_string(impl_->lower.size()));
  impl_->reference = posture_rad.cwiseMax(impl_->lower).cwiseMin(impl_->upper);
}

TaskKinematics WholeBodyIk::kinematics(const VectorXd& q, bool jacobians) {
  Impl& s = *impl_;
  if (q.size() != s.model.nq)
    throw ConfigError("a configuration of " + std::to_string(q.size()) + " values for a model of nq " +
                      std::to_string(s.model.nq));
  TaskKinematics k;
  if (jacobians) {
    pinocchio::computeJointJacobians(s.model, s.data, q);
    k.com_jacobian = pinocchio::jacobianCenterOfMass(s.model, s.data, false);
    k.com_m = s.data.com[0];
  } else {
    k.com_m = pinocchio::centerOfMass(s.model, s.data, q, false);
  }
  pinocchio::updateFramePlacements(s.model, s.data);
  auto placement = [&](pinocchio::FrameIndex f) {
    Pose p;
    p.rotation = s.data.oMf[f].rotation();
    p.translation_m = s.data.oMf[f].translation();
    return p;
  };
  auto jacobian = [&](pinocchio::FrameIndex f) {
    MatrixXd j = MatrixXd::Zero(6, s.model.nv);
    pinocchio::getFrameJacobian(s.model, s.data, f, pinocchio::LOCAL_WORLD_ALIGNED, j);
    return j;
  };
  k.left_sole = placement(s.left);
  k.right_sole = placement(s.right);
  k.torso_rotation = s.data.oMf[s.torso].rotation();
  if (s.waist) k.waist_rotation = s.data.oMf[*s.waist].rotation();
  if (jacobians) {
    k.left_sole_jacobian = jacobian(s.left);
    k.right_sole_jacobian = jacobian(s.right);
    k.torso_jacobian = jacobian(s.torso).bottomRows<3>();
    if (s.waist) k.waist_jacobian = jacobian(*s.waist).bottomRows<3>();
  }
  return k;
}

TaskErrors WholeBodyIk::errors(const VectorXd& q, const IkTargets& targets, const TaskKinematics& kin) const {
  const Impl::Residuals r = impl_->residuals(q, kin, targets);
  TaskErrors e;
  e.com_m = r.com.norm();
  e.left_sole_m = r.left.head<3>().norm();
  e.left_sole_rad = r.left.tail<3>().norm();
  e.right_sole_m = r.right.head<3>().norm();
  e.right_sole_rad = r.right.tail<3>().norm();
  e.torso_rad = r.torso.norm();
  e.posture_rad = r.posture.norm();
  e.waist_rad = kin.waist_rotation ? r.waist.norm() : 0.0;
  return e;
}

VectorXd WholeBodyIk::step(const VectorXd& q, const IkTargets& targets, const TaskKinematics& kin) {
  Impl& s = *impl_;
  const IkWeights& w = s.weights;
  const int nv = s.model.nv, n = nv - 6;
  const Impl::Residuals r = s.residuals(q, kin, targets);
  const MatrixXd jac = s.stacked_jacobian(kin);
  VectorXd err(jac.rows());
  err << r.com, r.left, r.right, r.torso;
  if (s.waist) err.tail<3>() = r.waist;
  const VectorXd row_w = s.row_weights(targets.left_weight, targets.right_weight);
  // the posture error projected on the null space of the tasks: N p = p - J^+ J p
  VectorXd posture = VectorXd::Zero(nv);
  posture.tail(n) = r.posture;
  const MatrixXd jjt = jac * jac.transpose() + kGramRegularisation * MatrixXd::Identity(jac.rows(), jac.rows());
  const VectorXd null_posture = posture - jac.transpose() * jjt.partialPivLu().solve(jac * posture);
  // Levenberg-Marquardt damping that grows with the weighted error
  const double damping = w.damping + w.error_damping * 0.5 * err.dot(row_w.cwiseProduct(err));
  MatrixXd hessian = jac.transpose() * row_w.asDiagonal() * jac;
  hessian.diagonal().array() += w.posture + damping;
  const VectorXd gradient = -(jac.transpose() * row_w.cwiseProduct(err)) - w.posture * null_posture;
  VectorXd lower(nv), upper(nv);
  lower << VectorXd::Constant(6, -kUnbounded), s.lower - q.tail(n);
  upper << VectorXd::Constant(6, kUnbounded), s.upper - q.tail(n);
  VectorXd dq = VectorXd::Zero(nv);
  if (!targets.fixed_joints.empty()) {  // the fixed joints are out of the step (the box keeps them)
    std::vector<bool> fixed(nv, false);
    for (int j : targets.fixed_joints) {
      if (j < 0 || j >= n) throw ConfigError("fixed joint " + std::to_string(j) + " is not an actuated joint");
      fixed[6 + j] = true;
      lower[6 + j] = upper[6 + j] = 0.0;
    }
    std::vector<int> free;
    for (int i = 0; i < nv; ++i)
      if (!fixed[i]) free.push_back(i);
    const int m = static_cast<int>(free.size());
    MatrixXd hf(m, m);
    VectorXd gf(m);
    for (int a = 0; a < m; ++a) {
      gf[a] = gradient[free[a]];
      for (int b = 0; b < m; ++b) hf(a, b) = hessian(free[a], free[b]);
    }
    const VectorXd x = hf.partialPivLu().solve(-gf);
    for (int a = 0; a < m; ++a) dq[free[a]] = x[a];
  } else {
    dq = hessian.partialPivLu().solve(-gradient);
  }
  if ((dq.array() < lower.array() - kBoxSlack).any() || (dq.array() > upper.array() + kBoxSlack).any())
    dq = s.solve_boxed(hessian, gradient, lower, upper);
  dq = dq.cwiseMax(lower).cwiseMin(upper);
  const double norm = dq.tail(n).norm();
  if (norm > w.max_step_rad) dq *= w.max_step_rad / norm;
  VectorXd q_new = pinocchio::integrate(s.model, q, dq);
  q_new.tail(n) = q_new.tail(n).cwiseMax(s.lower).cwiseMin(s.upper);
  return q_new;
}

IkResult WholeBodyIk::solve(const VectorXd& q0, const IkTargets& targets, int max_iterations,
                            double tolerance_m, double tolerance_rad) {
  IkResult out;
  out.q = q0;
  out.kinematics = kinematics(out.q);
  out.errors = errors(out.q, targets, out.kinematics);
  auto within = [&](const TaskErrors& e) {
    return e.max_position_m() <= tolerance_m && e.max_rotation_rad() <= tolerance_rad;
  };
  while (out.iterations < max_iterations && !within(out.errors)) {
    out.q = step(out.q, targets, out.kinematics);
    out.kinematics = kinematics(out.q);
    out.errors = errors(out.q, targets, out.kinematics);
    ++out.iterations;
  }
  out.converged = within(out.errors);
  return out;
}

VectorXd WholeBodyIk::velocities(const TaskKinematics& kin, const Eigen::Vector3d& com_velocity_mps,
                                 const Eigen::Matrix<double, 6, 1>& left_sole_twist,
                                 const Eigen::Matrix<double, 6, 1>& right_sole_twist, double left_weight,
                                 double right_weight, const std::vector<int>& fixed_joints,
                                 const std::optional<VectorXd>& fixed_rates_radps) const {
  const Impl& s = *impl_;
  const int nv = s.model.nv;
  const MatrixXd jac = s.stacked_jacobian(kin);
  VectorXd rhs = VectorXd::Zero(jac.rows());
  rhs << com_velocity_mps, left_sole_twist, right_sole_twist, VectorXd::Zero(jac.rows() - 15);
  const VectorXd row_w = s.row_weights(left_weight, right_weight);
  VectorXd v = VectorXd::Zero(nv);
  std::vector<bool> fixed(nv, false);
  for (size_t i = 0; i < fixed_joints.size(); ++i) {
    const int j = fixed_joints[i];
    if (j < 0 || j >= nv - 6) throw ConfigError("fixed joint " + std::to_string(j) + " is not an actuated joint");
    fixed[6 + j] = true;
    v[6 + j] = fixed_rates_radps ? (*fixed_rates_radps)[i] : 0.0;
  }
  std::vector<int> free;
  for (int i = 0; i < nv; ++i)
    if (!fixed[i]) free.push_back(i);
  const int m = static_cast<int>(free.size());
  MatrixXd jac_free(jac.rows(), m);
  for (int a = 0; a < m; ++a) jac_free.col(a) = jac.col(free[a]);
  if (m < nv) {
    VectorXd moved = VectorXd::Zero(jac.rows());
    for (int i = 0; i < nv; ++i)
      if (fixed[i]) moved += jac.col(i) * v[i];
    rhs -= moved;
  }
  MatrixXd hessian = jac_free.transpose() * row_w.asDiagonal() * jac_free;
  hessian.diagonal().array() += s.weights.damping;
  const VectorXd x = hessian.partialPivLu().solve(jac_free.transpose() * row_w.cwiseProduct(rhs));
  for (int a = 0; a < m; ++a) v[free[a]] = x[a];
  return v;
}

}  // namespace ismpc::kinematics
