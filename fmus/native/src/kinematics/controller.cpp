// The kinematic controller (controller.hpp): the same decisions and operations, in the same order,
// as ismpc/fmus/kinematics/controller.py, whose comments give the reasons behind each constant.
#include "ismpc/kinematics/controller.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include "ismpc/kinematics/arm_swing.hpp"
#include "ismpc/kinematics/attitude.hpp"
#include "ismpc/kinematics/clearance.hpp"
#include "ismpc/kinematics/crouch.hpp"
#include "ismpc/kinematics/heading.hpp"
#include "ismpc/kinematics/schedule.hpp"
#include "ismpc/kinematics/stabiliser.hpp"
#include "ismpc/kinematics/swing.hpp"
#include "ismpc/kinematics/toe_off.hpp"

namespace ismpc::kinematics {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Twist = Eigen::Matrix<double, 6, 1>;

constexpr double kResetTolerance = 1e-7;  // m and rad: the IK converges this far on reset
// a swing foot between treads of different heights yields to the CoM until SWING_YIELD_UNTIL of
// the swing, then firms up smoothly to its full weight at SWING_FIRM_FROM (controller.py)
constexpr double kSwingWeightMin = 0.05;
constexpr double kSwingYieldUntil = 0.4;
constexpr double kSwingFirmFrom = 0.8;
constexpr double kSwingLevelM = 0.01;
constexpr double kRunningSwingToeDownRad = 10.0 * (M_PI / 180.0);  // a running take-off's rear foot
constexpr double kLeanRateRadps = 0.5;  // fastest change of the chest lean

constexpr Side kSides[2] = {Side::left, Side::right};

double mean_angle(double a_rad, double b_rad) {
  return std::atan2(std::sin(a_rad) + std::sin(b_rad), std::cos(a_rad) + std::cos(b_rad));
}

// Rotation about the y axis by angle_rad (positive: leaning forward, +x toward -z).
Eigen::Matrix3d pitch(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

Pose foot_se3(const FootPose& p) {
  Pose out;
  out.rotation = sole_rotation(p.yaw_rad, p.slope_rad);
  out.translation_m = Vector3d(p.x_m, p.y_m, p.z_m);
  return out;
}

// (linear, angular) world velocity of a sole moving with (x, y, z, yaw, slope) rates.
Twist foot_twist(const FootPose& pose, const Vector5d& velocity) {
  // R = R_y(-slope) R_z(yaw): omega = -slope_rate e_y + R_y(-slope) yaw_rate e_z
  const Eigen::Matrix3d tilt = sole_rotation(0.0, pose.slope_rad);
  const Vector3d omega = -velocity[4] * Vector3d(0.0, 1.0, 0.0) + tilt * Vector3d(0.0, 0.0, velocity[3]);
  Twist t;
  t << velocity.head<3>(), omega;
  return t;
}

// FootPose of a sole placement: its position and heading, flat (slope 0).
FootPose flat_pose(const Pose& sole) {
  const Vector3d& t = sole.translation_m;
  return FootPose{t[0], t[1], t[2], std::atan2(sole.rotation(1, 0), sole.rotation(0, 0)), 0.0};
}

// Pinocchio's configuration of a base pose and the actuated joints.
VectorXd configuration(const VectorXd& joints_rad, const Pose& base) {
  VectorXd q(7 + joints_rad.size());
  const Eigen::Quaterniond quat(base.rotation);
  q << base.translation_m, quat.coeffs(), joints_rad;
  return q;
}

bool standing_at(const Plan& plan, int index) {
  return index >= static_cast<int>(plan.footsteps.size()) || plan.footsteps[index].side == Side::both;
}

bool runs_at(const Plan& plan, int index) {
  return index < static_cast<int>(plan.footsteps.size()) && plan.footsteps[index].mode == Mode::run;
}

// Scale of a swing foot's IK weight at t_s (1 on the ground).
double swing_weight(double t_s, const SwingTrajectory& swing) {
  const double duration_s = swing.touchdown_s - swing.liftoff_s;
  if (duration_s <= 0.0 || std::abs(swing.target.z_m - swing.liftoff_z_m) < kSwingLevelM) return 1.0;
  double u = ((t_s - swing.liftoff_s) / duration_s - kSwingYieldUntil) / (kSwingFirmFrom - kSwingYieldUntil);
  u = std::min(std::max(u, 0.0), 1.0);
  return kSwingWeightMin + (1.0 - kSwingWeightMin) * u * u * (3.0 - 2.0 * u);
}

std::string fixed4(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4f", value);
  return text;
}

}  // namespace

struct KinematicController::Impl {
  struct FootState {
    bool on_ground = true;
    FootPose pose;                         // landed pose, or the lift-off pose while swinging
    std::optional<SwingTrajectory> swing;
    std::optional<FootPose> lifted;        // heel-lifted pose of the last tick (toe_off)
  };
  struct State {
    double t_s = 0;
    VectorXd q;
    std::array<FootState, 2> feet;  // left, right
    double lean_rad = 0;            // chest lean given to the IK last tick
    Vector2d com_offset_m = Vector2d::Zero();  // the stabiliser's CoM shift
    HeadingCorrection heading;      // plan world -> IK world
    bool ran = false;               // a running footstep of a plan given has started
  };

