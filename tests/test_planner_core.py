"""Planner parameters, step timing (paper section 6) and the elevation map."""
import math

import pytest

from ismpc.fmus.common.errors import ConfigError, PlanError
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.planner import (CommandSchedule, ElevationMap, VelocityCommand,
                                hrp4_planner_params, op3_planner_params, step_timing)
from ismpc.fmus.planner.elevation import footprint_corners_m, footprint_half_extents_m

PAPER_73 = hrp4_planner_params(time_quantum_s=0.0)   # alpha 0.4, T_bar 0.9, L_bar 0.3, L_max 0.35
FOOT = (0.22, 0.12)


# -- step timing ---------------------------------------------------------------------------
def test_paper_walking_numbers():
    t = step_timing(0.3, PAPER_73)
    assert (round(t.duration_s, 3), round(t.length_m, 3), t.mode) == (0.943, 0.283, "walk")


def test_paper_running_numbers():
    t = step_timing(1.15, PAPER_73)
    assert (round(t.duration_s, 3), round(t.length_m, 3), t.mode) == (0.426, 0.490, "run")


def test_phase_split_and_length_over_duration_is_the_speed():
    for v in (0.0, 0.1, 0.3, 0.6, 1.15, 2.0):
        t = step_timing(v, PAPER_73)
        assert t.single_support_s + t.transition_s == pytest.approx(t.duration_s, abs=1e-12)
        assert t.transition_s == pytest.approx(PAPER_73.double_support_fraction * t.duration_s)
        assert t.length_m == pytest.approx(v * t.duration_s, abs=1e-12)
        assert t.mode == ("run" if t.length_m > PAPER_73.L_max_m else "walk")


def test_standing_still_steps_in_place_at_the_longest_duration():
    t = step_timing(0.0, PAPER_73)
    assert t.length_m == 0.0 and t.mode == "walk"
    assert t.duration_s == pytest.approx(0.9 * (0.4 + 0.3 / 0.9) / 0.4)
    assert step_timing(0.3, PAPER_73).duration_s < t.duration_s   # faster: shorter steps in time


def test_cruise_speed_gives_the_cruise_step():
    v_bar = PAPER_73.v_bar_mps
    t = step_timing(v_bar, PAPER_73)
    assert t.duration_s == pytest.approx(0.9) and t.length_m == pytest.approx(0.3)


def test_quantised_phases_are_multiples_and_keep_the_speed():
    p = hrp4_planner_params(time_quantum_s=0.01)
    t = step_timing(0.3, p)
    for value in (t.single_support_s, t.transition_s):
        assert abs(value / 0.01 - round(value / 0.01)) < 1e-9
    assert t.duration_s == pytest.approx(0.94)            # the paper's reported 0.94 s
    assert t.length_m / t.duration_s == pytest.approx(0.3)


# -- parameters ----------------------------------------------------------------------------
def test_robot_defaults():
    h = hrp4_planner_params()
    assert (h.alpha, h.T_bar_s, h.L_bar_m, h.L_max_m, h.double_support_fraction) == (0.4, 0.9, 0.3, 0.35, 0.25)
    assert (h.foot_distance_m, h.foot_length_m, h.foot_width_m) == (0.25, 0.22, 0.12)
    o = op3_planner_params()
    assert (o.alpha, o.T_bar_s, o.L_bar_m, o.L_max_m) == (0.4, 0.6, 0.07, 0.15)
    assert (o.foot_distance_m, o.foot_length_m, o.foot_width_m) == (0.09, 0.127, 0.078)
    # paper 8: 0.12 m/s walks (L below L_max)
    assert step_timing(0.12, op3_planner_params(time_quantum_s=0.0)).mode == "walk"


@pytest.mark.parametrize("field, value", [
    ("alpha", 0.0), ("T_bar_s", -1.0), ("L_max_m", 0.0), ("double_support_fraction", 1.0),
    ("foot_width_m", 0.0), ("min_com_height_m", 0.9), ("first_support_side", "both"),
    ("overhang_margin_steps", -1), ("head_clearance_m", -0.1),
])
def test_invalid_parameters_are_rejected_with_the_field_name(field, value):
    with pytest.raises(ConfigError, match=field):
        hrp4_planner_params(**{field: value})


def test_overrides_reject_unknown_names():
    assert hrp4_planner_params().with_overrides({"alpha": 0.5}).alpha == 0.5
    with pytest.raises(ConfigError, match="valid"):
        hrp4_planner_params().with_overrides({"alpah": 0.5})


