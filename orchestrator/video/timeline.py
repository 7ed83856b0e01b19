"""A run log as the state at any time: what one video frame shows.

State at t is that of the last message at or before t on each topic (the first one before any):
the plant's base pose, joints, CoM and measured CoP (/plant/state), the MPC's CoM, ZMP, phase
and adapted next footstep (/mpc/output), the plan window (/planner/plan), pushes acting and the
fall (/events). Logs of the point-mass model plant have no base pose nor joints: the robot is
then left out and the overlays alone show the gait.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from ismpc.fmus.common.terrain import Terrain
from ismpc.orchestrator.log.mcap_log import LogData
from ismpc.orchestrator.log.plots import planned_footsteps
from ismpc.orchestrator.log.topics import terrain_from_payload


@dataclass(frozen=True)
class Push:
    start_s: float
    end_s: float
    force_N: tuple[float, float, float]


@dataclass
class FrameState:
    """Everything one frame shows at time t_s (world frame, m; None: not logged)."""

    t_s: float
    base_position_m: np.ndarray | None
    base_quat_xyzw: np.ndarray | None
    joints_rad: dict[str, float]
    com_m: np.ndarray | None              # plant CoM (the MPC's own model for the model plant)
    cop_m: np.ndarray | None              # measured CoP; None in flight
    mpc_com_m: np.ndarray | None
    zmp_m: np.ndarray | None
    phase: str | None
    support: str | None
    next_footstep: tuple[float, float, float, float] | None   # adapted next footstep x, y, z, yaw
    plan: list[dict] = field(default_factory=list)            # plan window from the current
                                                              # support on (stances left out)
    taken: list[dict] = field(default_factory=list)           # footsteps stepped on up to t_s
    pushes: list[Push] = field(default_factory=list)          # pushes acting at t_s
    fall: tuple[float, str] | None = None                     # (time, reason) once fallen
    commanded_vx_mps: float | None = None


def end_s(step: dict) -> float:
    """End of a footstep's step (s): its single support and the transition after it."""
    return step["start_s"] + step["single_support_s"] + step["transition_s"]


def _array(value, n: int) -> np.ndarray | None:
    if not isinstance(value, list) or len(value) < n or any(v is None for v in value[:n]):
        return None
    return np.array(value[:n], float)