  KinematicParams params;
  WholeBodyIk ik;
  std::vector<std::string> joint_names;
  std::vector<int> arm_joints;
  std::optional<SoleClearance> clearance;
  std::optional<State> state;

  Impl(const KinematicRobot& robot, const KinematicParams& p, std::vector<std::string> names)
      : params(p),
        ik(robot.model, robot.left_sole_frame, robot.right_sole_frame, robot.torso_frame, robot.lower_rad,
           robot.upper_rad, VectorXd(), p.weights, p.waist_frame),
        joint_names(std::move(names)) {
    if (p.clearance) clearance.emplace(*p.clearance);
  }

  const SoleClearance* clearance_ptr() const { return clearance ? &*clearance : nullptr; }

  VectorXd posture_vector(const std::map<std::string, double>& joints) const {
    std::set<std::string> unknown;
    for (const auto& [name, value] : joints)
      if (std::find(joint_names.begin(), joint_names.end(), name) == joint_names.end()) unknown.insert(name);
    if (!unknown.empty()) {
      std::string text;
      for (const auto& name : unknown) text += (text.empty() ? "'" : ", '") + name + "'";
      std::string known;
      for (const auto& name : joint_names) known += (known.empty() ? "'" : ", '") + name + "'";
      throw ConfigError("unknown joints [" + text + "]; the model has [" + known + "]");
    }
    VectorXd out(joint_names.size());
    for (size_t i = 0; i < joint_names.size(); ++i) {
      const auto it = joints.find(joint_names[i]);
      out[i] = it == joints.end() ? 0.0 : it->second;
    }
    return out;
  }

  int joint_index(const std::string& name, const char* setting) const {
    const auto it = std::find(joint_names.begin(), joint_names.end(), name);
    if (it == joint_names.end())
      throw ConfigError(std::string(setting) + " = '" + name + "' is not a joint of the model");
    return static_cast<int>(it - joint_names.begin());
  }

  IkTargets targets(const Vector3d& com_m, const FootPose& left, const FootPose& right, double left_weight = 1.0,
                    double right_weight = 1.0, double lean_rad = 0.0) const {
    const Eigen::Matrix3d waist = sole_rotation(mean_angle(left.yaw_rad, right.yaw_rad), 0.0);
    IkTargets t;
    t.com_position_m = com_m;
    t.left_sole = foot_se3(left);
    t.right_sole = foot_se3(right);
    t.torso_rotation = lean_rad == 0.0 ? waist : Eigen::Matrix3d(waist * pitch(lean_rad));
    t.waist_rotation = waist;
    t.left_weight = left_weight;
    t.right_weight = right_weight;
    return t;
  }

  ControllerOutput output(const IkResult& result, const VectorXd& v, const FootPose& left, const FootPose& right,
                          bool agrees) const {
    ControllerOutput out;
    const int n = static_cast<int>(joint_names.size());
    out.joint_positions_rad = result.q.tail(n);
    out.joint_velocities_radps = v.tail(n);
    out.errors = result.errors;
    out.q = result.q;
    out.v = v;
    out.left_sole = left;
    out.right_sole = right;
    out.left_on_ground = state->feet[0].on_ground;
    out.right_on_ground = state->feet[1].on_ground;
    out.ik_iterations = result.iterations;
    out.phase_agrees = agrees;
    return out;
  }

