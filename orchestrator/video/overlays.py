"""What tells the gait, drawn over a rendered frame with PIL.

On the ground (hidden where the robot is in front, by the render's segmentation mask):
- a 0.5 m grid on each ground surface
- the footsteps taken so far, faint, and the plan window's footsteps, outlined by side (left
  blue, right red); the current support is filled
- the CoM's ground track (purple)

On top (the feet stand on them): the MPC's adapted next footstep (a green outline), the MPC's
ZMP (green dot, its last second as a trail), the measured CoP (orange ring); the CoM (the
MPC's, a black and white disc), a push as a red arrow through the CoM
while it acts, the time, the phase and the commanded velocity in the top left corner, the
scenario's name in the top right one, a legend at the bottom and, once the robot has fallen,
a red FALL banner and frame.
"""
from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from ismpc.orchestrator.video.camera import Camera
from ismpc.orchestrator.video.timeline import FrameState

SIDE_RGB = {"left": (31, 119, 180), "right": (214, 39, 40), "both": (127, 127, 127)}
ZMP_RGB = (44, 160, 44)
COP_RGB = (255, 140, 0)
COM_RGB = (148, 103, 189)
PUSH_RGB = (220, 20, 20)
GRID_RGBA = (90, 90, 90, 70)
GRID_STEP_M = 0.5
TRAIL_S = 1.0
PUSH_M_PER_N = 0.004        # push arrow length per newton
LIFT_M = 0.003              # ground overlays this far above their surface


def _font(size: int):
    try:
        return ImageFont.load_default(size=size)
    except TypeError:        # Pillow < 10.1: the fixed bitmap font
        return ImageFont.load_default()


