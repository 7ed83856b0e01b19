// Bindings of the planner core (ismpc/planner/*.hpp) for ismpc.fmus.planner.
//
// Footsteps cross as 12-tuples (x_m, y_m, z_m, yaw_rad, start_s, single_support_s,
// transition_s, mode, com_height_m, side, region, slope_rad) with mode "walk"/"run", side
// "left"/"right"/"both" and region None or (x_min_m, x_max_m, y_min_m, y_max_m); plans as the
// class Plan (built once from footstep tuples, kept with the Python plan it stands for);
// terrains as (patches, ramps, overhangs) of tuples (x0, x1, y0, y1, z[, slope_deg | z_top]).
#include <nanobind/nanobind.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/common/terrain.hpp"
#include "ismpc/planner/com_height.hpp"
#include "ismpc/planner/commands.hpp"
#include "ismpc/planner/elevation.hpp"
#include "ismpc/planner/explicit.hpp"
#include "ismpc/planner/params.hpp"
#include "ismpc/planner/reach.hpp"
#include "ismpc/planner/stance.hpp"
#include "ismpc/planner/velocity_planner.hpp"
#include "ismpc/planner/window.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ismpc {
namespace {

using planner::ElevationMap;
using planner::PlannerParams;

using RegionT = std::array<double, 4>;
using PatchT = std::tuple<double, double, double, double, double>;
using RampT = std::tuple<double, double, double, double, double, double>;
using OverhangT = std::tuple<double, double, double, double, double, double>;
using TerrainT = std::tuple<std::vector<PatchT>, std::vector<RampT>, std::vector<OverhangT>>;
using StartT = std::tuple<double, double, double>;
using CommandT = std::tuple<double, double, double, double, std::optional<double>>;
using SpecT = std::tuple<double, double, double, double, std::string, double, std::optional<double>>;
using SurfaceT = std::tuple<double, double, double, double, double, double>;
using StopT = std::tuple<std::string, double, double, double, double>;

const char* const kStopNames[] = {"none", "riser", "overhang", "ramp", "gap"};

Mode mode_of(nb::handle h) {
  const std::string s = nb::cast<std::string>(h);
  if (s == "walk") return Mode::walk;
  if (s == "run") return Mode::run;
  throw PlanError("a footstep's mode must be 'walk' or 'run', got '" + s + "'");
}

Side side_of(const std::string& s) {
  if (s == "left") return Side::left;
  if (s == "right") return Side::right;
  if (s == "both") return Side::both;
  throw PlanError("a footstep's side must be 'left', 'right' or 'both', got '" + s + "'");
}

Footstep footstep_in(nb::handle h) {
  nb::tuple t = nb::borrow<nb::tuple>(h);
  if (t.size() != 12) throw PlanError("a footstep tuple has 12 entries");
  Footstep f;
  f.x_m = nb::cast<double>(t[0]);
  f.y_m = nb::cast<double>(t[1]);
  f.z_m = nb::cast<double>(t[2]);
  f.yaw_rad = nb::cast<double>(t[3]);
  f.start_s = nb::cast<double>(t[4]);
  f.single_support_s = nb::cast<double>(t[5]);
  f.transition_s = nb::cast<double>(t[6]);
  f.mode = mode_of(t[7]);
  f.com_height_m = nb::cast<double>(t[8]);
  f.side = side_of(nb::cast<std::string>(t[9]));
  if (!t[10].is_none()) {
    const RegionT r = nb::cast<RegionT>(t[10]);
    f.region = Region{r[0], r[1], r[2], r[3]};
  }
  f.slope_rad = nb::cast<double>(t[11]);
  return f;
}

std::vector<Footstep> footsteps_in(nb::handle seq) {
  std::vector<Footstep> out;
  for (nb::handle h : seq) out.push_back(footstep_in(h));
  return out;
}

nb::object region_out(const std::optional<Region>& r) {
  if (!r) return nb::none();
  return nb::make_tuple(r->x_min_m, r->x_max_m, r->y_min_m, r->y_max_m);
}

nb::tuple footstep_out(const Footstep& f) {
  return nb::make_tuple(f.x_m, f.y_m, f.z_m, f.yaw_rad, f.start_s, f.single_support_s,
                        f.transition_s, mode_name(f.mode), f.com_height_m, side_name(f.side),
                        region_out(f.region), f.slope_rad);
}

nb::list footsteps_out(const std::vector<Footstep>& steps) {
  nb::list out;
  for (const Footstep& f : steps) out.append(footstep_out(f));
  return out;
}

Terrain terrain_in(const TerrainT& t) {
  Terrain out;
  for (const auto& [x0, x1, y0, y1, z] : std::get<0>(t)) out.patches.push_back({{x0, x1}, {y0, y1}, z});
  for (const auto& [x0, x1, y0, y1, z, slope] : std::get<1>(t))
    out.ramps.push_back({{x0, x1}, {y0, y1}, z, slope});
  for (const auto& [x0, x1, y0, y1, z0, z1] : std::get<2>(t))
    out.overhangs.push_back({{x0, x1}, {y0, y1}, {z0, z1}});
  return out;
}

planner::StartFeet start_in(const StartT& s) {
  return {std::get<0>(s), std::get<1>(s), std::get<2>(s)};
}

std::optional<StopT> stop_out(const std::optional<planner::TerrainStop>& s) {
  if (!s) return std::nullopt;
  return StopT{kStopNames[static_cast<int>(s->kind)], s->x_m, s->y_m, s->value, s->limit};
}

// index of a surface of the map, or none
std::optional<std::size_t> surface_index(const ElevationMap& map, const planner::Surface* s) {
  if (s == nullptr) return std::nullopt;
  return static_cast<std::size_t>(s - map.surfaces().data());
}

}  // namespace
}  // namespace ismpc

