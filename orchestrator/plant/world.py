"""The static PyBullet world of a scenario's terrain: ground patches, ramps and overhangs as boxes.

A terrain without patches is an infinite flat ground at z = 0 (a plane), on
which its ramps lie. Patches are boxes whose top face is at z_m, all reaching
down to a common floor below the lowest surface, so stairs are solid blocks.
Ramps are thin boxes tilted about y whose top face is Ramp.height_at_m
(boxes give exact, steady box-box foot contacts; a convex prism with vertical
sides would not stick out past the ramp's ends, but Bullet pads hulls by a
margin and its contacts flicker between 2 and 4 points). The end faces of a
ramp box lean by the slope: below a ramp end that drops to lower ground (a
cliff), they stick out by at most RAMP_THICKNESS_M sin(slope). Overhangs are
boxes between their two heights. Off the patches there is no ground.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ismpc.fmus.common.terrain import Terrain, ground_height_m  # noqa: F401 (the plant and video use it from here)

RAMP_THICKNESS_M = 0.05   # thin, so a ramp box's ends stick out at most 0.05 sin(slope) below it
FLOOR_DEPTH_M = 0.5       # patch boxes reach this far below the lowest surface
COLOURS = {"ground": (0.75, 0.75, 0.7, 1.0), "ramp": (0.6, 0.7, 0.6, 1.0),
           "overhang": (0.8, 0.4, 0.3, 0.6)}


@dataclass(frozen=True)
class World:
    """Body ids of the world: the ground (plane, patches, ramps) and the overhangs."""

    ground_ids: frozenset[int]
    overhang_ids: frozenset[int]
    floor_z_m: float          # lowest point of the ground boxes (or 0 for the flat plane)


def _box(client, half_extents_m, position_m, orientation_xyzw, colour, friction: float) -> int:
    shape = client.createCollisionShape(client.GEOM_BOX, halfExtents=half_extents_m)
    visual = client.createVisualShape(client.GEOM_BOX, halfExtents=half_extents_m, rgbaColor=colour)
    body = client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape,
                                  baseVisualShapeIndex=visual, basePosition=position_m,
                                  baseOrientation=orientation_xyzw)
    client.changeDynamics(body, -1, lateralFriction=friction)
    return body


def ramp_box_pose(ramp) -> tuple[tuple[float, float, float], tuple[float, float, float], tuple]:
    """(half extents, centre, quaternion xyzw) of the tilted box whose top face is the ramp."""
    theta = math.radians(ramp.slope_deg)
    x_mid = 0.5 * (ramp.x_m[0] + ramp.x_m[1])
    y_mid = 0.5 * (ramp.y_m[0] + ramp.y_m[1])
    length_m = (ramp.x_m[1] - ramp.x_m[0]) / math.cos(theta)
    half = (0.5 * length_m, 0.5 * (ramp.y_m[1] - ramp.y_m[0]), 0.5 * RAMP_THICKNESS_M)
    # top-face normal (-sin, 0, cos); the box centre lies half a thickness below the top face
    centre = (x_mid + half[2] * math.sin(theta), y_mid,
              ramp.height_at_m(x_mid) - half[2] * math.cos(theta))
    # rotation about y by -theta maps the box x axis to (cos, 0, sin): rising along +x
    quat = (0.0, math.sin(-theta / 2), 0.0, math.cos(-theta / 2))
    return half, centre, quat


@dataclass(frozen=True)
class TerrainBox:
    """One static box of the world: its kind (a COLOURS key), half extents, centre, quaternion xyzw."""

    kind: str
    half_extents_m: tuple[float, float, float]
    centre_m: tuple[float, float, float]
    quat_xyzw: tuple[float, float, float, float]

    @property
    def colour(self) -> tuple[float, float, float, float]:
        return COLOURS[self.kind]


def floor_height_m(terrain: Terrain) -> float:
    """Lowest point of the ground boxes (0 for the flat plane)."""
    return min(p.z_m for p in terrain.patches) - FLOOR_DEPTH_M if terrain.patches else 0.0


def terrain_boxes(terrain: Terrain) -> list[TerrainBox]:
    """The boxes of the terrain, as build_world makes them: patches (down to the common floor),
    ramps, overhangs; the flat ground plane of a terrain without patches is not among them."""
    boxes = []
    floor_z = floor_height_m(terrain)
    for p in terrain.patches:
        half = (0.5 * (p.x_m[1] - p.x_m[0]), 0.5 * (p.y_m[1] - p.y_m[0]), 0.5 * (p.z_m - floor_z))
        centre = (0.5 * (p.x_m[0] + p.x_m[1]), 0.5 * (p.y_m[0] + p.y_m[1]), p.z_m - half[2])
        boxes.append(TerrainBox("ground", half, centre, (0.0, 0.0, 0.0, 1.0)))
    for r in terrain.ramps:
        boxes.append(TerrainBox("ramp", *ramp_box_pose(r)))
    for o in terrain.overhangs:
        half = tuple(0.5 * (v[1] - v[0]) for v in (o.x_m, o.y_m, o.z_m))
        centre = tuple(0.5 * (v[0] + v[1]) for v in (o.x_m, o.y_m, o.z_m))
        boxes.append(TerrainBox("overhang", half, centre, (0.0, 0.0, 0.0, 1.0)))
    return boxes


def build_world(client, terrain: Terrain, friction: float) -> World:
    """Create the static bodies of terrain in client; friction is their lateral friction coefficient."""
    ground, overhangs = [], []
    if not terrain.patches:
        plane = client.createCollisionShape(client.GEOM_PLANE)
        visual = client.createVisualShape(client.GEOM_BOX, halfExtents=(50.0, 50.0, 0.001),
                                          visualFramePosition=(0, 0, -0.001),
                                          rgbaColor=COLOURS["ground"])
        body = client.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=plane,
                                      baseVisualShapeIndex=visual)
        client.changeDynamics(body, -1, lateralFriction=friction)
        ground.append(body)
    for b in terrain_boxes(terrain):
        body = _box(client, b.half_extents_m, b.centre_m, b.quat_xyzw, b.colour, friction)
        (overhangs if b.kind == "overhang" else ground).append(body)
    return World(frozenset(ground), frozenset(overhangs), floor_height_m(terrain))