class Overlay:
    """Draws the overlays of one video (fonts and sizes chosen once for its frame size)."""

    def __init__(self, width: int, height: int, foot_size_m: tuple[float, float], name: str = "",
                 robot_height_m: float = 1.4):
        self.width, self.height = width, height
        self.scale = height / 480.0
        self.font = _font(max(9, int(round(15 * self.scale))))
        self.small_size = max(8, int(round(12 * self.scale)))
        self.small = _font(self.small_size)
        self.big = _font(max(12, int(round(30 * self.scale))))
        self.foot_size_m = foot_size_m
        self.name = name
        self.robot_height_m = robot_height_m

    def _px(self, v: float) -> int:
        return max(1, int(round(v * self.scale)))

    # -- geometry --------------------------------------------------------------------------
    def _sole(self, step: dict) -> np.ndarray:
        """The 4 world corners of a footstep's sole (tilted on a ramp)."""
        length, width = self.foot_size_m
        c, s = math.cos(step["yaw_rad"]), math.sin(step["yaw_rad"])
        slope = float(step.get("slope_rad") or 0.0)
        corners = []
        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            x, y = sx * length / 2, sy * width / 2
            corners.append((step["x_m"] + c * x - s * y, step["y_m"] + s * x + c * y,
                            step["z_m"] + x * math.tan(slope) + LIFT_M))
        return np.array(corners)

    @staticmethod
    def _polygon(camera: Camera, corners) -> list[tuple[float, float]] | None:
        px, front = camera.project(corners)
        return [tuple(p) for p in px] if front.all() else None

    def _grid_lines(self, terrain, centre_xy) -> list[np.ndarray]:
        """Grid segments (2, 3) on each ground surface near centre_xy."""
        reach = 4.0 * self.robot_height_m
        cx, cy = centre_xy
        lines = []
        surfaces = ([((cx - reach, cx + reach), (cy - reach, cy + reach), lambda x: 0.0)] if not terrain.patches
                    else [(p.x_m, p.y_m, (lambda z: (lambda x: z))(p.z_m)) for p in terrain.patches])
        surfaces += [(r.x_m, r.y_m, r.height_at_m) for r in terrain.ramps]
        for (x0, x1), (y0, y1), height in surfaces:
            x0, x1 = max(x0, cx - reach), min(x1, cx + reach)
            y0, y1 = max(y0, cy - reach), min(y1, cy + reach)
            if x0 >= x1 or y0 >= y1:
                continue
            for x in np.arange(math.ceil(x0 / GRID_STEP_M) * GRID_STEP_M, x1 + 1e-9, GRID_STEP_M):
                lines.append(np.array([[x, y0, height(x) + LIFT_M], [x, y1, height(x) + LIFT_M]]))
            for y in np.arange(math.ceil(y0 / GRID_STEP_M) * GRID_STEP_M, y1 + 1e-9, GRID_STEP_M):
                lines.append(np.array([[x0, y, height(x0) + LIFT_M], [x1, y, height(x1) + LIFT_M]]))
        return lines

    # -- drawing ---------------------------------------------------------------------------
    def _ground_layer(self, camera: Camera, state: FrameState, terrain, trails) -> Image.Image:
        layer = Image.new("RGBA", (self.width, self.height), (0, 0, 0, 0))
        d = ImageDraw.Draw(layer, "RGBA")
        centre = camera.target_m[:2]
        segments = self._grid_lines(terrain, centre)
        if segments:
            px, front = camera.project(np.concatenate(segments))
            for k in range(0, len(px), 2):
                if front[k] and front[k + 1]:
                    d.line([tuple(px[k]), tuple(px[k + 1])], fill=GRID_RGBA, width=1)
        for step in state.taken:
            poly = self._polygon(camera, self._sole(step))
            if poly:
                d.polygon(poly, fill=SIDE_RGB.get(step.get("side"), SIDE_RGB["both"]) + (60,))
        for step in state.plan:
            poly = self._polygon(camera, self._sole(step))
            if not poly:
                continue
            rgb = SIDE_RGB.get(step.get("side"), SIDE_RGB["both"])
            current = step["start_s"] <= state.t_s + 1e-9
            d.polygon(poly, fill=rgb + ((150,) if current else (25,)), outline=rgb + (230,), width=self._px(2))
        self._track(d, camera, trails.get("com"), COM_RGB)
        return layer

    def _track(self, d, camera, points, rgb) -> None:
        if points is not None and len(points) > 1:
            px, front = camera.project(points)
            px = [tuple(p) for p, f in zip(px, front) if f]
            if len(px) > 1:
                d.line(px, fill=rgb + (200,), width=self._px(2))

    def _gait(self, d, camera: Camera, state: FrameState, trails) -> None:
        """The MPC's adapted next footstep and ZMP, the measured CoP: drawn over the feet that
        stand on them."""
        if state.next_footstep is not None:
            x, y, z, yaw = state.next_footstep
            poly = self._polygon(camera, self._sole({"x_m": x, "y_m": y, "z_m": z + LIFT_M, "yaw_rad": yaw}))
            if poly:
                d.line(poly + poly[:1], fill=ZMP_RGB + (255,), width=self._px(2))
        self._track(d, camera, trails.get("zmp"), ZMP_RGB)
        if state.zmp_m is not None:
            self._dot(d, camera, state.zmp_m + [0, 0, LIFT_M], ZMP_RGB, 5)
        if state.cop_m is not None:
            self._ring(d, camera, state.cop_m + [0, 0, LIFT_M], COP_RGB, 6)

    def _dot(self, d, camera, point, rgb, radius: float) -> None:
        (px,), (front,) = camera.project(point)
        if front:
            r = self._px(radius)
            d.ellipse([px[0] - r, px[1] - r, px[0] + r, px[1] + r], fill=rgb + (255,), outline=(255, 255, 255, 255))

    def _ring(self, d, camera, point, rgb, radius: float) -> None:
        (px,), (front,) = camera.project(point)
        if front:
            r = self._px(radius)
            d.ellipse([px[0] - r, px[1] - r, px[0] + r, px[1] + r], outline=rgb + (255,), width=self._px(2))

    def _com(self, d, camera, point) -> None:
        """The CoM symbol: a disc quartered black and white."""
        (px,), (front,) = camera.project(point)
        if not front:
            return
        r = self._px(7)
        box = [px[0] - r, px[1] - r, px[0] + r, px[1] + r]
        d.ellipse(box, fill=(255, 255, 255, 255), outline=(0, 0, 0, 255), width=1)
        d.pieslice(box, 0, 90, fill=(0, 0, 0, 255))
        d.pieslice(box, 180, 270, fill=(0, 0, 0, 255))

    def _arrow(self, d, camera, tip, force_N) -> None:
        force = np.asarray(force_N, float)
        magnitude = float(np.linalg.norm(force))
        if magnitude <= 0:
            return
        tail = np.asarray(tip, float) - PUSH_M_PER_N * force
        (a, b), front = camera.project(np.array([tail, tip]))
        if not front.all():
            return
        d.line([tuple(a), tuple(b)], fill=PUSH_RGB + (255,), width=self._px(4))
        direction = (b - a) / max(np.linalg.norm(b - a), 1e-9)
        normal = np.array([-direction[1], direction[0]])
        head = self._px(14)
        d.polygon([tuple(b), tuple(b - head * direction + 0.5 * head * normal),
                   tuple(b - head * direction - 0.5 * head * normal)], fill=PUSH_RGB + (255,))
        d.text(tuple(a + [4, -4]), f"push {magnitude:.0f} N", fill=PUSH_RGB + (255,), font=self.font,
               anchor="rb" if direction[0] > 0 else "lb")

    def _hud(self, d, state: FrameState) -> None:
        pad = self._px(8)
        phase = state.phase or "-"
        if state.support in ("left", "right") and phase == "single":
            phase = f"single support ({state.support})"
        elif phase == "double":
            phase = "double support"
        lines = [f"t = {state.t_s:5.2f} s", f"phase: {phase}"]
        if state.commanded_vx_mps is not None:
            lines.append(f"vx command: {state.commanded_vx_mps:.2f} m/s")
        text = "\n".join(lines)
        box = d.multiline_textbbox((pad, pad), text, font=self.font, spacing=self._px(3))
        d.rectangle([box[0] - pad // 2, box[1] - pad // 2, box[2] + pad // 2, box[3] + pad // 2],
                    fill=(255, 255, 255, 190))
        d.multiline_text((pad, pad), text, fill=(0, 0, 0, 255), font=self.font, spacing=self._px(3))
        if self.name:
            d.text((self.width - pad, pad), self.name, fill=(40, 40, 40, 255), font=self.font, anchor="ra")
        x, y = pad, self.height - pad
        for label, rgb in (("ZMP (MPC)", ZMP_RGB), ("CoP (measured)", COP_RGB), ("CoM track", COM_RGB),
                           ("left", SIDE_RGB["left"]), ("right", SIDE_RGB["right"])):
            r = max(2, self.small_size // 3)
            d.rectangle([x, y - 2 * r - 1, x + 2 * r, y - 1], fill=rgb + (255,))
            d.text((x + 3 * r, y), label, fill=(30, 30, 30, 255), font=self.small, anchor="ld")
            x += 3 * r + d.textlength(label, font=self.small) + 1.5 * self.small_size
        if state.fall is not None:
            t_fall, reason = state.fall
            border = self._px(6)
            d.rectangle([0, 0, self.width - 1, self.height - 1], outline=PUSH_RGB + (255,), width=border)
            banner = f"FALL at t = {t_fall:.2f} s"
            cx, cy = self.width / 2, self.height * 0.16
            bbox = d.textbbox((cx, cy), banner, font=self.big, anchor="mm")
            d.rectangle([bbox[0] - pad, bbox[1] - pad, bbox[2] + pad, bbox[3] + pad], fill=PUSH_RGB + (230,))
            d.text((cx, cy), banner, fill=(255, 255, 255, 255), font=self.big, anchor="mm")
            if reason:
                d.text((cx, bbox[3] + 2 * pad), reason[:80], fill=PUSH_RGB + (255,), font=self.small, anchor="mt")

    def draw(self, rgb: np.ndarray, seg: np.ndarray, robot_id: int | None, camera: Camera,
             state: FrameState, terrain, trails: dict) -> np.ndarray:
        """The frame (h, w, 3) uint8 with every overlay drawn on it."""
        base = Image.fromarray(rgb).convert("RGBA")
        ground = self._ground_layer(camera, state, terrain, trails)
        if robot_id is not None:     # the robot hides what lies on the ground behind it
            alpha = np.array(ground.getchannel("A"))
            alpha[(seg & ((1 << 24) - 1)) == robot_id] = 0
            ground.putalpha(Image.fromarray(alpha))
        frame = Image.alpha_composite(base, ground)
        top = ImageDraw.Draw(frame, "RGBA")
        self._gait(top, camera, state, trails)
        com = state.mpc_com_m if state.mpc_com_m is not None else state.com_m
        for push in state.pushes:
            tip = state.com_m if state.com_m is not None else com
            if tip is not None:
                self._arrow(top, camera, tip, push.force_N)
        if com is not None:
            self._com(top, camera, com)
        self._hud(top, state)
        return np.asarray(frame.convert("RGB"))