  std::pair<FootPose, FootPose> standing_feet(const std::optional<VectorXd>& posture) {
    const VectorXd joints = posture ? *posture : ik.reference_posture_rad();
    const TaskKinematics kin = ik.kinematics(configuration(joints, Pose{}), false);
    const Vector3d mid = 0.5 * (kin.left_sole.translation_m + kin.right_sole.translation_m);
    const Vector3d shift(-mid[0], -mid[1], -0.0);
    auto shifted = [&](const Pose& sole) {
      Pose p = sole;
      p.translation_m = sole.translation_m + shift;
      FootPose f = flat_pose(p);
      f.z_m = 0.0;
      return f;
    };
    return {shifted(kin.left_sole), shifted(kin.right_sole)};
  }

  // The heading correction at t_s (controller.py's _heading).
  HeadingCorrection heading(double t_s, bool plan_runs, const GaitSchedule& schedule,
                            const std::optional<SupportFeedback>& feedback, const Plan& plan) {
    if (!params.heading_time_constant_s || !plan_runs) return HeadingCorrection{};
    State& s = *state;
    const Support side = schedule.support;
    if (schedule.phase == GaitPhase::single && (side == Support::left || side == Support::right) && feedback &&
        s.feet[side == Support::left ? 0 : 1].on_ground) {
      const int i = side == Support::left ? 0 : 1;
      const double measured = feedback->sole_yaw_rad[i];
      if (std::isfinite(measured)) {
        const FootPose& foot = s.feet[i].pose;
        // a stance reached by a flight also anchors the IK's world at the measured sole
        const Vector2d& position = feedback->sole_position_m[i];
        std::optional<Vector2d> anchor;
        if (runs_at(plan, schedule.step_index) && position.allFinite()) anchor = position;
        s.heading = s.heading.toward(measured - foot.yaw_rad, Vector2d(foot.x_m, foot.y_m),
                                     std::max(t_s - s.t_s, 0.0), *params.heading_time_constant_s, anchor);
      }
    }
    return s.heading;
  }

  // In a flight, the sole targets turned against the measured base pitch error (attitude.hpp).
  void attitude_corrected(std::array<FootPose, 2>& poses, const Vector3d& com_m,
                          const std::optional<SupportFeedback>& feedback) const {
    if (params.flight_attitude_gain == 0.0 || !feedback || !std::isfinite(feedback->base_pitch_rad)) return;
    const double error_rad = params.flight_attitude_gain *
                             (feedback->base_pitch_rad - base_pitch_rad(state->q.segment<4>(3)));
    for (FootPose& pose : poses) pose = turned_against_pitch(pose, com_m, error_rad);
  }

  // The CoM reference shifted by the running stabiliser's offset (controller.py's _stabilised).
  void stabilised(double t_s, bool standing, const GaitSchedule& schedule, Vector3d& com_m, Vector3d& com_mps,
                  const std::optional<SupportFeedback>& feedback) {
    if (!params.stabiliser) return;
    State& s = *state;
    if (standing && s.ran) {  // standing after a run: the offset it ended with holds
      com_m += Vector3d(s.com_offset_m[0], s.com_offset_m[1], 0.0);
      return;
    }
    const bool supported = s.ran && (schedule.phase == GaitPhase::single || schedule.phase == GaitPhase::double_support);
    const double dt = std::max(t_s - s.t_s, 0.0);
    const Vector2d before = s.com_offset_m;
    s.com_offset_m = offset_step(*params.stabiliser, before, supported ? feedback : std::nullopt, dt);
    const Vector2d rate = dt > 0.0 ? Vector2d((s.com_offset_m - before) / dt) : Vector2d::Zero();
    com_m += Vector3d(s.com_offset_m[0], s.com_offset_m[1], 0.0);
    com_mps += Vector3d(rate[0], rate[1], 0.0);
  }

  // The feedback's horizontal vectors in the IK's world (the stabiliser uses differences only).
  static std::optional<SupportFeedback> turned(const std::optional<SupportFeedback>& feedback,
                                               const HeadingCorrection& heading) {
    if (!feedback || heading.yaw_rad == 0.0) return feedback;
    SupportFeedback f = *feedback;
    f.com_position_m = heading.vector(f.com_position_m);
    f.cop_m = heading.vector(f.cop_m);
    f.zmp_ref_m = heading.vector(f.zmp_ref_m);
    f.com_ref_position_m = heading.vector(f.com_ref_position_m);
    return f;
  }

