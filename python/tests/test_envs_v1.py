"""yawlab/YawControl-v1: Gymnasium's checker, mirrored episodes (drawn half of the time,
fixed by the option), split roads (``split_share`` of the episodes, or fixed by the
option), and the reward against its formula computed by hand; v0 unchanged."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import yawlab  # noqa: F401  (registers the environments)
from yawlab.envs import COST_LIMIT, DEFAULT_MANEUVERS, GRAVITY_MPS2, SPLIT_LOW_MU

SWD = {"maneuver": "sine_with_dwell", "speed_kmh": 80.0, "mu": 0.5, "amplitude_factor": 5.0}


def test_gymnasium_env_checker_passes():
    check_env(gym.make("yawlab/YawControl-v1").unwrapped)
    check_env(gym.make("yawlab/YawControl-v1", base_controller="pid").unwrapped)


def test_half_the_episodes_are_mirrored():
    env = gym.make("yawlab/YawControl-v1")
    mirrored = [env.reset(seed=s)[1]["mirrored"] for s in range(200)]
    # Binomial(200, 1/2): 100 +- 7; outside 70..130 has probability < 1e-5.
    assert 70 <= sum(mirrored) <= 130
    # Drawn after everything v0 draws: from v0's maneuvers, the same seed gives v0's
    # episode, or its mirror, or it on a split road.
    v0 = gym.make("yawlab/YawControl-v0")
    v1 = gym.make("yawlab/YawControl-v1", maneuvers=DEFAULT_MANEUVERS)
    for s in range(20):
        info0 = v0.reset(seed=s)[1]
        info1 = v1.reset(seed=s)[1]
        assert "mirrored" not in info0 and "split_mu" not in info0
        assert {k: v for k, v in info1.items() if k not in ("mirrored", "split_mu")} == info0


def test_split_share_of_the_episodes_run_on_a_split_road():
    env = gym.make("yawlab/YawControl-v1", split_share=0.25)
    infos = [env.reset(seed=s)[1] for s in range(200)]
    split = [i for i in infos if i["split_mu"] is not None]
    # Binomial(200, 1/4): 50 +- 6; outside 25..75 has probability < 1e-4.
    assert 25 <= len(split) <= 75
    for i in split:
        high, low = i["split_mu"]
        assert high == i["mu"] and SPLIT_LOW_MU[0] <= low <= SPLIT_LOW_MU[1]
    assert "split_mu" not in gym.make("yawlab/YawControl-v1").reset(seed=0)[1]
    with pytest.raises(ValueError, match="split_share must be within"):
        gym.make("yawlab/YawControl-v1", split_share=1.5)
    with pytest.raises(ValueError, match="split_share must be within"):
        gym.make_vec("yawlab/YawControl-v1", num_envs=2, split_share=-0.1)
    # The option fixes it, None for a uniform road; the vector env draws them too.
    vec = gym.make_vec("yawlab/YawControl-v1", num_envs=8, split_share=1.0)
    vec.reset(seed=0)
    assert (vec.unwrapped._mu <= SPLIT_LOW_MU[1]).all()
    _, info = env.reset(seed=1, options={**SWD, "split_mu": (0.9, 0.2)})
    assert info["split_mu"] == (0.9, 0.2)
    _, info = env.reset(seed=1, options={**SWD, "split_mu": None})
    assert info["split_mu"] is None


def steering_in_the_first_lobe(env: gym.Env, options: dict) -> float:
    """The steering-wheel angle (rad) 0.4 s after the sine with dwell's steering begins."""
    obs, _ = env.reset(seed=1, options=options)
    for _ in range(150):  # BOS is at about 1.0 s
        obs, *_ = env.step(np.zeros(4, np.float32))
    return float(obs[5])


def test_the_mirrored_option_steers_the_other_way():
    env = gym.make("yawlab/YawControl-v1")
    assert steering_in_the_first_lobe(env, {**SWD, "mirrored": False}) > 0.5
    assert steering_in_the_first_lobe(env, {**SWD, "mirrored": True}) < -0.5
    v0 = gym.make("yawlab/YawControl-v0")
    assert steering_in_the_first_lobe(v0, {**SWD, "mirrored": True}) < -0.5


