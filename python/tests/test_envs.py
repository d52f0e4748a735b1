"""yawlab/YawControl-v0 against Gymnasium's checker, seeding, options and bad actions."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import yawlab  # noqa: F401  (registers the environments)


def test_gymnasium_env_checker_passes():
    # Warnings are errors in these tests (pyproject's filterwarnings).
    check_env(gym.make("yawlab/YawControl-v0").unwrapped)
    check_env(gym.make("yawlab/YawControl-v0", vehicle="sedan", sensors="ideal").unwrapped)


def rollout(env: gym.Env, seed: int, steps: int, action) -> tuple:
    obs, info = env.reset(seed=seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(action(obs))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards), info


def yaw_damper(obs: np.ndarray) -> np.ndarray:
    """Brake the rear wheel on the side that turns the car back towards its reference."""
    error = float(obs[1] - obs[2])
    a = np.zeros(4, np.float32)
    a[3 if error > 0 else 2] = -min(1.0, 3.0 * abs(error))
    return a


def test_same_seed_same_episode():
    env = gym.make("yawlab/YawControl-v0")
    a = rollout(env, 7, 150, yaw_damper)
    b = rollout(env, 7, 150, yaw_damper)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    assert a[2] == b[2]
    c = rollout(env, 8, 150, yaw_damper)
    assert c[2] != a[2] or not np.array_equal(c[0][:10], a[0][:10])


def test_reset_options_fix_the_episode():
    env = gym.make("yawlab/YawControl-v0")
    fixed = {"maneuver": "sine_with_dwell", "speed_kmh": 80.0, "mu": 0.9, "amplitude_factor": 3.0}
    _, info = env.reset(seed=3, options=fixed)
    assert info == fixed
    obs, *_ = env.step(np.zeros(4, np.float32))
    assert obs[0] == pytest.approx(80.0 / 3.6, rel=0.02)
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"amplitude": 2.0})


@pytest.mark.parametrize("maneuver", ["sine_with_dwell", "random_steer"])
def test_a_larger_amplitude_turns_the_car_harder(maneuver):
    env = gym.make("yawlab/YawControl-v0")
    peaks = []
    for amplitude in (1.5, 3.0, 6.0):
        env.reset(
            seed=0,
            options={"maneuver": maneuver, "speed_kmh": 80.0, "mu": 1.0,
                     "amplitude_factor": amplitude},
        )
        peak = 0.0
        for _ in range(300):
            obs, *_ = env.step(np.zeros(4, np.float32))
            peak = max(peak, abs(float(obs[1])))
        peaks.append(peak)
    assert peaks[0] < peaks[1] < peaks[2], peaks
    with pytest.raises(ValueError, match="amplitude_factor"):
        env.reset(options={"maneuver": "lane_change", "amplitude_factor": 2.0})


def test_an_episode_ends_with_the_maneuvers_metrics():
    env = gym.make("yawlab/YawControl-v0")
    env.reset(seed=0, options={"maneuver": "lane_change", "speed_kmh": 60.0, "mu": 1.0})
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(4, np.float32))
        if terminated or truncated:
            break
    # At 60 km/h on a dry road the passive seed car gets through the ISO 3888-1 course.
    assert truncated and not terminated and info["ending"] == "finished"
    names = {m["name"]: m for m in info["metrics"]}
    assert names["course completed"]["value"] == 1.0


def test_effort_costs_reward():
    env = gym.make("yawlab/YawControl-v0")
    _, passive, _ = rollout(env, 11, 60, lambda obs: np.zeros(4, np.float32))
    _, braking, _ = rollout(env, 11, 60, lambda obs: -np.ones(4, np.float32))
    assert braking.sum() < passive.sum()


def test_bad_actions_are_refused():
    env = gym.make("yawlab/YawControl-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, np.nan, 0.0, 0.0], np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(yawlab.VehicleFileError):
        gym.make("yawlab/YawControl-v0", vehicle="no_such_car")
    with pytest.raises(ValueError, match="unknown maneuver"):
        gym.make("yawlab/YawControl-v0", maneuvers=["no_such_maneuver"])


def test_rgb_array_rendering_shows_the_car_and_the_course():
    env = gym.make("yawlab/YawControl-v0", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0, options={"maneuver": "lane_change", "speed_kmh": 80.0, "mu": 1.0})
    for _ in range(250):  # 2.5 s: in the course, between the cones
        env.step(np.zeros(4, np.float32))
    img = env.render()
    assert img.shape == (320, 480, 3) and img.dtype == np.uint8
    from yawlab.render import CAR, CONE

    car = np.all(img == CAR, axis=-1)
    cones = np.all(img == CONE, axis=-1)
    # The car at the centre (a seed car of about 4 m x 1.8 m at 0.08 m per pixel).
    assert car[160, 240] and 600 < car.sum() < 1400, car.sum()
    assert cones.sum() > 20
    plain = gym.make("yawlab/YawControl-v0")
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ValueError, match="render_mode"):
        yawlab.envs.YawControlEnv(render_mode="human")


def test_the_observed_sideslip_is_the_controllers_estimate():
    # Production sensors: the estimate, close to the truth through a sine with dwell that
    # takes the seed car to 6 deg of sideslip; ideal sensors: the truth itself.
    from yawlab import _core

    for sensors in ("production", "ideal"):
        episode = _core.Episode("sine_with_dwell", speed_kmh=80.0, mu=1.0, sensors=sensors)
        observed, true = [], []
        while not episode.done:
            observed.append(episode.observation()[10])
            true.append(episode.truth()["sideslip_rad"])
            episode.step(np.zeros(4))
        observed, true = np.array(observed), np.array(true)
        assert np.degrees(np.abs(true).max()) > 5.0
        rms = np.degrees(np.sqrt(np.mean((observed - true) ** 2)))
        if sensors == "ideal":
            assert rms == 0.0
        else:
            assert 0.0 < rms < 0.6, rms


def test_random_steering_is_drawn_from_the_episode_seed():
    env = gym.make("yawlab/YawControl-v0")

    def steering(seed: int) -> np.ndarray:
        env.reset(seed=seed, options={"maneuver": "random_steer", "amplitude_factor": 2.0})
        return np.array([env.step(np.zeros(4, np.float32))[0][5] for _ in range(300)])

    a, b, c = steering(4), steering(4), steering(5)
    # The steering-wheel angle as measured (the sensors' noise is seeded too).
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 0.05
    assert np.abs(a).max() > 0.05
