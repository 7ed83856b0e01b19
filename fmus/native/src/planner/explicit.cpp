#include "ismpc/planner/explicit.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "ismpc/planner/com_height.hpp"

namespace ismpc::planner {

namespace {

constexpr double kTau = 6.28318530717958647692;

// Stance at the midpoint of the last footstep and the other foot's last one: the feet where the
// plan leaves them.
Footstep final_stand(const std::vector<Footstep>& steps, const ElevationMap& elevation,
                     const PlannerParams& p) {
  const Footstep& last = steps.back();
  const Footstep* other = nullptr;
  for (std::size_t i = steps.size() - 1; i-- > 0;)
    if (steps[i].side == other_side(last.side)) {
      other = &steps[i];
      break;
    }
  if (other == nullptr) throw PlanError("an explicit plan has no footstep of the other foot");
  Footstep f;
  f.x_m = 0.5 * (last.x_m + other->x_m);
  f.y_m = 0.5 * (last.y_m + other->y_m);
  f.z_m = 0.5 * (last.z_m + other->z_m);
  f.yaw_rad = last.yaw_rad + 0.5 * std::remainder(other->yaw_rad - last.yaw_rad, kTau);
  f.start_s = last.end_s();
  f.single_support_s = p.preview_horizon_s;
  f.transition_s = 0.0;
  f.mode = Mode::walk;
  f.com_height_m = last.com_height_m;
  f.side = Side::both;
  f.region = elevation.footstep_region(f.x_m, f.y_m, f.yaw_rad, foot_size_m(p));
  f.slope_rad = elevation.slope_at_rad(f.x_m, f.y_m);
  return f;
}

}  // namespace

void validate_spec(const FootstepSpec& spec, std::size_t index) {
  const std::string where = "footsteps[" + std::to_string(index) + "]";
  if (spec.single_support_s < 0 || spec.transition_s < 0 ||
      spec.single_support_s + spec.transition_s <= 0)
    throw PlanError(where + ": single_support_s and transition_s must be >= 0 with a positive sum");
  if (spec.com_height_m && !(*spec.com_height_m > 0))
    throw PlanError(where + ".com_height_m must be positive");
}

Plan explicit_plan(const std::vector<FootstepSpec>& specs, const StartFeet& start,
                   const Terrain& terrain, const PlannerParams& p, double t_s) {
  p.validate();
  for (std::size_t i = 0; i < specs.size(); ++i) validate_spec(specs[i], i);
  const ElevationMap elevation(terrain);
  double h0_m = p.com_height_m;
  if (!specs.empty() && specs[0].com_height_m) h0_m = *specs[0].com_height_m;
  Footstep stance = stance_footstep(t_s, start, elevation, p, h0_m);
  if (specs.empty()) {
    stance.single_support_s = p.preview_horizon_s;
    stance.transition_s = 0.0;
    return Plan({stance});
  }
  const FootstepSpec& first = specs[0];
  const double lateral_m = -std::sin(start.yaw_rad) * (first.x_m - start.x_m) +
                           std::cos(start.yaw_rad) * (first.y_m - start.y_m);
  const Side support_side = lateral_m > 0   ? Side::right
                            : lateral_m < 0 ? Side::left
                                            : p.first_support_side;
  std::vector<Footstep> steps{stance, foot_footstep(stance, support_side, elevation, p, stance.end_s(),
                                                    first.single_support_s, first.transition_s,
                                                    Mode::walk, h0_m)};
  std::vector<bool> given(2, first.com_height_m.has_value());
  Side side = support_side;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const FootstepSpec& spec = specs[i];
    side = other_side(side);
    const Surface* surface = elevation.footprint_surface(spec.x_m, spec.y_m, spec.yaw_rad, foot_size_m(p));
    if (surface == nullptr) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "footsteps[%zu] at (%.3f, %.3f) m: a %g x %g m foot there is not wholly on one "
                    "ground patch or ramp; move it inside a patch (or fix terrain.patches)",
                    i, spec.x_m, spec.y_m, p.foot_length_m, p.foot_width_m);
      throw PlanError(text);
    }
    Footstep f;
    f.x_m = spec.x_m;
    f.y_m = spec.y_m;
    f.z_m = surface->height_at_m(spec.x_m);
    f.yaw_rad = spec.yaw_rad;
    f.start_s = steps.back().end_s();
    f.single_support_s = spec.single_support_s;
    f.transition_s = spec.transition_s;
    f.mode = spec.mode;
    f.com_height_m = spec.com_height_m ? *spec.com_height_m : p.com_height_m;
    f.side = side;
    f.region = elevation.footstep_region(spec.x_m, spec.y_m, spec.yaw_rad, foot_size_m(p));
    f.slope_rad = surface->slope_rad;
    steps.push_back(f);
    given.push_back(spec.com_height_m.has_value());
  }
  steps.push_back(final_stand(steps, elevation, p));
  given.push_back(given.back());
  std::vector<double> nominal;
  for (const Footstep& f : steps) nominal.push_back(f.com_height_m);
  const std::vector<double> heights = com_heights_m(steps, nominal, elevation, p);
  for (std::size_t j = 0; j < steps.size(); ++j)
    if (!given[j]) steps[j].com_height_m = heights[j];
  return Plan(std::move(steps));
}

}  // namespace ismpc::planner