@pytest.mark.parametrize(
    "base,split", [(None, None), ("pid", None), ("pid", (1.0, 0.3))]
)
def test_the_reward_is_its_formula(base, split):
    env = gym.make("yawlab/YawControl-v1", base_controller=base)
    rng = np.random.default_rng(3)
    obs, info = env.reset(seed=5, options={**SWD, "mirrored": True, "split_mu": split})
    # On a split road, the lower side's friction.
    mu = min(split) if split else info["mu"]
    beta_max = np.arctan(0.02 * mu * GRAVITY_MPS2)
    bonus_seen = cost_seen = 0.0
    for _ in range(600):
        a = rng.uniform(-0.3, 0.3, 4).astype(np.float32)
        obs, reward, terminated, truncated, _ = env.step(a)
        truth = env.unwrapped._episode.truth()
        a64 = a.astype(np.float64)
        cost = (
            max(0.0, abs(truth["sideslip_rad"]) - beta_max) ** 2 / 0.01**2
            + 0.1 * float(a64 @ a64)
            + 0.5 * float(np.abs(a64).sum())
        )
        o = obs.astype(np.float64)
        response = min(1.0, max(0.0, o[4] * np.sign(o[5]) / (mu * GRAVITY_MPS2)))
        response *= min(1.0, abs(o[5]) / 0.1)
        expected = -0.01 * (min(cost, COST_LIMIT) - response)
        if terminated:
            episode = env.unwrapped._episode
            expected -= COST_LIMIT * max(0.0, episode.duration_s - episode.time_s)
        assert reward == pytest.approx(expected, rel=1e-12, abs=1e-15)
        bonus_seen = max(bonus_seen, response)
        cost_seen = max(cost_seen, cost)
        if terminated or truncated:
            break
    # The run exercised both terms: a lateral response near the road's limit, and effort.
    assert bonus_seen > 0.5 and cost_seen > 0.1


def test_the_vector_env_draws_and_rewards_as_the_single_env():
    env = gym.make_vec("yawlab/YawControl-v1", num_envs=16, threads=2)
    obs, _ = env.reset(seed=0, options={**SWD, "split_mu": None})
    rng = np.random.default_rng(4)
    mu = SWD["mu"]
    beta_max = np.arctan(0.02 * mu * GRAVITY_MPS2)
    for step in range(150):
        a = rng.uniform(-0.2, 0.2, (16, 4)).astype(np.float32)
        obs, rewards, terminated, truncated, _ = env.step(a)
        assert not (terminated | truncated).any()
        sideslip = env.unwrapped._batch.packed()[:, 12]
        a64 = a.astype(np.float64)
        cost = (
            np.maximum(0.0, np.abs(sideslip) - beta_max) ** 2 / 0.01**2
            + 0.1 * (a64 * a64).sum(axis=1)
            + 0.5 * np.abs(a64).sum(axis=1)
        )
        o = obs.astype(np.float64)
        response = np.clip(o[:, 4] * np.sign(o[:, 5]) / (mu * GRAVITY_MPS2), 0.0, 1.0)
        response *= np.minimum(1.0, np.abs(o[:, 5]) / 0.1)
        np.testing.assert_allclose(
            rewards, -0.01 * (np.minimum(cost, COST_LIMIT) - response), rtol=1e-12, atol=1e-15
        )
    # 1.5 s in, 0.5 s after the steering began: the sub-envs drawn mirrored steer right.
    right = obs[:, 5] < -0.5
    left = obs[:, 5] > 0.5
    assert (right | left).all() and 2 <= right.sum() <= 14
    # Fixed by the option, every sub-env steers the same way; on a split road the reward's
    # friction is the lower side's.
    obs, _ = env.reset(seed=0, options={**SWD, "mirrored": True, "split_mu": (1.0, 0.3)})
    beta_max = np.arctan(0.02 * 0.3 * GRAVITY_MPS2)
    for _ in range(150):
        obs, rewards, terminated, truncated, _ = env.step(np.zeros((16, 4), np.float32))
        assert not (terminated | truncated).any()
        sideslip = env.unwrapped._batch.packed()[:, 12]
        cost = np.maximum(0.0, np.abs(sideslip) - beta_max) ** 2 / 0.01**2
        o = obs.astype(np.float64)
        response = np.clip(o[:, 4] * np.sign(o[:, 5]) / (0.3 * GRAVITY_MPS2), 0.0, 1.0)
        response *= np.minimum(1.0, np.abs(o[:, 5]) / 0.1)
        np.testing.assert_allclose(
            rewards, -0.01 * (np.minimum(cost, COST_LIMIT) - response), rtol=1e-12, atol=1e-15
        )
    assert (obs[:, 5] < -0.5).all()
