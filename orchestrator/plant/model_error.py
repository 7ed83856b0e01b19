"""Model errors of the physics that the controllers do not know: scaled link masses and a moved
trunk centre of mass (scenario keys plant.mass_scale and plant.trunk_com_offset_m).

The controllers (the MPC's mass_kg, the whole-body IK's Pinocchio model) keep reading the robot's
URDF file; only the body loaded into PyBullet differs. PyBullet cannot move a link's centre of
mass after loading, so the trunk's is moved in a copy of the URDF text, written to a temporary
file for loadURDF and removed afterwards (the robot's URDF file is never changed).
"""
from __future__ import annotations

import contextlib
import math
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ismpc.fmus.common.errors import ConfigError


def _rpy_matrix(rpy) -> np.ndarray:
    """Rotation matrix of URDF roll-pitch-yaw angles (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _floats(text: str | None, n: int = 3) -> list[float]:
    return [float(v) for v in text.split()] if text else [0.0] * n


def trunk_links(root: ET.Element, torso_link: str) -> dict[str, np.ndarray]:
    """The links rigidly attached to torso_link (through fixed joints, either way), each with the
    rotation R taking a vector in torso_link's frame to that link's frame (v_link = R v_torso)."""
    links = {link.get("name") for link in root.iter("link")}
    if torso_link not in links:
        raise ConfigError(f"URDF has no link {torso_link!r} (the robot's torso_link)")
    fixed = []   # (parent, child, R child frame -> parent frame)
    for joint in root.iter("joint"):
        if joint.get("type") != "fixed":
            continue
        origin = joint.find("origin")
        rpy = _floats(origin.get("rpy") if origin is not None else None)
        fixed.append((joint.find("parent").get("link"), joint.find("child").get("link"), _rpy_matrix(rpy)))
    found = {torso_link: np.eye(3)}
    todo = [torso_link]
    while todo:
        name = todo.pop()
        for parent, child, r_pc in fixed:
            if child == name and parent not in found:
                found[parent] = r_pc @ found[name]
                todo.append(parent)
            elif parent == name and child not in found:
                found[child] = r_pc.T @ found[name]
                todo.append(child)
    return found


def trunk_mass_kg(urdf_path: str | Path, torso_link: str) -> float:
    """Mass of the trunk (trunk_links) in the URDF file, kg."""
    root = ET.parse(urdf_path).getroot()
    group = trunk_links(root, torso_link)
    total = 0.0
    for link in root.iter("link"):
        mass = link.find("inertial/mass")
        if link.get("name") in group and mass is not None:
            total += float(mass.get("value"))
    return total


def urdf_with_trunk_com_offset(urdf_path: str | Path, torso_link: str, offset_m: float) -> str:
    """The URDF text with the centre of mass of every link of the trunk moved by offset_m along
    torso_link's x axis (so the trunk's CoM moves by offset_m); relative mesh file names are made
    absolute, so that the text loads from any folder."""
    urdf_path = Path(urdf_path)
    root = ET.parse(urdf_path).getroot()
    group = trunk_links(root, torso_link)
    shift = np.array([float(offset_m), 0.0, 0.0])
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if link.get("name") not in group or inertial is None:
            continue
        origin = inertial.find("origin")
        if origin is None:
            origin = ET.SubElement(inertial, "origin")
        xyz = np.array(_floats(origin.get("xyz"))) + group[link.get("name")] @ shift
        origin.set("xyz", " ".join(repr(float(v)) for v in xyz))
    for element in root.iter():
        name = element.get("filename")
        if name and "://" not in name and not os.path.isabs(name):
            element.set("filename", str((urdf_path.parent / name).resolve()))
    return ET.tostring(root, encoding="unicode")


@contextlib.contextmanager
def perturbed_urdf(urdf_path: str | Path, torso_link: str, trunk_com_offset_m: float):
    """The path of the URDF to load: the robot's own, or (with an offset) a temporary copy with
    the trunk's CoM moved, removed on exit."""
    if trunk_com_offset_m == 0:
        yield str(urdf_path)
        return
    text = urdf_with_trunk_com_offset(urdf_path, torso_link, trunk_com_offset_m)
    fd, path = tempfile.mkstemp(suffix=".urdf", prefix=f"{Path(urdf_path).stem}-trunk-com-")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        yield path
    finally:
        os.unlink(path)


def scale_masses(client, body_id: int, scale: float) -> None:
    """Multiply the mass and the inertia of every link of the body (base included) by scale."""
    if not scale > 0:
        raise ConfigError(f"plant.mass_scale must be positive, got {scale!r}")
    if scale == 1:
        return
    for link in range(-1, client.getNumJoints(body_id)):
        info = client.getDynamicsInfo(body_id, link)
        client.changeDynamics(body_id, link, mass=info[0] * scale,
                              localInertiaDiagonal=[v * scale for v in info[2]])
