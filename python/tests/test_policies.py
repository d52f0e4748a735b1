"""yawlab.policies: a PPO policy exported to numpy acts as Stable-Baselines3's
deterministic predict does, survives its file, and bad files are refused by name."""

from __future__ import annotations

import numpy as np
import pytest

import yawlab
from yawlab.envs import _OBS_HIGH, _OBS_LOW
from yawlab.policies import MlpPolicy

sb3 = pytest.importorskip("stable_baselines3")
from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

from yawlab.sb3 import make_vec_env  # noqa: E402


@pytest.fixture(scope="module")
def trained():
    venv = VecNormalize(make_vec_env(num_envs=4, threads=1), gamma=0.99)
    venv.seed(0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=512)
    return model, venv


def observations(n: int, seed: int = 0) -> np.ndarray:
    """Observations across (and a little past) the env's bounds."""
    rng = np.random.default_rng(seed)
    span = (_OBS_HIGH - _OBS_LOW).astype(np.float64)
    return (_OBS_LOW + rng.uniform(-0.1, 1.1, (n, len(_OBS_LOW))) * span).astype(np.float32)


def test_exported_policy_acts_as_sb3_predict(trained):
    model, venv = trained
    policy = MlpPolicy.from_sb3(model, venv, trained_by="test")
    # The statistics moved off their start, so the test checks the normalisation too.
    assert not np.allclose(venv.obs_rms.mean, 0.0)
    obs = observations(256)
    expected, _ = model.predict(
        venv.normalize_obs(np.clip(obs, _OBS_LOW, _OBS_HIGH)), deterministic=True
    )
    got = policy(obs)
    assert got.shape == (256, 4) and got.dtype == np.float32
    np.testing.assert_allclose(got, expected, atol=1e-5)
    one = policy(obs[3])
    assert one.shape == (4,)
    np.testing.assert_allclose(one, expected[3], atol=1e-5)


def test_saved_policy_loads_the_same(trained, tmp_path):
    model, venv = trained
    policy = MlpPolicy.from_sb3(model, venv, steps=512)
    path = tmp_path / "p.npz"
    policy.save(path)
    again = MlpPolicy.load(path)
    assert again.meta == {"steps": 512}
    obs = observations(64, seed=1)
    np.testing.assert_array_equal(again(obs), policy(obs))
    # A loaded policy drives a whole maneuver as a Python controller.
    out = yawlab.run_maneuver("sine_with_dwell", again, amplitude_factor=3.0, seed=1)
    assert out["ending"] in ("completed", "spun")
    assert all(np.isfinite(m["value"]) for m in out["metrics"] if m["value"] is not None)


def test_bad_policy_files_are_refused_by_name(tmp_path):
    broken = tmp_path / "broken.npz"
    np.savez(broken, w0=np.zeros((4, 11)))
    with pytest.raises(ValueError, match="broken.npz: not a yawlab policy file"):
        MlpPolicy.load(broken)
    text = tmp_path / "text.npz"
    text.write_text("not numpy")
    with pytest.raises(ValueError, match="text.npz"):
        MlpPolicy.load(text)
    with pytest.raises(ValueError, match="do not take 11 inputs"):
        MlpPolicy([(np.zeros((4, 5)), np.zeros(4))], np.zeros(11), np.ones(11))
    with pytest.raises(ValueError, match="not the action's 4"):
        MlpPolicy([(np.zeros((3, 11)), np.zeros(3))], np.zeros(11), np.ones(11))
    nan = np.zeros((4, 11))
    nan[0, 0] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        MlpPolicy([(nan, np.zeros(4))], np.zeros(11), np.ones(11))
