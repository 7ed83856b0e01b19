"""A small kinematic-tree description of a robot made of primitive shapes, and its URDF writer.

Every link carries a mass, a centre of mass (link frame, m) and the box whose
solid-body inertia it gets, so every inertia written is positive definite and
satisfies the triangle inequality. Joint frames are parallel to the parent link
frame (no rpy offsets), which keeps the writer and the forward kinematics
below trivially consistent with any URDF reader.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import numpy as np

FRAME_MASS_KG = 1e-4        # mass given to massless frame links (soles, torso): URDF readers need one
FRAME_INERTIA_KGM2 = 1e-9


@dataclass
class Shape:
    """A box (size = x, y, z lengths, m) or a cylinder along z (size = radius, length) at xyz_m."""

    kind: str
    size_m: tuple[float, ...]
    xyz_m: tuple[float, float, float]
    collide: bool = True


@dataclass
class Link:
    """One rigid body: mass (kg), centre of mass (link frame, m), the box its inertia is computed from."""

    name: str
    mass_kg: float
    com_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia_box_m: tuple[float, float, float] = (0.01, 0.01, 0.01)
    shapes: list[Shape] = field(default_factory=list)
    colour: str = "grey"

    def inertia_diag_kgm2(self) -> tuple[float, float, float]:
        """Diagonal inertia of a solid box of mass_kg and inertia_box_m about its centre."""
        if self.mass_kg <= FRAME_MASS_KG:
            return (FRAME_INERTIA_KGM2,) * 3
        a, b, c = self.inertia_box_m
        k = self.mass_kg / 12.0
        return (k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b))


@dataclass
class Joint:
    """A revolute joint about a unit axis (angles in rad, effort N m, velocity rad/s) or a fixed joint."""

    name: str
    parent: str
    child: str
    xyz_m: tuple[float, float, float]
    axis: tuple[float, float, float] | None = None    # None: fixed joint
    lower_rad: float = 0.0
    upper_rad: float = 0.0
    effort_Nm: float = 0.0
    velocity_radps: float = 20.0


@dataclass
class Robot:
    """Links and joints, joints listed parents first (the URDF order)."""

    name: str
    root: str
    links: dict[str, Link]
    joints: list[Joint]

    def actuated(self) -> list[Joint]:
        return [j for j in self.joints if j.axis is not None]

    def add(self, link: Link, joint: Joint | None = None) -> None:
        self.links[link.name] = link
        if joint is not None:
            self.joints.append(joint)

    def add_frame(self, name: str, parent: str, xyz_m: tuple[float, float, float]) -> None:
        """A fixed frame link; its tiny mass is taken from the parent so the total stays unchanged."""
        self.links[parent].mass_kg -= FRAME_MASS_KG
        self.add(Link(name, FRAME_MASS_KG), Joint(f"{name}_fixed", parent, name, xyz_m))

    def total_mass_kg(self) -> float:
        return sum(link.mass_kg for link in self.links.values())


def _rotation(axis: tuple[float, float, float], angle_rad: float) -> np.ndarray:
    """Rodrigues' formula for a rotation of angle_rad about the unit axis."""
    k = np.asarray(axis, dtype=float)
    skew = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle_rad) * skew + (1.0 - math.cos(angle_rad)) * skew @ skew


def link_poses(robot: Robot, q_rad: dict[str, float]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(rotation, position in m) of every link frame in the root frame, for joint angles q_rad."""
    poses = {robot.root: (np.eye(3), np.zeros(3))}
    for j in robot.joints:
        rot_p, pos_p = poses[j.parent]
        rot = rot_p if j.axis is None else rot_p @ _rotation(j.axis, q_rad.get(j.name, 0.0))
        poses[j.child] = (rot, pos_p + rot_p @ np.asarray(j.xyz_m))
    return poses


def com_m(robot: Robot, q_rad: dict[str, float]) -> np.ndarray:
    """Whole-body centre of mass in the root frame (m)."""
    poses = link_poses(robot, q_rad)
    total = np.zeros(3)
    for name, link in robot.links.items():
        rot, pos = poses[name]
        total += link.mass_kg * (pos + rot @ np.asarray(link.com_m))
    return total / robot.total_mass_kg()


def top_z_m(robot: Robot, link_name: str, q_rad: dict[str, float]) -> float:
    """Highest z (root frame, m) of a link's shapes, corners checked for boxes."""
    rot, pos = link_poses(robot, q_rad)[link_name]
    best = -math.inf
    for s in robot.links[link_name].shapes:
        half = np.array(s.size_m if s.kind == "box" else (s.size_m[0], s.size_m[0], s.size_m[1])) / 2
        for sx in (-1, 1):
            for sy in (-1, 1):
                for sz in (-1, 1):
                    corner = np.asarray(s.xyz_m) + half * np.array([sx, sy, sz])
                    best = max(best, float((pos + rot @ corner)[2]))
    return best


COLOURS = {"grey": "0.6 0.6 0.65 1", "dark": "0.25 0.25 0.3 1", "blue": "0.2 0.35 0.7 1",
           "orange": "0.9 0.5 0.1 1"}


def _f(values) -> str:
    return " ".join(f"{0.0 if abs(v) < 1e-12 else v:.9g}" for v in values)


def _geometry(s: Shape) -> str:
    if s.kind == "box":
        return f'<box size="{_f(s.size_m)}"/>'
    return f'<cylinder radius="{s.size_m[0]:.9g}" length="{s.size_m[1]:.9g}"/>'


def to_urdf(robot: Robot, header: str) -> str:
    """The URDF text of robot; header becomes an XML comment at the top."""
    out = ['<?xml version="1.0"?>', f"<!-- {header} -->", f"<robot name={quoteattr(robot.name)}>"]
    for colour, rgba in COLOURS.items():
        out.append(f'  <material name="{colour}"><color rgba="{rgba}"/></material>')
    for link in robot.links.values():
        ixx, iyy, izz = link.inertia_diag_kgm2()
        out.append(f'  <link name="{link.name}">')
        out.append(f'    <inertial><origin xyz="{_f(link.com_m)}" rpy="0 0 0"/>'
                   f'<mass value="{link.mass_kg:.9g}"/>'
                   f'<inertia ixx="{ixx:.9g}" ixy="0" ixz="0" iyy="{iyy:.9g}" iyz="0" izz="{izz:.9g}"/>'
                   f"</inertial>")
        for s in link.shapes:
            origin = f'<origin xyz="{_f(s.xyz_m)}" rpy="0 0 0"/>'
            out.append(f"    <visual>{origin}<geometry>{_geometry(s)}</geometry>"
                       f'<material name="{link.colour}"/></visual>')
            if s.collide:
                out.append(f"    <collision>{origin}<geometry>{_geometry(s)}</geometry></collision>")
        out.append("  </link>")
    for j in robot.joints:
        kind = "fixed" if j.axis is None else "revolute"
        out.append(f'  <joint name="{j.name}" type="{kind}">')
        out.append(f'    <parent link="{j.parent}"/><child link="{j.child}"/>'
                   f'<origin xyz="{_f(j.xyz_m)}" rpy="0 0 0"/>')
        if j.axis is not None:
            out.append(f'    <axis xyz="{_f(j.axis)}"/>'
                       f'<limit lower="{j.lower_rad:.9g}" upper="{j.upper_rad:.9g}" '
                       f'effort="{j.effort_Nm:.9g}" velocity="{j.velocity_radps:.9g}"/>')
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"
