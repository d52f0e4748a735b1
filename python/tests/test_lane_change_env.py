"""yawlab/LaneChange-v0: a car steered into the cones or not steered at all ends its
episode there; a simple preview driver written against the observation gets through the course and
earns the progress reward; the driving primitives (steering robot, path view, cone count)
do what they say."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import yawlab  # noqa: F401  (registers the environments)
from yawlab import _core
from yawlab.lane_change import PREVIEW_M, STEER_MAX_RAD

ID = "yawlab/LaneChange-v0"


def preview_driver(obs: np.ndarray) -> np.ndarray:
    """Steer toward the path 5 m ahead (pure pursuit on the observed preview: the
    steering-wheel angle of the arc through that point, wheelbase 2.6 m, ratio 16; with 10 m
    or more it cuts the corners into the cones at 60 km/h)."""
    y_ahead = float(obs[6 + PREVIEW_M.index(5.0)])
    road_wheel = math.atan(2.0 * 2.6 * y_ahead / 5.0**2)
    action = np.zeros(5, np.float32)
    action[0] = np.clip(16.0 * road_wheel / STEER_MAX_RAD, -1.0, 1.0)
    return action


def drive(env: gym.Env, policy, seed: int, options=None) -> tuple:
    obs, _ = env.reset(seed=seed, options=options)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        assert env.observation_space.contains(obs)
        if terminated or truncated:
            return total, terminated, truncated, info, steps


def test_gymnasium_env_checker_passes():
    check_env(gym.make(ID).unwrapped)


def test_a_car_steered_into_the_cones_ends_the_episode_there():
    env = gym.make(ID)
    left = np.array([0.2, 0, 0, 0, 0], np.float32)
    total, terminated, _, info, steps = drive(
        env, lambda obs: left, 0, {"speed_kmh": 70.0, "mu": 1.0}
    )
    assert terminated and info["ending"] == "cone_hit" and info["cones_hit"] >= 1
    # Into lane 1's left cones within its 15 m (and the 15 m run-in): little progress, and
    # the crash cost.
    assert total < -0.8, total
    assert steps < 100


def test_an_unsteered_car_leaves_the_course():
    # Straight on, it passes right of the side lane's cones and is terminated for leaving
    # the course (the CG too far from the path) before it could reach the exit lane.
    env = gym.make(ID)
    total, terminated, _, info, _ = drive(
        env, lambda obs: np.zeros(5, np.float32), 0, {"speed_kmh": 70.0, "mu": 1.0}
    )
    assert terminated and info["ending"] == "left_course"
    assert total < 0.0, total


def test_a_preview_driver_gets_through_without_hitting_a_cone():
    env = gym.make(ID)
    for seed in (1, 2):
        total, terminated, truncated, info, _ = drive(
            env, preview_driver, seed, {"speed_kmh": 60.0, "mu": 1.0}
        )
        assert info["ending"] == "finished" and terminated and not truncated, info["ending"]
        assert info["cones_hit"] == 0
        metrics = {m["name"]: m for m in info["metrics"]}
        assert metrics["course completed"]["value"] == 1.0
        # Nearly all of the progress reward (the path runs 5 m before the start and 20 m
        # beyond the finish line) and a small lane-keeping cost.
        assert 0.6 < total < 0.9, total


def test_the_observation_shows_the_path_ahead():
    env = gym.make(ID)
    obs, _ = env.reset(seed=0, options={"speed_kmh": 60.0})
    # At the start (10 m before the first gate) the car is on the path, heading along it;
    # lane 1 (15 m) lies straight ahead, and the path starts to swerve left (ISO 3888-1's
    # side lane is on the left) 7 m before its end: 18 m ahead.
    assert abs(obs[4]) < 1e-9 and abs(obs[5]) < 1e-9
    np.testing.assert_allclose(obs[6:9], 0.0, atol=1e-9)  # 5 to 15 m
    assert 0.0 < obs[9] < obs[10] < obs[11]  # 20, 25 and 30 m
    for _ in range(75):  # 1.5 s at 60 km/h: 25 m, the first transition in sight
        obs, *_ = env.step(preview_driver(obs))
    assert obs[11] > 0.5, obs  # 30 m ahead the path is well to the left
    assert 0 < obs[12] < 1


def test_the_steering_robot_is_rate_limited():
    episode = _core.Episode("lane_change", speed_kmh=60.0, sensors="ideal", control_rate_hz=50.0)
    episode.steer(1.0, math.radians(1000.0))
    episode.step(np.zeros(4))
    # 1000 deg/s in 1 ms steps: 1 deg at the step the target was set, 19 more within the
    # 20 ms control period, and the next instant's step (which the sensors read): 21 deg
    # of the 57 asked for.
    assert episode.observation()[5] == pytest.approx(math.radians(21.0), rel=1e-9)
    with pytest.raises(ValueError, match="finite"):
        episode.steer(float("nan"), 1.0)
    with pytest.raises(ValueError, match="rate"):
        episode.steer(0.0, 0.0)


def test_cones_are_counted_only_when_asked():
    assert _core.Episode("lane_change").cones_hit is None
    with pytest.raises(ValueError, match="no path"):
        _core.Episode("sine_with_dwell").path_view([5.0])


def test_bad_actions_and_options_are_refused():
    env = gym.make(ID)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0, 0], np.float32))
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"maneuver": "lane_change"})
    with pytest.raises(ValueError, match="maneuver"):
        gym.make(ID, maneuver="sine_with_dwell")


def test_render_draws_the_cones():
    env = gym.make(ID, render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (320, 480, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 2
