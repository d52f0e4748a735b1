"""gymnasium.make_vec("yawlab/YawControl-v0"): the native vector env gives the same
results whatever its thread count, autoresets on the next step as Gymnasium documents, and
refuses bad actions."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import yawlab  # noqa: F401  (registers the environments)

# Fast and slippery: some sub-envs spin or leave the course early, so autoresets happen.
HARD = {"speed_kmh": (90.0, 120.0), "mu": (0.3, 0.5), "maneuvers": ("lane_change",)}


def run(threads: int, steps: int = 400) -> tuple:
    env = gym.make_vec("yawlab/YawControl-v0", num_envs=6, threads=threads, **HARD)
    rng = np.random.default_rng(5)
    obs, _ = env.reset(seed=42)
    out = [obs]
    rewards, flags = [], []
    for _ in range(steps):
        obs, r, terminated, truncated, _ = env.step(rng.uniform(-0.3, 0.3, (6, 4)).astype(np.float32))
        out.append(obs)
        rewards.append(r)
        flags.append(terminated | truncated)
    return np.array(out), np.array(rewards), np.array(flags)


def test_results_do_not_depend_on_the_thread_count():
    one, two = run(1), run(2)
    for a, b in zip(one, two):
        np.testing.assert_array_equal(a, b)
    assert one[2].any(), "some sub-env should have ended within the run"


def test_next_step_autoreset():
    env = gym.make_vec("yawlab/YawControl-v0", num_envs=6, **HARD)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert env.observation_space.shape == (6, 11) and env.action_space.shape == (6, 4)
    obs, _ = env.reset(seed=1)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    ended_before = np.zeros(6, dtype=bool)
    seen_reset = False
    for _ in range(500):
        obs, r, terminated, truncated, info = env.step(np.zeros((6, 4), np.float32))
        assert env.observation_space.contains(obs)
        # A sub-env that ended on the last step was reset by this one: reward 0, no flags,
        # and a car back at its entry speed with no yaw rate.
        for i in np.flatnonzero(ended_before):
            assert r[i] == 0.0 and not terminated[i] and not truncated[i]
            assert abs(obs[i, 1]) < 0.05
            seen_reset = True
        for i in np.flatnonzero(terminated | truncated):
            assert info["_ending"][i] and info["ending"][i] in (
                "spun", "left_course", "completed", "finished"
            )
        ended_before = terminated | truncated
    assert seen_reset


def test_the_vector_env_refuses_bad_actions():
    env = gym.make_vec("yawlab/YawControl-v0", num_envs=3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((2, 4), np.float32))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full((3, 4), np.inf, np.float32))
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"nope": 1})
