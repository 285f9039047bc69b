"""What the viser scene shows: the flag robot posed by a `joints` stream (the
studio's robot page draws the same robot in meshcat), or a glove's hand."""

from __future__ import annotations

import math

import numpy as np
import viser

# As the studio's robot (backend/server/src/methods/rnn/robot.rs): a joint of
# ±0.8 (UP/DOWN) pitches the arm 1.75 × 0.8 rad above or below level.
RADIANS_PER_UNIT = 1.75
SHOULDER_HEIGHT = 0.6
SHOULDER_SIDE = 0.24
ARM_LENGTH = 0.45
GREY = (176, 180, 184)


def pitch(angle: float) -> tuple[float, float, float, float]:
    """The quaternion (w, x, y, z) that lifts +x toward +z by `angle`."""
    return (math.cos(angle / 2), 0.0, -math.sin(angle / 2), 0.0)


class FlagRobot:
    """A torso, a head and two arms whose shoulders pitch."""

    def __init__(self, server: viser.ViserServer) -> None:
        scene = server.scene
        scene.add_box("/robot/torso", GREY, (0.22, 0.36, 0.45), position=(0.0, 0.0, 0.375))
        scene.add_icosphere("/robot/head", 0.12, GREY, position=(0.0, 0.0, 0.76))
        self.arms = []
        for side, y, colour in (("left", SHOULDER_SIDE, (214, 39, 40)), ("right", -SHOULDER_SIDE, (31, 119, 180))):
            arm = scene.add_frame(f"/robot/{side}_arm", show_axes=False, position=(0.0, y, SHOULDER_HEIGHT))
            scene.add_box(f"/robot/{side}_arm/link", (138, 144, 150), (ARM_LENGTH, 0.07, 0.07), position=(ARM_LENGTH / 2, 0.0, 0.0))
            scene.add_box(f"/robot/{side}_arm/flag", colour, (0.2, 0.02, 0.15), position=(ARM_LENGTH + 0.19, 0.0, 0.075))
            self.arms.append(arm)

    def show(self, joints: list[float]) -> None:
        for arm, j in zip(self.arms, joints):
            arm.wxyz = pitch(j * RADIANS_PER_UNIT)


class GloveHand:
    """The glove's hand skeleton: its joints as points, its bones as lines."""

    def __init__(self, server: viser.ViserServer, hand: dict) -> None:
        self.server = server
        self.frames = np.asarray(hand["points"], dtype=np.float32)
        self.bones = np.asarray(hand["bones"], dtype=np.int64)
        self.show(0)

    def show(self, frame: int) -> None:
        points = self.frames[min(frame, len(self.frames) - 1)]
        self.server.scene.add_point_cloud("/hand/joints", points, (230, 160, 60), point_size=0.008)
        segments = points[self.bones]
        self.server.scene.add_line_segments("/hand/bones", segments, (200, 200, 200), thickness=0.004)