using namespace ismpc;
using namespace ismpc::planner;

void bind_planner(nb::module_& m) {
  // -- parameters --------------------------------------------------------------------------
  nb::class_<PlannerParams> params(m, "PlannerParams", "The planner's parameters (params.hpp)");
  params.def(nb::init<>())
      .def_rw("alpha", &PlannerParams::alpha)
      .def_rw("T_bar_s", &PlannerParams::T_bar_s)
      .def_rw("L_bar_m", &PlannerParams::L_bar_m)
      .def_rw("L_max_m", &PlannerParams::L_max_m)
      .def_rw("foot_distance_m", &PlannerParams::foot_distance_m)
      .def_rw("foot_length_m", &PlannerParams::foot_length_m)
      .def_rw("foot_width_m", &PlannerParams::foot_width_m)
      .def_rw("com_height_m", &PlannerParams::com_height_m)
      .def_rw("head_clearance_m", &PlannerParams::head_clearance_m)
      .def_rw("min_com_height_m", &PlannerParams::min_com_height_m)
      .def_rw("double_support_fraction", &PlannerParams::double_support_fraction)
      .def_rw("initial_double_support_s", &PlannerParams::initial_double_support_s)
      .def_rw("preview_horizon_s", &PlannerParams::preview_horizon_s)
      .def_rw("overhang_margin_steps", &PlannerParams::overhang_margin_steps)
      .def_prop_rw(
          "first_support_side",
          [](const PlannerParams& p) { return std::string(side_name(p.first_support_side)); },
          [](PlannerParams& p, const std::string& s) { p.first_support_side = side_of(s); })
      .def_rw("time_quantum_s", &PlannerParams::time_quantum_s)
      .def_rw("max_step_height_m", &PlannerParams::max_step_height_m)
      .def_rw("friction_coefficient", &PlannerParams::friction_coefficient)
      .def_rw("max_command_accel_mps2", &PlannerParams::max_command_accel_mps2)
      .def("validate", &PlannerParams::validate);

  // -- plans -------------------------------------------------------------------------------
  nb::class_<Plan>(m, "Plan", "A footstep plan of the core (steps follow each other, no gaps)")
      .def("__init__", [](Plan* self, nb::handle steps) { new (self) Plan(footsteps_in(steps)); },
           "footsteps"_a)
      .def("__len__", [](const Plan& p) { return p.footsteps.size(); })
      .def("footsteps", [](const Plan& p) { return footsteps_out(p.footsteps); },
           "The footsteps as 12-tuples");
  m.def("current_index", &current_index, "plan"_a, "t_s"_a);
  m.def("support_at",
        [](const Plan& plan, double t_s) {
          const std::size_t j = current_index(plan, t_s);
          return std::make_pair(j, j + support_at(plan, t_s).size());
        },
        "plan"_a, "t_s"_a, "(first, end): plan[first:end] are the footsteps on the ground at t_s");
  m.def("window", &window, "plan"_a, "t_s"_a, "horizon_s"_a);

  // -- elevation map -----------------------------------------------------------------------
  nb::class_<ElevationMap>(m, "ElevationMap", "Ground surfaces and overhangs of a terrain")
      .def("__init__",
           [](ElevationMap* self, const TerrainT& t) { new (self) ElevationMap(terrain_in(t)); },
           "terrain"_a)
      .def("surfaces",
           [](const ElevationMap& e) {
             std::vector<SurfaceT> out;
             for (const Surface& s : e.surfaces())
               out.emplace_back(s.x_m[0], s.x_m[1], s.y_m[0], s.y_m[1], s.z_m, s.slope_rad);
             return out;
           },
           "(x0, x1, y0, y1, z_m, slope_rad) of each surface, the infinite ground first if any")
      .def("surface_at", [](const ElevationMap& e, double x, double y) {
             return surface_index(e, e.surface_at(x, y));
           }, "x_m"_a, "y_m"_a, "Index in surfaces() of the ground surface at (x, y); None")
      .def("height_at_m", &ElevationMap::height_at_m, "x_m"_a, "y_m"_a)
      .def("slope_at_rad", &ElevationMap::slope_at_rad, "x_m"_a, "y_m"_a)
      .def("footprint_surface",
           [](const ElevationMap& e, double x, double y, double yaw, const FootSize& size) {
             return surface_index(e, e.footprint_surface(x, y, yaw, size));
           },
           "x_m"_a, "y_m"_a, "yaw_rad"_a, "foot_size_m"_a)
      .def("fits", &ElevationMap::fits, "x_m"_a, "y_m"_a, "yaw_rad"_a, "foot_size_m"_a)
      .def("fit_toward", &ElevationMap::fit_toward, "x_m"_a, "y_m"_a, "yaw_rad"_a,
           "toward_xy_m"_a, "foot_size_m"_a)
      .def("footstep_region",
           [](const ElevationMap& e, double x, double y, double yaw, const FootSize& size) {
             return region_out(e.footstep_region(x, y, yaw, size));
           },
           "x_m"_a, "y_m"_a, "yaw_rad"_a, "foot_size_m"_a)
      .def("overhang_bottom_m", &ElevationMap::overhang_bottom_m, "x_min_m"_a, "x_max_m"_a,
           "y_min_m"_a, "y_max_m"_a);
  m.def("footprint_half_extents_m", &footprint_half_extents_m, "yaw_rad"_a, "foot_size_m"_a);
  m.def("footprint_corners_m", &footprint_corners_m, "x_m"_a, "y_m"_a, "yaw_rad"_a,
        "foot_size_m"_a);

  // -- commands ----------------------------------------------------------------------------
  nb::class_<CommandSchedule>(m, "CommandSchedule", "Velocity commands, t_s increasing")
      .def("__init__",
           [](CommandSchedule* self, const std::vector<CommandT>& commands) {
             std::vector<VelocityCommand> out;
             for (const auto& [t, vx, vy, yaw_rate, h] : commands)
               out.push_back(VelocityCommand{t, vx, vy, yaw_rate, h});
             new (self) CommandSchedule(std::move(out));
           },
           "commands"_a);

  // -- stance and step timing --------------------------------------------------------------
  m.def("side_sign", [](const std::string& side) { return side_sign(side_of(side)); }, "side"_a);
  m.def("other_side", [](const std::string& side) { return side_name(other_side(side_of(side))); },
        "side"_a);
  m.def("foot_of_centre_m",
        [](double x, double y, double yaw, const std::string& side, double d) {
          return foot_of_centre_m(x, y, yaw, side_of(side), d);
        },
        "x_m"_a, "y_m"_a, "yaw_rad"_a, "side"_a, "foot_distance_m"_a);
  m.def("centre_of_foot_m",
        [](double x, double y, double yaw, const std::string& side, double d) {
          return centre_of_foot_m(x, y, yaw, side_of(side), d);
        },
        "x_m"_a, "y_m"_a, "yaw_rad"_a, "side"_a, "foot_distance_m"_a);
  m.def("stance_footstep",
        [](double t_s, const StartT& start, const ElevationMap& e, const PlannerParams& p,
           double h_m) { return footstep_out(stance_footstep(t_s, start_in(start), e, p, h_m)); },
        "t_s"_a, "start"_a, "elevation"_a, "params"_a, "com_height_m"_a);
  m.def("foot_footstep",
        [](nb::handle stance, const std::string& side, const ElevationMap& e,
           const PlannerParams& p, double start_s, double ss, double tr, nb::handle mode,
           double h_m) {
          return footstep_out(foot_footstep(footstep_in(stance), side_of(side), e, p, start_s, ss,
                                            tr, mode_of(mode), h_m));
        },
        "stance"_a, "side"_a, "elevation"_a, "params"_a, "start_s"_a, "single_support_s"_a,
        "transition_s"_a, "mode"_a, "com_height_m"_a);
  m.def("step_timing",
        [](double v, const PlannerParams& p) {
          const StepTiming s = step_timing(v, p);
          return nb::make_tuple(s.duration_s, s.length_m, s.single_support_s, s.transition_s,
                                mode_name(s.mode));
        },
        "speed_mps"_a, "params"_a, "(duration_s, length_m, single_support_s, transition_s, mode)");

  // -- terrain stops and CoM height --------------------------------------------------------
  m.def("footstep_stop",
        [](nb::handle prev, double x, double y, double yaw, const ElevationMap& e,
           const PlannerParams& p) { return stop_out(footstep_stop(footstep_in(prev), x, y, yaw, e, p)); },
        "prev"_a, "x_m"_a, "y_m"_a, "yaw_rad"_a, "elevation"_a, "params"_a,
        "(kind, x_m, y_m, value, limit) or None");
  m.def("last_admissible_m",
        [](nb::handle prev, const Point& target, const Point& back, double yaw,
           const ElevationMap& e, const PlannerParams& p, double resolution_m) {
          return last_admissible_m(footstep_in(prev), target, back, yaw, e, p, resolution_m);
        },
        "prev"_a, "target"_a, "back"_a, "yaw_rad"_a, "elevation"_a, "params"_a,
        "resolution_m"_a = 0.005);
  m.def("overhang_caps_m",
        [](nb::handle steps, const ElevationMap& e, const PlannerParams& p) {
          return overhang_caps_m(footsteps_in(steps), e, p);
        },
        "footsteps"_a, "elevation"_a, "params"_a);
  m.def("com_heights_m",
        [](nb::handle steps, const std::vector<double>& nominal, const ElevationMap& e,
           const PlannerParams& p) { return com_heights_m(footsteps_in(steps), nominal, e, p); },
        "footsteps"_a, "nominal_m"_a, "elevation"_a, "params"_a);

  // -- planners ----------------------------------------------------------------------------
  nb::class_<VelocityPlanner>(m, "VelocityPlanner", "The velocity-driven planner (section 6)")
      .def("__init__",
           [](VelocityPlanner* self, const PlannerParams& p, const TerrainT& t) {
             new (self) VelocityPlanner(p, terrain_in(t));
           },
           "params"_a, "terrain"_a)
      .def("plan_from_standing",
           [](VelocityPlanner& v, double t_s, const StartT& start, const CommandSchedule& c) {
             return v.plan_from_standing(t_s, start_in(start), c);
           },
           "t_s"_a, "start"_a, "commands"_a)
      .def("plan",
           [](VelocityPlanner& v, double t_s, nb::handle support, const CommandSchedule& c) {
             return v.plan(t_s, footsteps_in(support), c);
           },
           "t_s"_a, "support"_a, "commands"_a)
      .def("stops",
           [](const VelocityPlanner& v) {
             std::vector<StopT> out;
             for (const TerrainStop& s : v.stops()) out.push_back(*stop_out(s));
             return out;
           },
           "The terrain stops of the last plan, first first")
      .def("elevation", &VelocityPlanner::elevation, nb::rv_policy::reference_internal);
  m.def("explicit_plan",
        [](const std::vector<SpecT>& specs, const StartT& start, const TerrainT& t,
           const PlannerParams& p, double t_s) {
          std::vector<FootstepSpec> out;
          for (const auto& [x, y, ss, tr, mode, yaw, h] : specs)
            out.push_back(FootstepSpec{x, y, ss, tr, mode_of(nb::str(mode.c_str())), yaw, h});
          return explicit_plan(out, start_in(start), terrain_in(t), p, t_s);
        },
        "specs"_a, "start"_a, "terrain"_a, "params"_a, "t_s"_a = 0.0);
}