  // While the plan runs, the arm swing moves the shoulder pitch joints in the IK state; their
  // rates over this tick (rad/s), none without an arm swing (controller.py's _swing_arms).
  std::optional<VectorXd> swing_arms(const Plan& plan, int step_index, const FootPose& left, const FootPose& right) {
    if (!params.arm_swing) return std::nullopt;
    const ArmSwing& arms = *params.arm_swing;
    const std::pair<double, double> offsets =
        runs_at(plan, step_index) ? arm_offsets_rad(arms, left, right) : std::pair<double, double>{0.0, 0.0};
    VectorXd& q = state->q;
    const VectorXd& reference = ik.reference_posture_rad();
    const double delta_s = params.delta_s;
    VectorXd rates(2);
    const double offset[2] = {offsets.first, offsets.second};
    for (int i = 0; i < 2; ++i) {
      const int joint = arm_joints[i];
      const double before = q[7 + joint];
      q[7 + joint] = arm_toward(arms, q[7 + joint], reference[joint] + offset[i], delta_s);
      rates[i] = (q[7 + joint] - before) / delta_s;
    }
    return rates;
  }

  // (pose, twist) of a rear foot lifting its heel in the double support (controller.py's _heel_lift).
  std::optional<std::pair<FootPose, Twist>> heel_lift(double t_s, const Plan& plan, const GaitSchedule& schedule,
                                                      int side, const FootPose& pose) const {
    const int j = schedule.step_index;
    const auto& steps = plan.footsteps;
    if (!params.toe_off_foot_length_m || schedule.phase != GaitPhase::double_support ||
        j + 1 >= static_cast<int>(steps.size()) || steps[j].side != kSides[side])
      return std::nullopt;
    const Footstep& next = steps[j + 1];
    if (!(steps_down(pose.z_m, next.z_m) ||
          (params.crouch_heel_lift_below_m &&
           crouched(pose.z_m, next.z_m + next.com_height_m, *params.crouch_heel_lift_below_m))))
      return std::nullopt;
    const double length_m = *params.toe_off_foot_length_m;
    const FootPose& front = state->feet[1 - side].pose;  // landed: the ZMP slides there
    const std::optional<double> start_s = heel_lift_start_s(
        pose, front.x_m, front.y_m, steps[j].start_s + steps[j].single_support_s, steps[j].end_s(), length_m);
    if (!start_s) return std::nullopt;
    const auto [lifted, rate] = heel_lift_motion(pose, t_s, *start_s, steps[j].end_s(), length_m);
    return std::make_pair(lifted, foot_twist(lifted, rate));
  }

