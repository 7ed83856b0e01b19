"""A riser closer than a foot length: the planner must step onto it, not stand at its edge."""
from ismpc.fmus.common.terrain import Patch, Terrain
from ismpc.fmus.planner import CommandSchedule, StartFeet, VelocityCommand, VelocityPlanner, op3_planner_params
from ismpc.fmus.planner.elevation import ElevationMap


def test_short_steps_climb_a_riser_instead_of_stalling():
    terrain = Terrain(patches=(Patch((-0.5, 1.3), (-0.5, 0.5), 0.0), Patch((1.3, 4.0), (-0.5, 0.5), 0.02)))
    params = op3_planner_params(preview_horizon_s=40.0)
    planner = VelocityPlanner(params, terrain)
    plan = planner.plan_from_standing(0.0, StartFeet(), CommandSchedule((VelocityCommand(0.0, 0.12),)))
    xs = [f.x_m for f in plan.footsteps]
    assert max(xs) > 2.5                                    # it went on past the riser
    emap = ElevationMap(terrain)
    for f in plan.footsteps[1:]:
        assert emap.fits(f.x_m, f.y_m, f.yaw_rad, params.foot_size_m)   # every foot wholly on a patch
        assert f.z_m == (0.02 if f.x_m > 1.3 else 0.0)
    strides = [b.x_m - a.x_m for a, b in zip(plan.footsteps[1:], plan.footsteps[3:])]
    assert max(strides) <= 2 * 0.07 + params.L_max_m + 1e-9  # the forward fit is bounded
