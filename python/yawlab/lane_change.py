"""``yawlab/LaneChange-v0`` (:class:`LaneChangeEnv`): the agent drives the ISO 3888-1 double
lane change itself, steering and per-wheel torques, through the closed loop of
``yawlab._core.Episode`` (the maneuver's driver keeps only the pedals, holding the entry
speed)."""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core
from .envs import _check_ranges, _checked_action, _draw_episode

#: Distances ahead of the car at which the path is observed, m.
PREVIEW_M = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0)

#: The steering-wheel angle of action[0] = 1, rad (180 deg; the lane change needs about a
#: third of it at 80 km/h).
STEER_MAX_RAD = math.pi

#: The steering robot's rate limit, rad/s (1000 deg/s, a fast driver's or a steering
#: robot's; FMVSS 126 asks its robot for at least 720 deg/s).
STEER_RATE_RADPS = math.radians(1000.0)

#: The reward's lateral-error scale, m.
LATERAL_SCALE_M = 0.5

#: What a cone hit, a spin or leaving the course costs, once.
CRASH_COST = 1.0

# Observation bounds (float32), in the order of the class docstring.
_OBS_LOW = np.array(
    [0, -5, -30, -20, -20, -math.pi] + [-40.0] * len(PREVIEW_M) + [-0.5], np.float32
)
_OBS_HIGH = np.array(
    [100, 5, 30, 20, 20, math.pi] + [40.0] * len(PREVIEW_M) + [1.5], np.float32
)

_RESET_OPTIONS = ("speed_kmh", "mu")


