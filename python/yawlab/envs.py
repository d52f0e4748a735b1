"""Gymnasium environments over yawlab's closed loop (``yawlab._core.Episode``).

``yawlab/YawControl-v0`` (:class:`YawControlEnv`): the stability-control task. A driver runs
a maneuver; the agent adds per-wheel torque changes at the control rate, as an ESC or a
torque-vectoring controller does, and is rewarded for keeping the yaw rate on its reference
and the sideslip inside its bound with little effort.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Sequence, Tuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _core
from .render import top_down

#: Gravity, m/s^2 (the sideslip bound's g).
GRAVITY_MPS2 = 9.80665

#: The largest cost per second of one control step; a spin or leaving the course costs it
#: for the rest of the run's duration.
COST_LIMIT = 10.0

# Finite bounds of the observation (float32), in the order of ``_core.OBSERVATION``:
# speed, yaw rate, yaw-rate reference, a_x, a_y, steering-wheel angle, four wheel speeds,
# sideslip. Observations are clipped to them (sensor noise can reach past a physical bound).
_OBS_LOW = np.array([0, -5, -5, -30, -30, -20, -50, -50, -50, -50, -math.pi], np.float32)
_OBS_HIGH = np.array([100, 5, 5, 30, 30, 20, 500, 500, 500, 500, math.pi], np.float32)


def _sideslip_excess(sideslip: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """How far the sideslip (rad) is beyond its bound atan(0.02 mu g) (Rajamani, sec. 8)."""
    return np.maximum(0.0, np.abs(sideslip) - np.arctan(0.02 * mu * GRAVITY_MPS2))


def _reward(
    yaw_rate: np.ndarray,
    reference: np.ndarray,
    sideslip: np.ndarray,
    mu: np.ndarray,
    action: np.ndarray,
    dt: float,
    terminated: np.ndarray,
    time_left: np.ndarray,
) -> np.ndarray:
    """The reward of :class:`YawControlEnv` (its docstring has the formula), per env."""
    excess = _sideslip_excess(sideslip, mu)
    cost = (
        (yaw_rate - reference) ** 2 / 0.1**2
        + excess**2 / 0.01**2
        + 0.1 * np.sum(action * action, axis=-1)
    )
    reward = -dt * np.minimum(cost, COST_LIMIT)
    return reward - np.where(terminated, COST_LIMIT * np.maximum(0.0, time_left), 0.0)


def _reward_v1(
    obs: np.ndarray,
    yaw_rate: np.ndarray,
    sideslip: np.ndarray,
    mu: np.ndarray,
    action: np.ndarray,
    dt: float,
    terminated: np.ndarray,
    time_left: np.ndarray,
) -> np.ndarray:
    """The reward of :class:`YawControlEnvV1` (its docstring has the formula), per env."""
    excess = _sideslip_excess(sideslip, mu)
    cost = (
        excess**2 / 0.01**2
        + 0.1 * np.sum(action * action, axis=-1)
        + 0.5 * np.sum(np.abs(action), axis=-1)
    )
    # The lateral acceleration the car makes towards the driver's steering, as a share of
    # what the road can give, counted in full from a steering-wheel angle of 0.1 rad (below
    # it in proportion: driving straight, the sign of a sensor's bias earns nothing).
    delta = obs[..., 5]
    response = np.clip(obs[..., 4] * np.sign(delta) / (mu * GRAVITY_MPS2), 0.0, 1.0)
    response = response * np.minimum(1.0, np.abs(delta) / 0.1)
    reward = -dt * (np.minimum(cost, COST_LIMIT) - response)
    # Ending early never pays: the bonus is at most 1 per second, the limit's cost 10.
    return reward - np.where(terminated, COST_LIMIT * np.maximum(0.0, time_left), 0.0)


#: The ending codes of ``_core.EpisodeBatch.packed``.
_ENDINGS = (None, "completed", "finished", "spun", "left_course")

#: The maneuvers whose steering amplitude is drawn (times A, FMVSS 126's A).
_AMPLITUDE_MANEUVERS = ("sine_with_dwell", "random_steer")

#: The maneuvers an episode is drawn from by default.
DEFAULT_MANEUVERS = ("lane_change", "sine_with_dwell", "random_steer")

#: What ``reset(options=...)`` may fix.
_RESET_OPTIONS = ("maneuver", "speed_kmh", "mu", "amplitude_factor", "mirrored", "split_mu")

#: The low side's friction of an episode drawn on a split road (``split_share``).
SPLIT_LOW_MU = (0.1, 0.3)


def _draw(
    rng: np.random.Generator,
    maneuvers: Sequence[str],
    speed_kmh: Tuple[float, float],
    mu: Tuple[float, float],
    amplitude_factor: Tuple[float, float],
    fixed: Dict[str, Any],
    mirror: bool = False,
    split_share: float = 0.0,
) -> Dict[str, Any]:
    """One episode's maneuver, speed (km/h), road friction, steering amplitude factor (None
    for maneuvers without one), seed (of the sensors, and of the random steering) and, with
    ``mirror``, whether it is the mirror image (steering right for left; drawn after the
    seed, with probability 1/2), and with ``split_share`` > 0, whether the road is split
    (with that probability; drawn last): (mu, low) left and right, low from
    :data:`SPLIT_LOW_MU` (mirrored: right and left); otherwise ``split_mu`` is None. Drawn
    from ``rng`` unless ``fixed`` has them."""
    maneuver = fixed.get("maneuver") or maneuvers[int(rng.integers(len(maneuvers)))]
    speed = fixed.get("speed_kmh")
    speed = float(rng.uniform(*speed_kmh)) if speed is None else float(speed)
    friction = fixed.get("mu")
    friction = float(rng.uniform(*mu)) if friction is None else float(friction)
    amplitude = None
    if maneuver not in _AMPLITUDE_MANEUVERS and "amplitude_factor" in fixed:
        raise ValueError(
            f"amplitude_factor is the sine with dwell's and the random steering's; "
            f"{maneuver!r} takes none"
        )
    if maneuver in _AMPLITUDE_MANEUVERS:
        amplitude = fixed.get("amplitude_factor")
        amplitude = (
            float(rng.uniform(*amplitude_factor)) if amplitude is None else float(amplitude)
        )
    seed = int(rng.integers(2**63 - 1))
    mirrored = fixed.get("mirrored")
    if mirrored is None:
        mirrored = bool(rng.integers(2)) if mirror else False
    if "split_mu" in fixed:
        split = fixed["split_mu"]
        split = None if split is None else (float(split[0]), float(split[1]))
    elif split_share > 0 and rng.uniform() < split_share:
        split = (friction, float(rng.uniform(*SPLIT_LOW_MU)))
    else:
        split = None
    return {
        "maneuver": maneuver,
        "speed_kmh": speed,
        "mu": friction,
        "amplitude_factor": amplitude,
        "seed": seed,
        "mirrored": bool(mirrored),
        "split_mu": split,
    }


def _fixed_options(options: Optional[Dict[str, Any]]) -> Dict[str, Any]:
    options = dict(options or {})
    fixed = {k: options.pop(k) for k in _RESET_OPTIONS if k in options}
    if options:
        raise ValueError(f"unknown reset options: {sorted(options)}; the options are {_RESET_OPTIONS}")
    return fixed


def _checked_action(action: Any, size: int) -> np.ndarray:
    """``action`` as float64 of shape (size,), clipped to [-1, 1]; ValueError for another
    shape or a value that is not finite."""
    a = np.asarray(action, dtype=np.float64)
    if a.shape != (size,):
        raise ValueError(f"the action must have shape ({size},), not {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"the action must be finite, not {a.tolist()}")
    return np.clip(a, -1.0, 1.0)


def _draw_episode(episode: "_core.Episode") -> np.ndarray:
    """A top-down picture of the episode's car on its course (:func:`top_down`)."""
    truth = episode.truth()
    return top_down(episode.course(), (truth["x_m"], truth["y_m"], truth["yaw_rad"]))


