"""A top-down picture of a car on its course, as a numpy RGB image (for ``render_mode=
"rgb_array"``)."""

from __future__ import annotations

import math
from typing import Any, Dict, Tuple

import numpy as np

ASPHALT = (90, 90, 96)
LINE = (235, 235, 235)
PATH = (130, 150, 130)
CONE = (255, 140, 0)
CAR = (40, 110, 230)
NOSE = (250, 250, 60)


def top_down(
    course: Dict[str, Any],
    pose: Tuple[float, float, float],
    size_px: Tuple[int, int] = (320, 480),
    m_per_px: float = 0.08,
) -> np.ndarray:
    """The course around the car at ``pose`` (x, y in m, yaw in rad, ISO 8855: x forward,
    y left), the car at the centre heading right, ``size_px`` (height, width) pixels of
    ``m_per_px`` metres: a (height, width, 3) uint8 image. Lane lines are white, the path
    green-grey, cones orange, the car blue with a yellow nose."""
    h, w = size_px
    img = np.empty((h, w, 3), np.uint8)
    img[:] = ASPHALT
    x0, y0, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)

    def to_px(points: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        # World -> car frame (forward, left) -> pixels (column right, row down).
        dx, dy = points[:, 0] - x0, points[:, 1] - y0
        fwd, left = c * dx + s * dy, -s * dx + c * dy
        return (h / 2 - left / m_per_px).astype(int), (w / 2 + fwd / m_per_px).astype(int)

    def plot(points: np.ndarray, colour, radius: int = 0) -> None:
        rows, cols = to_px(points)
        for dr in range(-radius, radius + 1):
            for dc in range(-radius, radius + 1):
                r, k = rows + dr, cols + dc
                inside = (r >= 0) & (r < h) & (k >= 0) & (k < w)
                img[r[inside], k[inside]] = colour

    def polyline(points, colour) -> None:
        p = np.asarray(points, float)
        if len(p) < 2:
            return
        seg = np.diff(p, axis=0)
        n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / (0.5 * m_per_px))).astype(int)
        dense = np.concatenate(
            [p[i] + np.outer(np.arange(n[i]) / n[i], seg[i]) for i in range(len(seg))] + [p[-1:]]
        )
        plot(dense, colour)

    if course.get("path"):
        polyline(course["path"], PATH)
    for line in course.get("boundaries", []):
        polyline(line, LINE)
    if course.get("cones"):
        plot(np.asarray(course["cones"], float), CONE, radius=2)
    # The car: the pixels whose centre lies inside its outline.
    length, width = course["body_length_m"], course["body_width_m"]
    rows, cols = np.mgrid[0:h, 0:w]
    fwd = (cols - w / 2) * m_per_px
    left = (h / 2 - rows) * m_per_px
    body = (np.abs(fwd) <= length / 2) & (np.abs(left) <= width / 2)
    img[body] = CAR
    img[body & (fwd > 0.35 * length)] = NOSE
    return img