def test_command_schedule_lookup_and_validation():
    s = CommandSchedule([VelocityCommand(0.0, 0.3), VelocityCommand(16.0, 1.15, com_height_m=0.7)])
    assert s.at(-1.0).vx_mps == 0.3 and s.at(15.99).vx_mps == 0.3 and s.at(16.0).vx_mps == 1.15
    assert s.at(16.0).com_height_m == 0.7
    with pytest.raises(ConfigError, match="increasing"):
        CommandSchedule([VelocityCommand(1.0), VelocityCommand(1.0)])
    with pytest.raises(ConfigError):
        CommandSchedule([])


# -- elevation map -------------------------------------------------------------------------
def test_empty_terrain_is_infinite_flat_ground():
    m = ElevationMap(Terrain())
    assert m.height_at_m(123.0, -45.0) == 0.0 and m.slope_at_rad(5.0, 5.0) == 0.0
    assert m.fits(1e3, 1e3, 0.3, FOOT)
    assert m.footstep_region(1.0, 2.0, 0.0, FOOT) is None


def test_patch_and_ramp_heights_and_slopes():
    slope = math.radians(8.0)
    m = ElevationMap(Terrain(patches=(Patch((-1.0, 1.0), (-1.0, 1.0), 0.0),
                                      Patch((2.0, 3.0), (-1.0, 1.0), math.tan(slope))),
                             ramps=(Ramp((1.0, 2.0), (-1.0, 1.0), 0.0, 8.0),)))
    assert m.height_at_m(0.5, 0.0) == 0.0
    assert m.height_at_m(1.5, 0.3) == pytest.approx(0.5 * math.tan(slope))
    assert m.slope_at_rad(1.5, 0.3) == pytest.approx(slope) and m.slope_at_rad(2.5, 0.0) == 0.0
    with pytest.raises(PlanError, match="no ground"):
        m.height_at_m(5.0, 0.0)
    assert m.fits(1.5, 0.0, 0.0, FOOT) and not m.fits(1.0, 0.0, 0.0, FOOT)   # across the ramp foot
    assert not m.fits(0.0, 0.98, 0.0, FOOT)                                   # over the side edge


def test_footprint_geometry_at_yaw():
    corners = footprint_corners_m(1.0, 2.0, math.pi / 2, FOOT)
    assert corners[:, 0].max() - corners[:, 0].min() == pytest.approx(0.12)
    assert corners[:, 1].max() - corners[:, 1].min() == pytest.approx(0.22)
    hx, hy = footprint_half_extents_m(math.pi / 4, FOOT)
    assert hx == pytest.approx(hy) == pytest.approx((0.11 + 0.06) / math.sqrt(2))


def test_region_is_the_patch_shrunk_by_the_footprint():
    m = ElevationMap(Terrain(patches=(Patch((0.0, 1.0), (-0.5, 0.5), 0.1),)))
    r = m.footstep_region(0.4, 0.1, 0.0, FOOT)
    assert (r.x_min_m, r.x_max_m, r.y_min_m, r.y_max_m) == pytest.approx((0.11, 0.89, -0.44, 0.44))
    for x in (r.x_min_m, r.x_max_m):       # every centre in the region keeps the foot on the patch
        for y in (r.y_min_m, r.y_max_m):
            assert m.fits(x, y, 0.0, FOOT)
    assert not m.fits(r.x_max_m + 0.01, 0.0, 0.0, FOOT)


def test_fit_toward_moves_back_until_inside():
    m = ElevationMap(Terrain(patches=(Patch((-1.0, 1.0), (-1.0, 1.0), 0.0), Patch((1.0, 2.0), (-1.0, 1.0), 0.1))))
    x, y = m.fit_toward(1.05, 0.1, 0.0, (0.7, 0.1), FOOT)
    assert y == pytest.approx(0.1) and x == pytest.approx(1.0 - 0.11, abs=1e-9)   # first fitting point
    assert m.footprint_surface(x, y, 0.0, FOOT).z_m == 0.0
    assert m.footprint_surface(1.11, 0.1, 0.0, FOOT).z_m == 0.1     # flush on the upper side
    assert m.fit_toward(1.05, 0.1, 0.0, (1.04, 0.1), FOOT) is None  # no point of the segment fits


def test_overhang_lookup_over_an_interval():
    m = ElevationMap(Terrain(overhangs=(Overhang((3.0, 3.6), (-1.5, 1.5), (1.25, 1.6)),
                                        Overhang((3.4, 4.0), (-1.5, 1.5), (1.10, 1.6)))))
    assert m.overhang_bottom_m(0.0, 2.9) is None
    assert m.overhang_bottom_m(2.9, 3.1) == 1.25
    assert m.overhang_bottom_m(3.3, 3.5) == 1.10
    assert m.overhang_bottom_m(3.0, 3.2, 2.0, 3.0) is None    # beside it
