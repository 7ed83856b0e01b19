#include "ismpc/planner/window.hpp"

#include <algorithm>
#include <cstdio>

namespace ismpc::planner {

namespace {

constexpr double kEpsS = 1e-9;

bool is_final_stand(const Plan& plan, std::size_t index) {
  const Footstep& f = plan.footsteps[index];
  return index == plan.footsteps.size() - 1 && f.side == Side::both && f.transition_s == 0.0;
}

}  // namespace

std::size_t current_index(const Plan& plan, double t_s) {
  const auto& fs = plan.footsteps;
  char text[256];
  if (t_s < fs[0].start_s - kEpsS) {
    std::snprintf(text, sizeof text, "t_s = %.4f s is before the plan starts (%.4f s)", t_s,
                  fs[0].start_s);
    throw PlanError(text);
  }
  std::size_t j = 0;
  while (j + 1 < fs.size() && fs[j + 1].start_s <= t_s + kEpsS) ++j;
  if (t_s > fs[j].end_s() + kEpsS && !is_final_stand(plan, j)) {
    std::snprintf(text, sizeof text,
                  "the plan ends at %.4f s, before t_s = %.4f s: replan further ahead "
                  "(planner.preview_horizon_s) or end explicit footstep lists with a stand",
                  fs.back().end_s(), t_s);
    throw PlanError(text);
  }
  return j;
}

std::vector<Footstep> support_at(const Plan& plan, double t_s) {
  const std::size_t j = current_index(plan, t_s);
  const Footstep& f = plan.footsteps[j];
  const bool in_transition = t_s >= f.start_s + f.single_support_s - kEpsS;
  if (f.mode == Mode::walk && in_transition && j + 1 < plan.footsteps.size())
    return {f, plan.footsteps[j + 1]};
  return {f};
}

Plan window(const Plan& plan, double t_s, double horizon_s) {
  if (!(horizon_s >= 0)) throw PlanError("horizon_s must be >= 0");
  const auto& fs = plan.footsteps;
  const std::size_t j = current_index(plan, t_s);
  const double end_s = t_s + horizon_s;
  std::size_t k = j;
  while (k + 1 < fs.size() && fs[k + 1].start_s <= end_s + kEpsS) ++k;
  std::vector<Footstep> selected(fs.begin() + j, fs.begin() + std::min(k + 2, fs.size()));
  const std::size_t last_index = j + selected.size() - 1;
  Footstep& last = selected.back();
  if (last.end_s() < end_s - kEpsS) {
    if (!is_final_stand(plan, last_index)) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "the plan ends at %.4f s, before the window end %.4f s: plan with "
                    "planner.preview_horizon_s >= %g s",
                    last.end_s(), end_s, horizon_s);
      throw PlanError(text);
    }
    last.single_support_s = end_s - last.start_s - last.transition_s;
  }
  return Plan(std::move(selected));
}

Plan with_support_moved(const Plan& plan, double t_s, const MoveFeet& move_support) {
  const std::size_t j = current_index(plan, t_s);
  const std::size_t end = j + support_at(plan, t_s).size();
  const auto& steps = plan.footsteps;
  std::vector<Footstep> out(steps.begin(), steps.begin() + j);
  const std::vector<Footstep> moved =
      move_support(std::vector<Footstep>(steps.begin() + j, steps.begin() + end));
  out.insert(out.end(), moved.begin(), moved.end());
  out.insert(out.end(), steps.begin() + end, steps.end());
  return Plan(std::move(out));
}

}  // namespace ismpc::planner
