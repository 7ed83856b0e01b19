"""Leg kinematics: where the robot is, from its IMU orientation, its encoders and its stance feet.

Forward kinematics (Pinocchio, the robot's URDF with a free-flyer root) with the base link at
the world origin and turned by the IMU orientation gives every frame's offset from the base in
world axes. A foot bearing load does not slip: its sole frame origin is anchored in the world,
and the base sits at anchor - offset. The anchor keeps the origin's x and y where the foot
landed; its height is that of a foot resting on the ground: the sole (a foot_length_m x
foot_width_m rectangle centred on its origin) turned by its rotation (IMU and encoders) and
lifted until no corner is below the terrain map (ground_height_m(x, y): the terrain the
controllers plan on), or, without a map, with its lowest corner at the height it landed at. A
foot that tilts (a heel strike, a toe-off) so rests on its edge.

With both feet loaded, the base is the mean of the two, weighted by their normal forces (no jump
as the load shifts from one foot to the other). A foot that starts bearing load is anchored
where forward kinematics puts it from the base of that instant (the other foot's or, after a
flight, from the caller's guess of the CoM). A foot that stops bearing load keeps its anchor
only while the CoM it implies stays within HOLD_GATE_M of the caller's guess (the CoM filter's
prediction): PyBullet's stiff contacts make a standing or landing foot chatter, a whole control
period without force now and then, while it stays on its spot; a foot that lifts off moves
away. Without any anchor left (a flight) the base is placed from the guess, or unknown.

Positions in m, world frame, z up; rotations as 3x3 matrices (world from frame).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

SIDES = ("left", "right")
HOLD_GATE_M = 0.005   # an unloaded foot stays anchored while the CoM it implies is this close to the expected


@dataclass(frozen=True)
class KinematicEstimate:
    """Leg kinematics at one instant; base_position_m and com_position_m are NaN without any
    anchor or guess."""

    base_position_m: np.ndarray
    com_position_m: np.ndarray                # whole body, from the encoders and the URDF masses
    sole_positions_m: dict[str, np.ndarray]   # sole frame origins
    sole_rotations: dict[str, np.ndarray]
    anchored: tuple[str, ...]                 # the feet the base was placed from

    def sole_yaw_rad(self, side: str) -> float:
        """Heading of a sole about world z: its x axis projected on the ground."""
        rot = self.sole_rotations[side]
        return math.atan2(rot[1, 0], rot[0, 0])


class LegKinematics:
    """Leg odometry of one robot; reset() it standing, then update() it every control period."""

    def __init__(self, urdf_path: str, left_sole_frame: str, right_sole_frame: str,
                 joint_names: tuple[str, ...], foot_length_m: float = 0.0, foot_width_m: float = 0.0,
                 ground_height_m=None) -> None:
        self.model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self.mass_kg = float(pin.computeTotalMass(self.model))
        self._frames = {"left": self.model.getFrameId(left_sole_frame),
                        "right": self.model.getFrameId(right_sole_frame)}
        # the model's configuration index of each joint, in joint_names order
        self._q_index = np.array([self.model.joints[self.model.getJointId(j)].idx_q for j in joint_names])
        self.ground_height_m = ground_height_m   # (x, y) -> terrain height (m) or None: the map
        self.anchors: dict[str, np.ndarray] = {}   # side -> (x, y of the sole origin, ground height)
        # the sole's corners in its frame (a rectangle centred on the origin)
        half_l, half_w = 0.5 * foot_length_m, 0.5 * foot_width_m
        self._corners = np.array([[sx * half_l, sy * half_w, 0.0] for sx in (-1, 1) for sy in (-1, 1)])

    def offsets(self, quat_xyzw, joints_rad) -> tuple[np.ndarray, dict, dict]:
        """(CoM, {side: sole origin}, {side: sole rotation}) relative to the base link origin,
        world axes, for the base orientation quat_xyzw and the joint angles (joint_names order)."""
        q = pin.neutral(self.model)
        quat = np.asarray(quat_xyzw, dtype=float)
        q[3:7] = quat / np.linalg.norm(quat)
        q[self._q_index] = joints_rad
        com = pin.centerOfMass(self.model, self.data, q, False).copy()
        pin.updateFramePlacements(self.model, self.data)
        placements = {side: self.data.oMf[fid] for side, fid in self._frames.items()}
        return (com, {s: p.translation.copy() for s, p in placements.items()},
                {s: p.rotation.copy() for s, p in placements.items()})

    def reset(self, base_position_m, quat_xyzw, joints_rad) -> KinematicEstimate:
        """Standing on both feet with the base link origin at base_position_m (the start pose)."""
        base = np.asarray(base_position_m, dtype=float)
        com, soles, rots = self.offsets(quat_xyzw, joints_rad)
        self.anchors = {side: self._anchor(base + soles[side], rots[side]) for side in SIDES}
        return KinematicEstimate(base, base + com, {s: base + soles[s] for s in SIDES}, rots, SIDES)

    def update(self, quat_xyzw, joints_rad, load_N: dict[str, float],
               com_guess_m: np.ndarray | None = None) -> KinematicEstimate:
        """The estimate for the IMU orientation and the encoders (locate() of their offsets)."""
        return self.locate(self.offsets(quat_xyzw, joints_rad), load_N, com_guess_m)

    def locate(self, offsets: tuple, load_N: dict[str, float],
               com_guess_m: np.ndarray | None = None) -> KinematicEstimate:
        """The estimate for the offsets() of this instant. load_N: the normal force on each foot,
        0 for a foot that bears no load; com_guess_m: where the CoM is expected (the CoM filter's
        prediction)."""
        com, soles, rots = offsets
        guess = None if com_guess_m is None or not np.all(np.isfinite(com_guess_m)) else np.asarray(com_guess_m, float)
        loaded = [s for s in SIDES if load_N.get(s, 0.0) > 0.0]
        origins = {s: self._origin(self.anchors[s], rots[s]) for s in self.anchors}
        self.anchors = {s: a for s, a in self.anchors.items()
                        if s in loaded or (guess is not None
                                           and np.linalg.norm(origins[s] - soles[s] + com - guess) <= HOLD_GATE_M)}
        kept = [s for s in SIDES if s in self.anchors]
        bearing = [s for s in kept if s in loaded]
        if kept:   # load-weighted over the loaded anchors; all alike when none bears load now
            weights = np.array([load_N[s] for s in bearing] if bearing else [1.0] * len(kept))
            bases = np.array([origins[s] - soles[s] for s in (bearing or kept)])
            base = weights @ bases / weights.sum()
        elif guess is not None:
            base = guess - com
        else:
            base = np.full(3, np.nan)
        for side in loaded:
            if side not in self.anchors and np.all(np.isfinite(base)):
                self.anchors[side] = self._anchor(base + soles[side], rots[side])   # touchdown: where it is now
        return KinematicEstimate(base, base + com, {s: base + soles[s] for s in SIDES}, rots, tuple(kept))

    def _lowest_m(self, rotation: np.ndarray) -> float:
        """Height of the sole's lowest corner above its origin (<= 0) for the sole rotation."""
        return float(np.min((rotation @ self._corners.T)[2]))

    def _anchor(self, origin_m: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """An anchor (x, y of the origin, height of the ground under the lowest corner)."""
        return np.array([origin_m[0], origin_m[1], origin_m[2] + self._lowest_m(rotation)])

    def _origin(self, anchor: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """The sole origin of an anchored foot at the sole rotation, resting on the ground: on the
        terrain map (ground_height_m) where it has ground under the corners, else on its lowest
        corner at the anchor's ground height."""
        corners = rotation @ self._corners.T    # 3 x 4, from the origin
        if self.ground_height_m is not None:
            lifts = [h - corners[2, i] for i in range(corners.shape[1])
                     if (h := self.ground_height_m(anchor[0] + corners[0, i], anchor[1] + corners[1, i])) is not None]
            if lifts:
                return np.array([anchor[0], anchor[1], max(lifts)])
        return np.array([anchor[0], anchor[1], anchor[2] - float(np.min(corners[2]))])
