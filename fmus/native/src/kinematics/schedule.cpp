// The gait schedule of a plan (schedule.hpp), as ismpc/fmus/kinematics/schedule.py.
#include "ismpc/kinematics/schedule.hpp"

namespace ismpc::kinematics {

namespace {

// Index of the step containing t_s (start_s <= t < end_s), 0 before the plan, none after it.
std::optional<int> current_step_index(const Plan& plan, double t_s) {
  const auto& steps = plan.footsteps;
  if (t_s < steps[0].start_s) return 0;
  for (int i = 0; i < static_cast<int>(steps.size()); ++i)
    if (t_s < steps[i].end_s()) return i;
  return std::nullopt;
}

GaitSchedule with_feet(int j, GaitPhase phase, Support support, Side support_side, const FootSchedule& on_support,
                       const FootSchedule& on_other, double phase_end_s) {
  GaitSchedule g{j, phase, support, on_support, on_other, phase_end_s};
  if (support_side == Side::right) std::swap(g.left, g.right);
  return g;
}

}  // namespace

double landing_time_s(const Footstep& step) {
  return step.mode == Mode::walk ? step.start_s + step.single_support_s : step.end_s();
}

GaitSchedule gait_schedule(const Plan& plan, double t_s) {
  t_s = t_s + kScheduleTimeToleranceS;
  const auto& steps = plan.footsteps;
  const int n = static_cast<int>(steps.size());
  const std::optional<int> index = current_step_index(plan, t_s);
  const FootSchedule ground;
  if (!index) return GaitSchedule{n, GaitPhase::double_support, Support::both, ground, ground};
  if (t_s < steps[0].start_s)  // the plan has not started: stand
    return GaitSchedule{0, GaitPhase::double_support, Support::both, ground, ground, steps[0].start_s};
  const int j = *index;
  const Footstep& step = steps[j];
  const double single_end_s = step.start_s + step.single_support_s;
  const double phase_end_s = t_s < single_end_s ? single_end_s : step.end_s();
  if (step.side == Side::both) {
    const GaitPhase phase = t_s < single_end_s ? GaitPhase::single : GaitPhase::double_support;
    return GaitSchedule{j, phase, Support::both, ground, ground, phase_end_s};
  }
  const Support support = step.side == Side::left ? Support::left : Support::right;
  FootSchedule toward_next{true, step.start_s, landing_time_s(step), std::nullopt};
  if (j + 1 < n) toward_next.target_index = j + 1;
  if (t_s < single_end_s)
    return with_feet(j, GaitPhase::single, support, step.side, ground, toward_next, phase_end_s);
  if (step.mode == Mode::walk) return GaitSchedule{j, GaitPhase::double_support, Support::both, ground, ground, phase_end_s};
  // flight: the support foot lifts off toward footstep j + 2
  FootSchedule ahead{true, single_end_s, 0.0, std::nullopt};
  if (j + 2 < n) {
    ahead.touchdown_s = landing_time_s(steps[j + 1]);
    ahead.target_index = j + 2;
  } else {
    ahead.touchdown_s = step.end_s() + step.end_s() - step.start_s;
  }
  return with_feet(j, GaitPhase::flight, Support::none, step.side, ahead, toward_next, phase_end_s);
}

}  // namespace ismpc::kinematics
