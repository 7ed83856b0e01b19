"""Foxglove's 3D panel from the run log: the robot's link transforms, its URDF and scene entities.

A FoxgloveMirror observes a McapLog (McapLog.observe) and derives, from the JSON messages the
runner writes, messages in Foxglove's own schemas (foxglove-sdk: protobuf, the published
foxglove.* message definitions), at the same simulated times:

- /robot_description  with /run/info, when the URDF is given: {"data": URDF text} (JSON, schema
                      named std_msgs/String, which the 3D panel loads robot models from)
- /tf                 with each /plant/state, when link frames are given: foxglove.FrameTransforms,
                      world -> base link and parent link -> child link for every URDF joint
- /scene/terrain      with /run/info: foxglove.SceneUpdate, the terrain's boxes (a flat terrain:
                      one large thin ground box at z = 0)
- /scene/footsteps    with each /planner/plan: foxglove.SceneUpdate, the plan window's footsteps
                      (thin boxes coloured by side) and every footstep taken so far (fainter)
- /scene/gait         with each /plant/state: foxglove.SceneUpdate, the MPC's ZMP and CoM, the
                      plant's CoM and measured CoP, a CoM-ZMP line, the MPC's adapted next
                      footstep (outline) and, while a push acts, an arrow along its force

Link frames come from a callable returning (link names, positions (n, 3), quaternions xyzw
(n, 4)) of the URDF link frames in the world (PybulletPlant.link_frames): the mirror turns them
into parent -> child transforms with the URDF's joint tree, so Foxglove's URDF layer finds each
link frame where its joint puts it. Terrain boxes are objects with kind, half_extents_m,
centre_m, quat_xyzw and colour (orchestrator.plant.world.TerrainBox).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Callable, Iterable

import numpy as np
from foxglove.messages import (ArrowPrimitive, Color, CubePrimitive, FrameTransform, FrameTransforms,
                               LinePrimitive, LinePrimitiveLineType, Point3, Pose, Quaternion,
                               SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3)

WORLD_FRAME = "world"
FLAT_GROUND_HALF_M = 50.0          # a flat terrain's ground box: 100 m x 100 m, like the plant's
FOOTSTEP_THICKNESS_M = 0.004
MARKER_DIAMETER_M = 0.04
PUSH_ARROW_M_PER_N = 0.004         # push arrow length per newton of force
SIDE_RGB = {"left": (0.12, 0.47, 0.71), "right": (0.84, 0.15, 0.16), "both": (0.5, 0.5, 0.5)}

LinkFrames = Callable[[], tuple[tuple[str, ...], np.ndarray, np.ndarray]]


def timestamp(t_s: float) -> Timestamp:
    ns = int(round(t_s * 1e9))
    return Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def _colour(rgb, a: float = 1.0) -> Color:
    return Color(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(a))


def _vec(v) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quat(q) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def _pose(position, quat=(0.0, 0.0, 0.0, 1.0)) -> Pose:
    return Pose(position=_vec(position), orientation=_quat(quat))


def yaw_pitch_quat(yaw_rad: float, pitch_rad: float = 0.0) -> tuple[float, float, float, float]:
    """Quaternion xyzw of a rotation by yaw about z, then by pitch about the rotated y."""
    cy, sy = math.cos(yaw_rad / 2), math.sin(yaw_rad / 2)
    cp, sp = math.cos(pitch_rad / 2), math.sin(pitch_rad / 2)
    return (-sy * sp, cy * sp, sy * cp, cy * cp)


def urdf_parents(urdf_text: str) -> dict[str, str]:
    """child link -> parent link of every joint of a URDF."""
    root = ET.fromstring(urdf_text)
    return {j.find("child").get("link"): j.find("parent").get("link") for j in root.iter("joint")}


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products of quaternions xyzw, row by row."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=1)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-by-row cross products (np.cross is slow on small arrays)."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                     a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


def _rotate_inverse(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """v rotated by the inverse of q (xyzw), row by row."""
    u, w = -q[:, :3], q[:, 3:4]
    t = 2.0 * _cross(u, v)
    return v + w * t + _cross(u, t)


def relative_transforms(names: tuple[str, ...], positions: np.ndarray, quats: np.ndarray,
                        parents: dict[str, str]) -> list[tuple[str, str, list[float], list[float]]]:
    """(parent, child, translation, quaternion xyzw) of each link in its parent's frame; a link
    without a parent among names hangs from the world frame."""
    index = {n: i for i, n in enumerate(names)}
    parent_idx = np.array([index.get(parents.get(n), -1) for n in names])
    has_parent = parent_idx >= 0
    p_pos = np.where(has_parent[:, None], positions[parent_idx], 0.0)
    p_quat = np.where(has_parent[:, None], quats[parent_idx], [0.0, 0.0, 0.0, 1.0])
    conj = p_quat * [-1.0, -1.0, -1.0, 1.0]
    rel_pos = _rotate_inverse(p_quat, positions - p_pos).tolist()
    rel_quat = _quat_mul(conj, quats).tolist()
    return [(names[parent_idx[i]] if has_parent[i] else WORLD_FRAME, names[i], rel_pos[i], rel_quat[i])
            for i in range(len(names))]


class FoxgloveMirror:
    """Observer of a McapLog writing the Foxglove channels (module docstring) as the run goes."""

    topics = frozenset({"/run/info", "/planner/plan", "/mpc/output", "/plant/state", "/events"})

    def __init__(self, urdf_text: str | None = None, link_frames: LinkFrames | None = None,
                 terrain_boxes: Iterable = (), foot_size_m: tuple[float, float] = (0.22, 0.12)):
        self.urdf_text = urdf_text
        self.link_frames = link_frames
        self.parents = urdf_parents(urdf_text) if urdf_text else {}
        self.terrain_boxes = list(terrain_boxes)
        self.foot_size_m = foot_size_m
        self._mpc: dict | None = None
        self._taken: dict[float, dict] = {}
        self._pushes: list[tuple[float, float, list]] = []    # (start_s, end_s, force_N)
        self._schemas = {cls: cls.get_schema() for cls in (FrameTransforms, SceneUpdate)}

    # -- observer --------------------------------------------------------------------------
    def __call__(self, log, topic: str, t_s: float, message: dict) -> None:
        if topic == "/run/info":
            self._start(log, t_s, message)
        elif topic == "/planner/plan":
            self._footsteps(log, t_s, message)
        elif topic == "/mpc/output":
            self._mpc = message
        elif topic == "/plant/state":
            if self.link_frames is not None:
                self._transforms(log, t_s)
            self._gait(log, t_s, message)
        elif topic == "/events" and message.get("kind") == "push":
            data = message.get("data") or {}
            if "force_N" in data:
                self._pushes.append((t_s, t_s + float(data.get("duration_s", 0.0)), list(data["force_N"])))

    def _write(self, log, topic: str, t_s: float, msg) -> None:
        schema = self._schemas[type(msg)]
        log.write_encoded(topic, t_s, msg.encode(), schema.name, schema.encoding, schema.data,
                          schema.encoding)

    # -- channels --------------------------------------------------------------------------
    def _start(self, log, t_s: float, info: dict) -> None:
        if self.urdf_text:
            log.write("/robot_description", t_s, {"data": self.urdf_text})
        self.foot_size_m = (float(info.get("foot_length_m", self.foot_size_m[0])),
                            float(info.get("foot_width_m", self.foot_size_m[1])))
        cubes = [CubePrimitive(pose=_pose(b.centre_m, b.quat_xyzw), size=_vec(2 * np.asarray(b.half_extents_m)),
                               color=_colour(b.colour[:3], b.colour[3])) for b in self.terrain_boxes]
        if not (info.get("terrain") or {}).get("patches"):
            cubes.append(CubePrimitive(pose=_pose((0.0, 0.0, -0.001)),
                                       size=_vec((2 * FLAT_GROUND_HALF_M, 2 * FLAT_GROUND_HALF_M, 0.002)),
                                       color=_colour((0.75, 0.75, 0.7))))
        entity = SceneEntity(timestamp=timestamp(t_s), frame_id=WORLD_FRAME, id="terrain",
                             frame_locked=True, cubes=cubes)
        self._write(log, "/scene/terrain", t_s, SceneUpdate(entities=[entity]))

    def _transforms(self, log, t_s: float) -> None:
        names, positions, quats = self.link_frames()
        stamp = timestamp(t_s)
        transforms = [FrameTransform(timestamp=stamp, parent_frame_id=parent, child_frame_id=child,
                                     translation=Vector3(x=p[0], y=p[1], z=p[2]),
                                     rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
                      for parent, child, p, q in relative_transforms(names, np.asarray(positions, float),
                                                                     np.asarray(quats, float), self.parents)]
        self._write(log, "/tf", t_s, FrameTransforms(transforms=transforms))

    def _footstep_cube(self, step: dict, alpha: float) -> CubePrimitive:
        length, width = self.foot_size_m
        quat = yaw_pitch_quat(step["yaw_rad"], -float(step.get("slope_rad") or 0.0))
        return CubePrimitive(pose=_pose((step["x_m"], step["y_m"], step["z_m"] + FOOTSTEP_THICKNESS_M / 2), quat),
                             size=_vec((length, width, FOOTSTEP_THICKNESS_M)),
                             color=_colour(SIDE_RGB.get(step.get("side"), SIDE_RGB["both"]), alpha))

    def _footsteps(self, log, t_s: float, plan: dict) -> None:
        window = [s for s in plan.get("footsteps") or [] if s.get("side") != "both"]
        if window:   # a footstep's last planned version is where it landed (see plots.planned_footsteps)
            first_s = min(s["start_s"] for s in window)
            self._taken = {k: s for k, s in self._taken.items() if k < first_s - 1e-9}
            self._taken.update({s["start_s"]: s for s in window if s["start_s"] <= t_s + 1e-9})
        stamp = timestamp(t_s)
        entities = [
            SceneEntity(timestamp=stamp, frame_id=WORLD_FRAME, id="plan", frame_locked=True,
                        cubes=[self._footstep_cube(s, 0.6) for s in window]),
            SceneEntity(timestamp=stamp, frame_id=WORLD_FRAME, id="taken", frame_locked=True,
                        cubes=[self._footstep_cube(s, 0.25) for s in self._taken.values()]),
        ]
        self._write(log, "/scene/footsteps", t_s, SceneUpdate(entities=entities))

    def _gait(self, log, t_s: float, state: dict) -> None:
        size = _vec((MARKER_DIAMETER_M,) * 3)
        spheres, lines, arrows = [], [], []

        def sphere(point, rgb):
            if point is not None and None not in point[:3]:
                spheres.append(SpherePrimitive(pose=_pose(point[:3]), size=size, color=_colour(rgb)))

        mpc = self._mpc or {}
        sphere(mpc.get("zmp_m"), (0.17, 0.63, 0.17))               # ZMP (MPC), green
        sphere(mpc.get("com_position_m"), (0.1, 0.1, 0.1))         # CoM (MPC), black
        sphere(state.get("com_position_m"), (0.58, 0.4, 0.74))     # CoM (plant), purple
        sphere(state.get("zmp_measured_m"), (1.0, 0.6, 0.0))       # measured CoP, orange
        zmp, com = mpc.get("zmp_m"), mpc.get("com_position_m")
        if zmp and com and None not in zmp and None not in com:
            lines.append(LinePrimitive(type=LinePrimitiveLineType.LineStrip, pose=_pose((0, 0, 0)),
                                       thickness=0.01, points=[Point3(x=zmp[0], y=zmp[1], z=zmp[2]),
                                                               Point3(x=com[0], y=com[1], z=com[2])],
                                       color=_colour((0.17, 0.63, 0.17), 0.8)))
        nxt = mpc.get("next_footstep_m")
        if nxt and None not in nxt and mpc.get("next_footstep_yaw_rad") is not None:
            lines.append(self._outline(nxt, mpc["next_footstep_yaw_rad"]))
        base = state.get("com_position_m")
        for start_s, end_s, force in self._pushes:
            if start_s - 1e-9 <= t_s <= end_s + 1e-9 and base and None not in base:
                magnitude = float(np.linalg.norm(force))
                if magnitude > 0:
                    direction = np.asarray(force, float) / magnitude
                    length = PUSH_ARROW_M_PER_N * magnitude
                    yaw, pitch = math.atan2(direction[1], direction[0]), -math.asin(max(-1.0, min(1.0, direction[2])))
                    tail = np.asarray(base, float) - length * direction
                    arrows.append(ArrowPrimitive(pose=_pose(tail, yaw_pitch_quat(yaw, pitch)),
                                                 shaft_length=0.8 * length, shaft_diameter=0.02,
                                                 head_length=0.2 * length, head_diameter=0.05,
                                                 color=_colour((0.85, 0.1, 0.1))))
        entity = SceneEntity(timestamp=timestamp(t_s), frame_id=WORLD_FRAME, id="gait", frame_locked=True,
                             spheres=spheres, lines=lines, arrows=arrows)
        self._write(log, "/scene/gait", t_s, SceneUpdate(entities=[entity]))

    def _outline(self, centre, yaw_rad: float) -> LinePrimitive:
        """The adapted next footstep: its sole rectangle as a closed line."""
        length, width = self.foot_size_m
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        corners = [(sx * length / 2, sy * width / 2) for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1), (1, 1))]
        points = [Point3(x=centre[0] + c * x - s * y, y=centre[1] + s * x + c * y, z=centre[2] + 0.006)
                  for x, y in corners]
        return LinePrimitive(type=LinePrimitiveLineType.LineStrip, pose=_pose((0, 0, 0)), thickness=0.008,
                             points=points, color=_colour((0.17, 0.63, 0.17)))