  // The landing pose of a swing foot in the IK's world (a plan footstep turned by heading).
  FootPose target_pose(const Plan& plan, const std::optional<int>& index, int step_index,
                       const std::optional<FootPose>& next_footstep, const FootState& foot,
                       const HeadingCorrection& heading) const {
    if (!index) return foot.on_ground ? foot.pose : foot.swing->target;
    if (*index == step_index + 1 && next_footstep) return heading.pose(*next_footstep);
    const Footstep& step = plan.footsteps[*index];
    return heading.pose(FootPose{step.x_m, step.y_m, step.z_m, step.yaw_rad, step.slope_rad});
  }
};

KinematicController::KinematicController(const KinematicRobot& robot, const KinematicParams& params) {
  params.validate();
  std::vector<std::string> names;
  for (size_t i = 1; i < robot.model.joints.size(); ++i) names.push_back(robot.model.joints[i].name);
  impl_ = std::make_unique<Impl>(robot, params, std::move(names));
  Impl& s = *impl_;
  if (static_cast<int>(s.joint_names.size()) != s.ik.nq() - 7)
    throw ConfigError("the model description's joints do not match its configuration");
  s.ik.set_reference_posture_rad(s.posture_vector(robot.initial_posture_rad));
  if (params.arm_swing)
    s.arm_joints = {s.joint_index(params.arm_swing->left_joint, "arm_swing.left_joint"),
                    s.joint_index(params.arm_swing->right_joint, "arm_swing.right_joint")};
}

KinematicController::~KinematicController() = default;
KinematicController::KinematicController(KinematicController&&) noexcept = default;
KinematicController& KinematicController::operator=(KinematicController&&) noexcept = default;

const KinematicParams& KinematicController::params() const { return impl_->params; }
const std::vector<std::string>& KinematicController::joint_names() const { return impl_->joint_names; }
double KinematicController::delta_s() const { return impl_->params.delta_s; }

Eigen::VectorXd KinematicController::posture_vector(const std::map<std::string, double>& joints) const {
  return impl_->posture_vector(joints);
}

std::pair<FootPose, FootPose> KinematicController::standing_feet(const std::optional<Eigen::VectorXd>& posture_rad) {
  return impl_->standing_feet(posture_rad);
}

ControllerOutput KinematicController::reset(const ResetOptions& start) {
  Impl& s = *impl_;
  const VectorXd joints = start.joint_positions_rad ? *start.joint_positions_rad : s.ik.reference_posture_rad();
  std::pair<FootPose, FootPose> defaults;
  if (!start.base_in_world) {
    defaults = s.standing_feet(start.joint_positions_rad);
  } else {
    const TaskKinematics kin = s.ik.kinematics(configuration(joints, *start.base_in_world), false);
    defaults = {flat_pose(kin.left_sole), flat_pose(kin.right_sole)};
  }
  const FootPose left = start.left_sole ? *start.left_sole : defaults.first;
  const FootPose right = start.right_sole ? *start.right_sole : defaults.second;
  Pose base;
  if (start.base_in_world) {
    base = *start.base_in_world;
  } else {
    const TaskKinematics kin = s.ik.kinematics(configuration(joints, Pose{}), false);
    const Vector3d mid_model = 0.5 * (kin.left_sole.translation_m + kin.right_sole.translation_m);
    const Vector3d mid_world = 0.5 * (Vector3d(left.x_m, left.y_m, left.z_m) + Vector3d(right.x_m, right.y_m, right.z_m));
    base.rotation = sole_rotation(mean_angle(left.yaw_rad, right.yaw_rad), 0.0);
    base.translation_m = mid_world - base.rotation * mid_model;
  }
  const VectorXd q = configuration(joints, base);
  Vector3d com_m;
  if (start.com_position_m) {
    com_m = *start.com_position_m;
  } else {
    const TaskKinematics kin = s.ik.kinematics(q, false);
    com_m = Vector3d(0.5 * (left.x_m + right.x_m), 0.5 * (left.y_m + right.y_m), kin.com_m[2]);
  }
  s.state = Impl::State{};
  s.state->t_s = start.t_s;
  s.state->q = q;
  s.state->feet[0].pose = left;
  s.state->feet[1].pose = right;
  const IkResult result =
      s.ik.solve(q, s.targets(com_m, left, right), start.max_iterations, kResetTolerance, kResetTolerance);
  s.state->q = result.q;
  const VectorXd v = s.ik.velocities(result.kinematics, Vector3d::Zero(), Twist::Zero(), Twist::Zero());
  return s.output(result, v, left, right, true);
}

ControllerOutput KinematicController::step(double t_s, const Eigen::Vector3d& com_ref_position_m,
                                           const Eigen::Vector3d& com_ref_velocity_mps, const Plan& plan,
                                           const std::optional<FootPose>& next_footstep,
                                           const std::optional<PhaseInfo>& phase,
                                           const std::optional<SupportFeedback>& feedback) {
  Impl& s = *impl_;
  if (!s.state)
    throw ConfigError("KinematicController.step called before reset(): reset it on the robot's feet");
  Impl::State& st = *s.state;
  if (t_s < st.t_s - 1e-9)
    throw PlanError("step at t = " + fixed4(t_s) + " s after a tick at " + fixed4(st.t_s) +
                    " s: time must not go backwards (reset the controller to start over)");
  if (plan.footsteps.empty()) throw PlanError("the kinematic controller needs a plan with a footstep");
  const KinematicParams& p = s.params;
  const GaitSchedule schedule = gait_schedule(plan, t_s);
  // a plan that runs, or ran: the stop after a run too, also from a window of the plan that
  // starts past its running footsteps
  bool any_run = false;
  for (const Footstep& f : plan.footsteps) {
    st.ran = st.ran || (f.mode == Mode::run && f.start_s <= t_s + 1e-9);
    any_run = any_run || f.mode == Mode::run;
  }
  const bool plan_runs = st.ran || any_run;
  const HeadingCorrection heading = s.heading(t_s, plan_runs, schedule, feedback, plan);
  Vector3d com_m = heading.point(com_ref_position_m);
  Vector3d com_mps = heading.vector(com_ref_velocity_mps);
  std::array<FootPose, 2> poses;
  std::array<Twist, 2> twists;
  std::array<double, 2> weights{1.0, 1.0};
  for (int side = 0; side < 2; ++side) {
    Impl::FootState& foot = st.feet[side];
    const FootSchedule& wanted = schedule.foot(kSides[side]);
    if (wanted.in_air) {
      const FootPose target = s.target_pose(plan, wanted.target_index, schedule.step_index, next_footstep, foot, heading);
      if (foot.on_ground) {
        // lift off at the plan's instant if it lies within the last tick, else now
        double liftoff_s = t_s - wanted.liftoff_s <= p.delta_s ? wanted.liftoff_s : t_s;
        liftoff_s = std::min(liftoff_s, t_s);
        const FootPose start = foot.lifted ? *foot.lifted : foot.pose;
        // a running take-off leaves the ground with the body and lands falling as it does
        const bool flight = schedule.phase == GaitPhase::flight;
        const double rise_mps = flight ? std::max(0.0, com_mps[2]) : 0.0;
        const double toe_down_rad = flight ? kRunningSwingToeDownRad : 0.0;
        foot.swing = plan_swing(start, target, liftoff_s, wanted.touchdown_s, p.swing_height_m, s.clearance_ptr(),
                                rise_mps, -rise_mps, toe_down_rad);
        foot.on_ground = false;
        foot.lifted.reset();
      } else if (foot.swing->target != target || std::abs(foot.swing->touchdown_s - wanted.touchdown_s) > 1e-9) {
        foot.swing = retarget_swing(*foot.swing, t_s, target, wanted.touchdown_s);
      }
      const SwingSample sample = foot.swing->sample(t_s);
      poses[side] = sample.pose;
      twists[side] = foot_twist(sample.pose, sample.velocity);
      weights[side] = swing_weight(t_s, *foot.swing);
    } else {
      if (!foot.on_ground) {  // landing: stay where the swing put the foot
        foot.pose = foot.swing->sample(t_s).pose;
        foot.swing.reset();
        foot.on_ground = true;
      }
      poses[side] = foot.pose;
      twists[side] = Twist::Zero();
      const auto lifted = s.heel_lift(t_s, plan, schedule, side, foot.pose);
      foot.lifted.reset();
      if (lifted) {
        poses[side] = lifted->first;
        twists[side] = lifted->second;
        foot.lifted = lifted->first;
      }
    }
  }
  if (schedule.phase == GaitPhase::flight) s.attitude_corrected(poses, com_m, feedback);
  // the chest leans toward the lean of the plan's height at a bounded rate; a plan that runs
  // keeps the trunk upright
  const double lean_target_rad = !p.crouch_lean || plan_runs
                                     ? 0.0
                                     : lean_rad(*p.crouch_lean, plan_height_m(plan, schedule.step_index, t_s));
  const double max_change_rad = kLeanRateRadps * std::max(t_s - st.t_s, 0.0);
  const double lean = st.lean_rad + std::min(std::max(lean_target_rad - st.lean_rad, -max_change_rad), max_change_rad);
  st.lean_rad = lean;
  s.stabilised(t_s, standing_at(plan, schedule.step_index), schedule, com_m, com_mps, Impl::turned(feedback, heading));
  IkTargets targets = s.targets(com_m, poses[0], poses[1], weights[0], weights[1], lean);
  const std::optional<VectorXd> arm_rates =
      plan_runs ? s.swing_arms(plan, schedule.step_index, poses[0], poses[1]) : std::nullopt;
  if (arm_rates) targets.fixed_joints = s.arm_joints;
  const IkResult result = s.ik.solve(st.q, targets, p.iterations_per_tick, p.tolerance_m, p.tolerance_m);
  st.q = result.q;
  st.t_s = t_s;
  const VectorXd v = s.ik.velocities(result.kinematics, com_mps, twists[0], twists[1], weights[0], weights[1],
                                     targets.fixed_joints, arm_rates);
  const bool agrees = !phase || (phase->phase == schedule.phase &&
                                 (phase->support == schedule.support || schedule.support == Support::none) &&
                                 std::abs(phase->time_left_s - (schedule.phase_end_s - t_s)) <= p.delta_s + 1e-9);
  return s.output(result, v, poses[0], poses[1], agrees);
}

}  // namespace ismpc::kinematics
