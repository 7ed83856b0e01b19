"""IS-MPC parameters (paper sections 7 and 8), one typed dataclass per robot, overridable."""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import cached_property
from typing import Any

from ismpc.fmus.common.constants import GRAVITY_MPS2
from ismpc.fmus.common.errors import ConfigError


@dataclass(frozen=True)
class MpcParams:
    """Parameters of the two-stage IS-MPC. Units in the names."""

    mass_kg: float                  # m, total robot mass
    delta_s: float                  # sampling time
    control_horizon_s: float        # T_c = C delta
    preview_horizon_s: float        # T_p = P delta
    f_min_N: float                  # f_z^min of eq. (9) on flat ground
    zmp_box_x_m: float              # d_z,x: moving constraint region, eq. (13)
    zmp_box_y_m: float              # d_z,y
    kin_box_x_m: float              # d^0_a,x: kinematic admissible region, eq. (15)
    kin_box_y_m: float              # d^0_a,y
    lateral_displacement_m: float   # l of eq. (15)
    alpha_z: float = 1e-5           # QP-z weight on CoM vertical velocity
    beta_z: float = 1e-5            # QP-z weight on f_z increments (f_z in N)
    alpha_xy: float = 1.0           # QP-xy weight on ZMP increments
    beta_xy: float = 1e4            # QP-xy weight on footstep deviation from the plan
    kin_sigma: float = 0.5          # sigma of the height-dependent kinematic box
    kin_max_step_height_m: float = 0.25   # Delta z_f^max
    swing_speed_max_mps: float = 4.0      # v_sw^max of eq. (16)
    friction_coefficient: float = 1.0     # mu, raises f_min on tilted patches (section 9)
    max_footsteps: int = 4          # F: adaptable footsteps in the control horizon (fixed workspace size)
    solver: str = "proxqp"          # "proxqp" (warm-started dense workspace) or any qpsolvers name
    footstep_adaptation: bool = True     # False pins footsteps to the plan (for comparison runs)
    swing_zmp_gain_m_per_mps2: float = 0.0   # k: the CoP's shift per swing foot acceleration (swing_momentum.py)
    gravity_mps2: float = GRAVITY_MPS2

    def __post_init__(self) -> None:
        for name in ("mass_kg", "delta_s", "control_horizon_s", "preview_horizon_s",
                     "zmp_box_x_m", "zmp_box_y_m", "kin_box_x_m", "kin_box_y_m"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"mpc.{name} must be positive, got {getattr(self, name)!r}")
        if self.preview_horizon_s < self.control_horizon_s:
            raise ConfigError("mpc.preview_horizon_s must be >= mpc.control_horizon_s")
        if self.f_min_N < 0:
            raise ConfigError(f"mpc.f_min_N must be >= 0, got {self.f_min_N!r}")
        if self.max_footsteps < 1:
            raise ConfigError("mpc.max_footsteps must be >= 1")

    @cached_property
    def C(self) -> int:
        """Control horizon in samples."""
        return int(round(self.control_horizon_s / self.delta_s))

    @cached_property
    def P(self) -> int:
        """Preview horizon in samples."""
        return int(round(self.preview_horizon_s / self.delta_s))

    def with_overrides(self, overrides: dict[str, Any]) -> "MpcParams":
        """A copy with some fields replaced; unknown names raise ConfigError listing the valid ones."""
        names = {f.name for f in fields(self)}
        unknown = sorted(set(overrides) - names)
        if unknown:
            raise ConfigError(f"unknown mpc parameter(s) {unknown}; valid: {sorted(names)}")
        return replace(self, **overrides)


# Paper section 7 (HRP-4, 38.06 kg model) and section 8 (OP3, 3.15 kg model).
HRP4_MPC = MpcParams(
    mass_kg=38.06, delta_s=0.01, control_horizon_s=0.7, preview_horizon_s=1.8, f_min_N=114.0,
    zmp_box_x_m=0.08, zmp_box_y_m=0.08, kin_box_x_m=1.0, kin_box_y_m=0.12,
    lateral_displacement_m=0.25, alpha_z=1e-5, beta_z=1e-5, alpha_xy=1.0, beta_xy=1e4,
    swing_speed_max_mps=4.0, kin_max_step_height_m=0.25,
)
OP3_MPC = MpcParams(
    mass_kg=3.15, delta_s=0.025, control_horizon_s=0.7, preview_horizon_s=1.8, f_min_N=5.0,
    zmp_box_x_m=0.05, zmp_box_y_m=0.05, kin_box_x_m=0.3, kin_box_y_m=0.05,
    lateral_displacement_m=0.1, alpha_z=1e-5, beta_z=1e-5, alpha_xy=1.0, beta_xy=1e4,
    swing_speed_max_mps=1.0, kin_max_step_height_m=0.08,
)
DEFAULT_MPC = {"hrp4": HRP4_MPC, "op3": OP3_MPC}
