"""The robot on the scenario's terrain in a PyBullet client of its own, posed from the log.

The client is DIRECT (no window, no physics stepping): bodies are visual only, the terrain's
boxes are those of the plant (orchestrator.plant.world.terrain_boxes; a flat terrain is a
ground box around the run), the robot is the plant's URDF placed by its URDF base frame, and a
frame is rendered by PyBullet's CPU TinyRenderer, with a segmentation mask that tells the
robot's pixels.
"""
from __future__ import annotations

import numpy as np
import pybullet
from pybullet_utils import bullet_client

from ismpc.fmus.common.terrain import Terrain
from ismpc.orchestrator.plant.robot import load_body, set_base_pose
from ismpc.orchestrator.plant.world import COLOURS, terrain_boxes
from ismpc.orchestrator.quiet import native_stdout_to_stderr
from ismpc.robots import load_robot

BACKGROUND_RGB = (235, 240, 245)
LIGHT_DIRECTION = (0.6, -0.8, 1.6)
FLAT_GROUND_MARGIN_M = 6.0


class Scene:
    """Terrain and (robot_name not None) the robot in a DIRECT PyBullet client.

    ground_xy_m: ((x_min, x_max), (y_min, y_max)) the flat ground must cover (a terrain without
    patches); FLAT_GROUND_MARGIN_M is added around it.
    """

    def __init__(self, robot_name: str | None, terrain: Terrain, ground_xy_m=((0.0, 0.0), (0.0, 0.0))):
        with native_stdout_to_stderr():     # PyBullet prints at connect
            self.client = bullet_client.BulletClient(connection_mode=pybullet.DIRECT)
        c = self.client
        self.terrain = terrain
        for box in terrain_boxes(terrain):
            self._box(box.half_extents_m, box.centre_m, box.quat_xyzw, box.colour)
        if not terrain.patches:
            (x0, x1), (y0, y1) = ground_xy_m
            m = FLAT_GROUND_MARGIN_M
            half = (0.5 * (x1 - x0) + m, 0.5 * (y1 - y0) + m, 0.005)
            self._box(half, (0.5 * (x0 + x1), 0.5 * (y0 + y1), -0.005), (0, 0, 0, 1), COLOURS["ground"])
        self.spec = load_robot(robot_name) if robot_name else None
        self.robot = load_body(c, self.spec) if self.spec is not None else None

    def _box(self, half_extents_m, centre_m, quat_xyzw, colour) -> int:
        c = self.client
        visual = c.createVisualShape(c.GEOM_BOX, halfExtents=list(half_extents_m), rgbaColor=list(colour))
        return c.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=visual,
                                 basePosition=list(centre_m), baseOrientation=list(quat_xyzw))

    @property
    def robot_id(self) -> int | None:
        return self.robot.body_id if self.robot is not None else None

    def pose(self, base_position_m, base_quat_xyzw, joints_rad: dict[str, float]) -> bool:
        """Put the robot's URDF base frame at the given pose and its joints at the given angles
        (joints not named keep theirs); False (robot hidden below the floor) without a pose."""
        if self.robot is None:
            return False
        if base_position_m is None or base_quat_xyzw is None:
            set_base_pose(self.client, self.robot, (0.0, 0.0, -100.0), (0.0, 0.0, 0.0, 1.0))
            return False
        set_base_pose(self.client, self.robot, [float(v) for v in base_position_m],
                      [float(v) for v in base_quat_xyzw])
        for name, index in self.robot.joint_index.items():
            if name in joints_rad:
                self.client.resetJointState(self.robot.body_id, index, float(joints_rad[name]), 0.0)
        return True

    def render(self, camera) -> tuple[np.ndarray, np.ndarray]:
        """(RGB image (h, w, 3) uint8, segmentation (h, w): body id per pixel, -1 background)."""
        view, projection = camera.gl_matrices()
        w, h, rgba, _, seg = self.client.getCameraImage(
            camera.width, camera.height, view, projection, renderer=pybullet.ER_TINY_RENDERER,
            shadow=0, lightDirection=list(LIGHT_DIRECTION), lightAmbientCoeff=0.55,
            lightDiffuseCoeff=0.45, lightSpecularCoeff=0.05)
        rgb = np.asarray(rgba, np.uint8).reshape(h, w, 4)[:, :, :3].copy()
        seg = np.asarray(seg, np.int64).reshape(h, w)
        rgb[seg < 0] = BACKGROUND_RGB
        return rgb, seg

    def close(self) -> None:
        if self.client is not None:
            self.client.disconnect()
            self.client = None

    def __enter__(self) -> "Scene":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