class LaneChangeEnv(gym.Env):
    """Drive the ISO 3888-1 double lane change (or the ISO 3888-2 obstacle avoidance,
    ``maneuver="obstacle_avoidance"``) through its cone-lined lanes.

    Each episode enters the course at a speed drawn from ``speed_kmh`` (low, high) on a road
    of friction drawn from ``mu`` (low, high), with ``vehicle`` (a preset name or a TOML
    file); ``reset(options=...)`` fixes ``speed_kmh`` or ``mu``. The maneuver's driver holds
    the entry speed with the pedals; the agent steers and may add per-wheel torques.

    Observation (float32, 13): speed (m/s), yaw rate (rad/s), a_y (m/s^2) and the
    steering-wheel angle (rad), from the production (noisy, seeded) or ideal sensors; then
    what a driver sees: the CG's lateral offset from the course's reference path through the
    lane centres (m, positive: left of it), the heading error (the path's heading minus the
    car's, rad), the path's lateral position in the car's axes at ``PREVIEW_M`` (5 to 30 m)
    ahead (m, positive: left), and the progress along the path (its station over its
    length).

    Action (float32, 5, in [-1, 1]): the steering-wheel angle asked for, times
    ``STEER_MAX_RAD`` (180 deg), reached at most at ``STEER_RATE_RADPS`` (1000 deg/s); then
    per wheel FL, FR, RL, RR a torque share as in ``yawlab/YawControl-v0`` (below 0: that
    share of the wheel's brake torque; above: of its motor's).

    Reward per control step of length dt (s), with the station s along the path (m), the
    path's length L (m), the lateral offset e (m) and the wheel actions a::

        reward = (s - s_before) / L - dt * (e / 0.5)^2 - 0.05 * dt * sum(a^2)

    and ``-CRASH_COST`` (1) when the car's outline passes over a cone, spins or leaves the
    course, which terminate the episode. Finishing the course (the CG past the last gate
    and the run-out) terminates it too, with nothing more to gain; running out of the
    maneuver's duration first truncates it. ``info["cones_hit"]`` counts the cones hit;
    at the end ``info["ending"]`` says how it ended ("finished", "completed", "cone_hit",
    "spun", "left_course") and ``info["metrics"]`` holds the maneuver's metrics.
    """

    metadata: Dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        vehicle: str = "seed_car",
        maneuver: str = "lane_change",
        speed_kmh: Tuple[float, float] = (60.0, 80.0),
        mu: Tuple[float, float] = (0.9, 1.0),
        sensors: str = "production",
        control_rate_hz: float = 50.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        if maneuver not in ("lane_change", "obstacle_avoidance"):
            raise ValueError(
                f"maneuver must be 'lane_change' or 'obstacle_avoidance', not {maneuver!r}"
            )
        _check_ranges(speed_kmh, mu)
        self.render_mode = render_mode
        self.vehicle = vehicle
        self.maneuver = maneuver
        self.speed_kmh = (float(speed_kmh[0]), float(speed_kmh[1]))
        self.mu = (float(mu[0]), float(mu[1]))
        self.sensors = sensors
        self.control_rate_hz = float(control_rate_hz)
        self.dt = 1.0 / self.control_rate_hz
        self.observation_space = spaces.Box(_OBS_LOW, _OBS_HIGH, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(5,), dtype=np.float32)
        self._episode: Optional[_core.Episode] = None
        self._view = np.zeros(4 + len(PREVIEW_M))
        self._cones = 0
        # Built once: the arguments are checked here.
        self._start(self.speed_kmh[0], self.mu[0], 0)

    def _start(self, speed_kmh: float, mu: float, seed: int) -> None:
        self._episode = _core.Episode(
            self.maneuver,
            self.vehicle,
            speed_kmh=speed_kmh,
            mu=mu,
            sensors=self.sensors,
            seed=seed,
            control_rate_hz=self.control_rate_hz,
            record_every=0,
            track_cones=True,
        )
        self._view = self._episode.path_view(list(PREVIEW_M))
        self._cones = 0

    def _observation(self) -> np.ndarray:
        assert self._episode is not None
        sensed = self._episode.observation()
        station, length, lateral, heading = self._view[:4]
        obs = np.concatenate(
            (
                # speed, yaw rate, a_y, steering-wheel angle
                sensed[[0, 1, 4, 5]],
                [lateral, heading],
                self._view[4:],
                [station / length],
            )
        ).astype(np.float32)
        return np.clip(obs, _OBS_LOW, _OBS_HIGH)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        fixed = {k: options.pop(k) for k in _RESET_OPTIONS if k in options}
        if options:
            raise ValueError(
                f"unknown reset options: {sorted(options)}; the options are {_RESET_OPTIONS}"
            )
        rng = self.np_random
        speed = fixed.get("speed_kmh")
        speed = float(rng.uniform(*self.speed_kmh)) if speed is None else float(speed)
        friction = fixed.get("mu")
        friction = float(rng.uniform(*self.mu)) if friction is None else float(friction)
        self._start(speed, friction, int(rng.integers(2**63 - 1)))
        return self._observation(), {"speed_kmh": speed, "mu": friction}

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        if self._episode is None:
            raise RuntimeError("call reset() before step()")
        a = _checked_action(action, 5)
        episode = self._episode
        before = self._view[0]
        episode.steer(float(a[0]) * STEER_MAX_RAD, STEER_RATE_RADPS)
        episode.step(np.ascontiguousarray(a[1:]))
        self._view = episode.path_view(list(PREVIEW_M))
        station, length, lateral = self._view[:3]
        cones = int(episode.cones_hit)
        hit = cones > self._cones
        self._cones = cones
        wheels = a[1:]
        reward = (
            (station - before) / length
            - self.dt * (lateral / LATERAL_SCALE_M) ** 2
            - 0.05 * self.dt * float(wheels @ wheels)
        )
        ending = "cone_hit" if hit else episode.ending
        crashed = ending in ("cone_hit", "spun", "left_course")
        if crashed:
            reward -= CRASH_COST
        terminated = crashed or ending == "finished"
        truncated = ending == "completed"
        info: Dict[str, Any] = {"cones_hit": cones}
        if ending is not None:
            info["ending"] = ending
            info["metrics"] = episode.report()
        return self._observation(), float(reward), bool(terminated), bool(truncated), info

    def render(self) -> Optional[np.ndarray]:
        """With ``render_mode="rgb_array"``: a top-down picture of the car among the cones,
        a (320, 480, 3) uint8 array centred on the car (see :func:`yawlab.render.top_down`)."""
        if self.render_mode != "rgb_array" or self._episode is None:
            return None
        return _draw_episode(self._episode)