def _check_ranges(
    speed_kmh: Tuple[float, float],
    mu: Tuple[float, float],
    amplitude_factor: Tuple[float, float] = (1.0, 1.0),
) -> None:
    ranges = (("speed_kmh", speed_kmh), ("mu", mu), ("amplitude_factor", amplitude_factor))
    for name, (lo, hi) in ranges:
        if not (0 < lo <= hi and math.isfinite(hi)):
            raise ValueError(f"{name} must be (low, high) with 0 < low <= high, not {(lo, hi)}")


def _checked_share(share: float) -> float:
    if not (0.0 <= share <= 1.0):
        raise ValueError(f"split_share must be within [0, 1], not {share}")
    return float(share)


class YawControlEnv(gym.Env):
    """Keep a car that a driver steers through a maneuver on its yaw-rate reference.

    Each episode runs one maneuver from ``maneuvers`` (drawn uniformly; default the ISO 3888-1
    lane change, the FMVSS 126 sine with dwell's single run, and random steering, a seeded
    sum of sines in 0.2-1.2 Hz for 10 s; the last two at an amplitude drawn from
    ``amplitude_factor`` (low, high) times A, FMVSS 126's A, the standard's 1.5 to 6.5; any
    catalogue maneuver can be named) at a speed drawn
    from ``speed_kmh`` (low, high) on a road whose friction is drawn from ``mu`` (low, high),
    with ``vehicle`` (a preset name or a TOML file). With ``split_share`` > 0 that share of
    the episodes runs on a split road: the drawn mu on the left, a low side drawn from
    :data:`SPLIT_LOW_MU` on the right (``info["split_mu"]``; the reward's mu is then the
    lower side's). ``reset(options=...)`` fixes any of ``maneuver``, ``speed_kmh``, ``mu``,
    ``amplitude_factor``, ``mirrored`` (the maneuver's mirror image, steering right for
    left) and ``split_mu`` ((left, right), or None for a uniform road) for that episode.

    Observation (float32, 11): speed (m/s), yaw rate (rad/s), the single-track yaw-rate
    reference (rad/s), a_x, a_y (m/s^2), steering-wheel angle (rad), the four wheel speeds
    (rad/s), and the sideslip (rad): the true one with ``sensors="ideal"``, else the estimate
    of yawlab's controllers (a kinematic integration of a_y - r v_x blended with the
    single-track model's) from the production sensors, which are noisy, biased and quantised,
    seeded from the episode's seed.

    Action (float32, 4, in [-1, 1]): per wheel FL, FR, RL, RR, a negative value brakes that
    wheel with that share of its brake's largest torque, a positive one drives it with that
    share of its motor's (nothing without a motor). With ``base_controller`` (a Rust
    controller's name, ``"pid"``, ``"lqr"`` or ``"mpc"``, with its default parameters, run
    at ``control_rate_hz``) the agent is a residual policy: its action is added to that
    controller's command at every step (per wheel, a negative value adds braking to the
    base's, a positive one takes back the braking the base adds, never its release of the
    driver's brake, and drives a wheel with a motor), and an action of zeros drives the car
    as the base controller alone does. The reward's effort term is the action's, the residual.

    Reward per control step of length dt (s), with the true yaw rate r, reference r_ref,
    sideslip beta, its bound beta_max = atan(0.02 mu g) (Rajamani, sec. 8) and action a::

        cost = (r - r_ref)^2 / 0.1^2 + max(0, |beta| - beta_max)^2 / 0.01^2 + 0.1 * sum(a^2)
        reward = -dt * min(cost, COST_LIMIT)

    and, when the car spins or leaves the course (terminated), ``-COST_LIMIT`` times the
    time left of the run's duration: ending the run early never pays. Truncated at the
    maneuver's end. At
    the end of an episode ``info["metrics"]`` holds the maneuver's metrics and
    ``info["ending"]`` how it ended.
    """

    metadata: Dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 25}

    #: Whether episodes are drawn mirrored half of the time (v1).
    mirror_episodes = False

    @staticmethod
    def reward(obs, yaw_rate, sideslip, mu, action, dt, terminated, time_left):  # type: ignore[no-untyped-def]
        """This version's reward per env (see the class docstring) from the observation
        (float64; the yaw-rate reference in it), the true yaw rate and sideslip, the road's
        friction, the action, the step's length, and how the episode stands."""
        return _reward(yaw_rate, obs[..., 2], sideslip, mu, action, dt, terminated, time_left)

    def __init__(
        self,
        vehicle: str = "seed_car",
        maneuvers: Sequence[str] = DEFAULT_MANEUVERS,
        speed_kmh: Tuple[float, float] = (60.0, 100.0),
        mu: Tuple[float, float] = (0.5, 1.0),
        sensors: str = "production",
        control_rate_hz: float = 100.0,
        render_mode: Optional[str] = None,
        amplitude_factor: Tuple[float, float] = (1.5, 6.5),
        base_controller: Optional[str] = None,
        split_share: float = 0.0,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.render_mode = render_mode
        if not maneuvers:
            raise ValueError("maneuvers must name at least one maneuver")
        _check_ranges(speed_kmh, mu, amplitude_factor)
        self.split_share = _checked_share(split_share)
        self.vehicle = vehicle
        self.maneuvers = tuple(maneuvers)
        self.speed_kmh = (float(speed_kmh[0]), float(speed_kmh[1]))
        self.mu = (float(mu[0]), float(mu[1]))
        self.amplitude_factor = (float(amplitude_factor[0]), float(amplitude_factor[1]))
        self.sensors = sensors
        self.base_controller = base_controller
        self.control_rate_hz = float(control_rate_hz)
        self.dt = 1.0 / self.control_rate_hz
        self.observation_space = spaces.Box(_OBS_LOW, _OBS_HIGH, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self._episode: Optional[_core.Episode] = None
        self._mu = 1.0
        # Built once: the arguments are checked (and a bad vehicle or maneuver refused) here.
        self._start(self.maneuvers[0], self.speed_kmh[0], self.mu[0], 0)

    def _start(
        self,
        maneuver: str,
        speed_kmh: float,
        mu: float,
        seed: int,
        amplitude_factor: Optional[float] = None,
        mirrored: bool = False,
        split_mu: Optional[Tuple[float, float]] = None,
    ) -> None:
        self._episode = _core.Episode(
            maneuver,
            self.vehicle,
            speed_kmh=speed_kmh,
            mu=None if split_mu else mu,
            split_mu=split_mu,
            mirrored=mirrored,
            sensors=self.sensors,
            seed=seed,
            control_rate_hz=self.control_rate_hz,
            amplitude_factor=amplitude_factor,
            # The trace (for the metrics at the end) once per control step.
            record_every=0,
            base_controller=self.base_controller,
        )
        # The reward's friction: the lower side's on a split road.
        self._mu = min(split_mu) if split_mu else mu

    def _observation(self) -> np.ndarray:
        assert self._episode is not None
        obs = self._episode.observation().astype(np.float32)
        return np.clip(obs, _OBS_LOW, _OBS_HIGH)

    def render(self) -> Optional[np.ndarray]:
        """With ``render_mode="rgb_array"``: a top-down picture of the car on its course,
        a (320, 480, 3) uint8 array centred on the car (see :func:`yawlab.render.top_down`)."""
        if self.render_mode != "rgb_array" or self._episode is None:
            return None
        return _draw_episode(self._episode)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        fixed = _fixed_options(options)
        d = _draw(
            self.np_random,
            self.maneuvers,
            self.speed_kmh,
            self.mu,
            self.amplitude_factor,
            fixed,
            self.mirror_episodes,
            self.split_share,
        )
        self._start(
            d["maneuver"],
            d["speed_kmh"],
            d["mu"],
            d["seed"],
            d["amplitude_factor"],
            d["mirrored"],
            d["split_mu"],
        )
        info = {k: d[k] for k in ("maneuver", "speed_kmh", "mu")}
        if self.mirror_episodes or d["mirrored"]:
            info["mirrored"] = d["mirrored"]
        if self.split_share > 0 or d["split_mu"] is not None:
            info["split_mu"] = d["split_mu"]
        if d["amplitude_factor"] is not None:
            info["amplitude_factor"] = d["amplitude_factor"]
        return self._observation(), info

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        if self._episode is None:
            raise RuntimeError("call reset() before step()")
        a = _checked_action(action, 4)
        episode = self._episode
        episode.step(a)
        truth = episode.truth()
        obs = self._observation()
        ending = episode.ending
        terminated = ending in ("spun", "left_course")
        # The reference from the observation (what the agent sees), the errors from the truth.
        reward = float(
            self.reward(
                obs.astype(np.float64),
                np.float64(truth["yaw_rate_radps"]),
                np.float64(truth["sideslip_rad"]),
                np.float64(self._mu),
                a,
                self.dt,
                np.bool_(terminated),
                np.float64(episode.duration_s - episode.time_s),
            )
        )
        truncated = ending in ("completed", "finished")
        info: Dict[str, Any] = {}
        if ending is not None:
            info["ending"] = ending
            info["metrics"] = episode.report()
        return obs, reward, bool(terminated), bool(truncated), info


class YawControlVectorEnv(VectorEnv):
    """``num_envs`` :class:`YawControlEnv` episodes stepped in one native call, in parallel
    (``threads``, 0: one per core) with the GIL released: ``gymnasium.make_vec(
    "yawlab/YawControl-v0", num_envs=N)``. The same arguments as :class:`YawControlEnv`.

    Autoreset (``autoreset_mode``, also in ``metadata["autoreset_mode"]``), as Gymnasium
    documents it:

    - ``AutoresetMode.NEXT_STEP`` (the default): the step after a sub-env ended resets it,
      ignores its action, and returns its first observation with reward 0 and neither flag
      set. At the end of a sub-env's episode ``info["ending"][i]`` says how it ended.
    - ``AutoresetMode.SAME_STEP``: a sub-env that ends is reset within the same step; the
      step returns its new episode's first observation, with the last one in
      ``info["final_obs"][i]`` and how it ended in ``info["final_info"]["ending"][i]``
      (``info["_final_obs"]`` marks them). Stable-Baselines3's adapter
      (:class:`yawlab.sb3.Sb3VecEnv`) uses this mode.

    Each sub-env steps on its own, so results do not depend on ``threads``.
    ``reset(options=...)`` fixes ``maneuver``, ``speed_kmh``, ``mu`` or ``amplitude_factor``
    for every sub-env.
    """

    metadata: Dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    #: As :class:`YawControlEnv`'s.
    mirror_episodes = YawControlEnv.mirror_episodes
    reward = staticmethod(YawControlEnv.reward)

    def __init__(
        self,
        num_envs: int = 1,
        vehicle: str = "seed_car",
        maneuvers: Sequence[str] = DEFAULT_MANEUVERS,
        speed_kmh: Tuple[float, float] = (60.0, 100.0),
        mu: Tuple[float, float] = (0.5, 1.0),
        sensors: str = "production",
        control_rate_hz: float = 100.0,
        threads: int = 0,
        amplitude_factor: Tuple[float, float] = (1.5, 6.5),
        autoreset_mode: Any = AutoresetMode.NEXT_STEP,
        base_controller: Optional[str] = None,
        split_share: float = 0.0,
    ) -> None:
        modes = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
        autoreset_mode = AutoresetMode(autoreset_mode)
        if autoreset_mode not in modes:
            raise ValueError(f"autoreset_mode must be NEXT_STEP or SAME_STEP, not {autoreset_mode}")
        self.autoreset_mode = autoreset_mode
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, not {num_envs}")
        if not maneuvers:
            raise ValueError("maneuvers must name at least one maneuver")
        _check_ranges(speed_kmh, mu, amplitude_factor)
        self.split_share = _checked_share(split_share)
        self.num_envs = int(num_envs)
        self.maneuvers = tuple(maneuvers)
        self.speed_kmh = (float(speed_kmh[0]), float(speed_kmh[1]))
        self.mu = (float(mu[0]), float(mu[1]))
        self.amplitude_factor = (float(amplitude_factor[0]), float(amplitude_factor[1]))
        self.dt = 1.0 / float(control_rate_hz)
        self.single_observation_space = spaces.Box(_OBS_LOW, _OBS_HIGH, dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._batch = _core.EpisodeBatch(
            self.num_envs,
            vehicle,
            sensors=sensors,
            control_rate_hz=float(control_rate_hz),
            threads=int(threads),
            base_controller=base_controller,
        )
        self._mu = np.ones(self.num_envs)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._fixed: Dict[str, Any] = {}
        # Checks the maneuvers and the vehicle now.
        for name in self.maneuvers:
            self._batch.reset(0, name, self.speed_kmh[0], self.mu[0], 0)

    def _reset_one(self, i: int) -> None:
        d = _draw(
            self.np_random,
            self.maneuvers,
            self.speed_kmh,
            self.mu,
            self.amplitude_factor,
            self._fixed,
            self.mirror_episodes,
            self.split_share,
        )
        self._batch.reset(
            i,
            d["maneuver"],
            d["speed_kmh"],
            d["mu"],
            d["seed"],
            d["amplitude_factor"],
            d["mirrored"],
            d["split_mu"],
        )
        self._mu[i] = min(d["split_mu"]) if d["split_mu"] else d["mu"]

    def _observations(self, packed: np.ndarray) -> np.ndarray:
        obs = packed[:, :11].astype(np.float32)
        np.maximum(obs, _OBS_LOW, out=obs)
        return np.minimum(obs, _OBS_HIGH, out=obs)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        self._fixed = _fixed_options(options)
        for i in range(self.num_envs):
            self._reset_one(i)
        self._autoreset[:] = False
        return self._observations(self._batch.packed()), {}

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        a = np.array(actions, dtype=np.float64)  # a new, contiguous array
        if a.shape != (self.num_envs, 4):
            raise ValueError(f"the actions must have shape ({self.num_envs}, 4), not {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError("the actions must be finite")
        np.maximum(a, -1.0, out=a)
        np.minimum(a, 1.0, out=a)
        resetting = self._autoreset.copy()
        go = None
        if resetting.any():
            for i in np.flatnonzero(resetting):
                self._reset_one(int(i))
            go = (~resetting).tolist()
        # One array: observation, true yaw rate and sideslip, time left, ending code.
        packed = self._batch.step(a, go)
        obs = self._observations(packed)
        code = packed[:, 14]
        ended = (code > 0) & ~resetting
        terminated = ended & (code >= 3)
        truncated = ended & ~terminated
        rewards = self.reward(
            obs.astype(np.float64),
            packed[:, 11],
            packed[:, 12],
            self._mu,
            a,
            self.dt,
            terminated,
            packed[:, 13],
        )
        rewards = np.where(resetting, 0.0, rewards)
        info: Dict[str, Any] = {}
        if ended.any():
            endings: Dict[str, Any] = {
                "ending": np.array(
                    [_ENDINGS[int(c)] if d else None for c, d in zip(code, ended)], dtype=object
                ),
                "_ending": ended,
            }
            if self.autoreset_mode == AutoresetMode.SAME_STEP:
                final_obs = np.empty(self.num_envs, dtype=object)
                for i in np.flatnonzero(ended):
                    final_obs[i] = obs[i].copy()
                    self._reset_one(int(i))
                obs = self._observations(self._batch.packed())
                info.update(final_obs=final_obs, _final_obs=ended, final_info=endings)
                info["_final_info"] = ended
            else:
                info.update(endings)
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = terminated | truncated
        return obs, rewards, terminated, truncated, info


class YawControlEnvV1(YawControlEnv):
    """``yawlab/YawControl-v1``: :class:`YawControlEnv` with the two changes that let a
    trained policy pass the FMVSS 126 sine with dwell on dry and slippery roads.

    - Every episode is the maneuver or its mirror image with probability 1/2 (the sine
      with dwell steering right first, the lane change to the right; drawn after the seed,
      ``info["mirrored"]``, and the ``mirrored`` reset option fixes it). v0 runs every
      maneuver as the catalogue has it, so a policy never saw the standard's other side.
    - The reward judges what the standard judges, stability and responsiveness, rather than
      the yaw rate's distance to the single-track reference (which on a slippery road is the
      friction-limited yaw rate: tracking it there means braking the lateral response away,
      which FMVSS 126's displacement criterion fails). Per control step of length dt (s),
      with the true sideslip beta, its bound beta_max = atan(0.02 mu g), the action a, the
      measured a_y and the steering-wheel angle delta (the observation's)::

          cost = max(0, |beta| - beta_max)^2 / 0.01^2 + 0.1 * sum(a^2) + 0.5 * sum(|a|)
          response = clip(a_y * sign(delta) / (mu g), 0, 1) * min(1, |delta| / 0.1 rad)
          reward = -dt * (min(cost, COST_LIMIT) - response)

      and, when the car spins or leaves the course, ``-COST_LIMIT`` times the time left of
      the run's duration, as in v0 (the response bonus is at most 1 per second, so ending
      early never pays). The linear effort term keeps a residual policy
      (``base_controller``) at zero where acting does not pay.

    Observation, action, options and the rest are v0's.
    """

    mirror_episodes = True
    reward = staticmethod(_reward_v1)


class YawControlVectorEnvV1(YawControlVectorEnv):
    """The native vector env of ``yawlab/YawControl-v1`` (:class:`YawControlEnvV1`'s
    episodes and reward; otherwise :class:`YawControlVectorEnv`)."""

    mirror_episodes = True
    reward = staticmethod(_reward_v1)