class Timeline:
    """The log's states, looked up by time (see the module docstring)."""

    def __init__(self, data: LogData):
        self.data = data
        info_items = data.get("/run/info", [])
        self.info: dict = info_items[0][1] if info_items else {}
        self.robot: str | None = self.info.get("robot")
        self.name: str = self.info.get("name") or ""
        self.terrain: Terrain = terrain_from_payload(self.info.get("terrain"))
        self.foot_size_m = (float(self.info.get("foot_length_m", 0.22)), float(self.info.get("foot_width_m", 0.12)))
        self._plant = data.get("/plant/state", [])
        self._mpc = data.get("/mpc/output", [])
        self._plans = data.get("/planner/plan", [])
        self._plant_t = [t for t, _ in self._plant]
        self._mpc_t = [t for t, _ in self._mpc]
        self._plan_t = [t for t, _ in self._plans]
        events = data.get("/events", [])
        self.pushes = [Push(t, t + float(p["data"].get("duration_s", 0.0)), tuple(p["data"]["force_N"]))
                       for t, p in events if p.get("kind") == "push" and "force_N" in (p.get("data") or {})]
        falls = [(t, p.get("detail", "")) for t, p in events if p.get("kind") == "fall"]
        self.fall: tuple[float, str] | None = falls[0] if falls else None
        times = self._plant_t or self._mpc_t
        self.start_s = 0.0
        self.end_s = float(times[-1]) if times else 0.0
        self.has_robot = any(_array(p.get("base_position_m"), 3) is not None and p.get("joint_positions_rad")
                             for _, p in self._plant[:1])
        self._com_t, self._com = self._com_series()

    @property
    def empty(self) -> bool:
        return not (self._plant or self._mpc)

    def _com_series(self) -> tuple[np.ndarray, np.ndarray]:
        items = self._plant if self._plant else self._mpc
        rows = [(t, _array(p.get("com_position_m"), 3)) for t, p in items]
        rows = [(t, c) for t, c in rows if c is not None]
        if not rows:
            return np.zeros(0), np.zeros((0, 3))
        return np.array([t for t, _ in rows]), np.array([c for _, c in rows])

    @staticmethod
    def _last(times: list[float], items: list, t_s: float):
        if not items:
            return None
        i = bisect.bisect_right(times, t_s + 1e-9) - 1
        return items[max(i, 0)][1]

    def com_track(self) -> tuple[np.ndarray, np.ndarray]:
        """(times, CoM positions (n, 3)) of the whole run, plant first, else the MPC's."""
        return self._com_t, self._com

    def headings(self) -> tuple[np.ndarray, np.ndarray]:
        """(times, heading yaw rad, unwrapped): of the base where logged, else of the support
        footstep of each plan."""
        rows = []
        for t, p in self._plant:
            q = _array(p.get("base_orientation_quat_xyzw"), 4)
            if q is not None:
                x, y, z, w = q
                rows.append((t, math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))))
        if not rows:
            rows = [(t, p["footsteps"][0]["yaw_rad"]) for t, p in self._plans if p.get("footsteps")]
        if not rows:
            return np.array([0.0]), np.array([0.0])
        return np.array([t for t, _ in rows]), np.unwrap([y for _, y in rows])

    def at(self, t_s: float) -> FrameState:
        plant = self._last(self._plant_t, self._plant, t_s) or {}
        mpc = self._last(self._mpc_t, self._mpc, t_s) or {}
        plan = self._last(self._plan_t, self._plans, t_s) or {}
        nxt = _array(mpc.get("next_footstep_m"), 3)
        yaw = mpc.get("next_footstep_yaw_rad")
        k = bisect.bisect_right(self._plan_t, t_s + 1e-9)
        taken = [s for s in planned_footsteps({"/planner/plan": self._plans[:max(k, 1)]})
                 if s["start_s"] <= t_s + 1e-9 and s.get("side") != "both"]
        com = _array(plant.get("com_position_m"), 3)
        return FrameState(
            t_s=t_s,
            base_position_m=_array(plant.get("base_position_m"), 3),
            base_quat_xyzw=_array(plant.get("base_orientation_quat_xyzw"), 4),
            joints_rad=dict(plant.get("joint_positions_rad") or {}),
            com_m=com if com is not None else _array(mpc.get("com_position_m"), 3),
            cop_m=_array(plant.get("zmp_measured_m"), 3),
            mpc_com_m=_array(mpc.get("com_position_m"), 3),
            zmp_m=_array(mpc.get("zmp_m"), 3),
            phase=mpc.get("phase"),
            support=mpc.get("support_side"),
            next_footstep=(*nxt, float(yaw)) if nxt is not None and yaw is not None else None,
            plan=[s for s in plan.get("footsteps") or [] if s.get("side") != "both" and end_s(s) > t_s + 1e-9],
            taken=taken,
            pushes=[p for p in self.pushes if p.start_s - 1e-9 <= t_s <= p.end_s + 1e-9],
            fall=self.fall if self.fall is not None and t_s >= self.fall[0] - 1e-9 else None,
            commanded_vx_mps=plan.get("commanded_vx_mps"),
        )

    def trail(self, topic_field: tuple[str, str], t_s: float, window_s: float) -> np.ndarray:
        """Points (n, 3) of a topic's vector field over [t_s - window_s, t_s] (nulls left out)."""
        topic, name = topic_field
        items, times = (self._plant, self._plant_t) if topic == "/plant/state" else (self._mpc, self._mpc_t)
        lo = bisect.bisect_left(times, t_s - window_s - 1e-9)
        hi = bisect.bisect_right(times, t_s + 1e-9)
        points = [_array(p.get(name), 3) for _, p in items[lo:hi]]
        points = [p for p in points if p is not None]
        return np.array(points) if points else np.zeros((0, 3))
