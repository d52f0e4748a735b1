"""Stable-Baselines3: its env checker passes on every yawlab env, and its VecEnv adapter
(yawlab.sb3) hands SB3 the native vector env with terminal observations as SB3 expects;
PPO trains through it."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import yawlab  # noqa: F401  (registers the environments)

sb3 = pytest.importorskip("stable_baselines3")
from stable_baselines3.common.env_checker import check_env  # noqa: E402
from stable_baselines3.common.vec_env import VecMonitor  # noqa: E402

from yawlab.sb3 import Sb3VecEnv, make_vec_env  # noqa: E402

ENV_IDS = [spec_id for spec_id in gym.registry if spec_id.startswith("yawlab/")]
HARD = {"speed_kmh": (90.0, 120.0), "mu": (0.3, 0.5), "maneuvers": ("lane_change",)}


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_env_checker_passes(env_id):
    # pytest turns warnings into errors (pyproject), so a warning of the checker fails.
    check_env(gym.make(env_id).unwrapped, warn=True)


def test_importing_yawlab_does_not_import_sb3():
    code = "import sys, yawlab; print('stable_baselines3' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_same_step_autoreset_matches_next_step():
    """Up to the first sub-env's end both modes step alike; there SAME_STEP returns the
    final observation in the info and the new episode's first observation, which NEXT_STEP
    returns one step later."""
    kwargs = dict(num_envs=4, **HARD)
    nxt = gym.make_vec("yawlab/YawControl-v0", **kwargs)
    same = gym.make_vec("yawlab/YawControl-v0", autoreset_mode=AutoresetMode.SAME_STEP, **kwargs)
    assert same.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    a, _ = nxt.reset(seed=3)
    b, _ = same.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    actions = np.zeros((4, 4), np.float32)
    for _ in range(2000):
        a, ra, ta, ua, ia = nxt.step(actions)
        b, rb, tb, ub, ib = same.step(actions)
        np.testing.assert_array_equal(ra, rb)
        np.testing.assert_array_equal(ta, tb)
        np.testing.assert_array_equal(ua, ub)
        ended = ta | ua
        if ended.any():
            break
        np.testing.assert_array_equal(a, b)
    else:
        pytest.fail("no sub-env ended")
    assert list(ib["_final_obs"]) == list(ended)
    for i in np.flatnonzero(ended):
        np.testing.assert_array_equal(ib["final_obs"][i], a[i])
        assert ib["final_info"]["ending"][i] == ia["ending"][i]
    if ended.sum() == 1:
        (i,) = np.flatnonzero(ended)
        a, *_ = nxt.step(actions)
        np.testing.assert_array_equal(b[i], a[i])


def test_adapter_gives_terminal_observations():
    venv = make_vec_env(num_envs=4, **HARD)
    assert isinstance(venv, Sb3VecEnv) and venv.num_envs == 4
    venv.seed(7)
    obs = venv.reset()
    assert obs.shape == (4, 11) and obs.dtype == np.float32
    ended = 0
    for _ in range(1500):
        obs, rewards, dones, infos = venv.step(np.zeros((4, 4), np.float32))
        assert rewards.dtype == np.float32 and dones.dtype == bool and len(infos) == 4
        for i in np.flatnonzero(dones):
            info = infos[i]
            assert venv.observation_space.contains(info["terminal_observation"])
            assert info["ending"] in ("spun", "left_course", "completed", "finished")
            assert info["TimeLimit.truncated"] == (info["ending"] in ("completed", "finished"))
            # The returned observation is the next episode's first: a car driving straight.
            assert abs(obs[i, 1]) < 0.05
            ended += 1
    assert ended >= 2
    assert venv.get_attr("num_envs") == [4] * 4
    venv.close()


def test_adapter_seeding_is_reproducible():
    def first_steps() -> np.ndarray:
        venv = make_vec_env(num_envs=3)
        venv.seed(11)
        out = [venv.reset()]
        for _ in range(20):
            out.append(venv.step(np.full((3, 4), -0.2, np.float32))[0])
        return np.array(out)

    np.testing.assert_array_equal(first_steps(), first_steps())


def test_adapter_refuses_next_step_envs():
    with pytest.raises(ValueError, match="SAME_STEP"):
        Sb3VecEnv(gym.make_vec("yawlab/YawControl-v0", num_envs=2))


def test_ppo_trains_through_the_adapter():
    from stable_baselines3 import PPO

    venv = VecMonitor(make_vec_env(num_envs=4, **HARD))
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=128, n_epochs=1, seed=0, device="cpu")
    # 512 steps per env: these lane changes end (the car leaves the course) after 290-412
    # steps with random actions.
    model.learn(total_timesteps=2048)
    assert model.num_timesteps >= 2048
    # VecMonitor saw whole episodes end through the terminal observations.
    assert len(model.ep_info_buffer) > 0
    action, _ = model.predict(venv.reset(), deterministic=True)
    assert action.shape == (4, 4)
