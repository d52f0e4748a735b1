"""RLlib's PPO (new API stack) on yawlab/YawControl-v0 through the native vector env, as
python/examples/train_rllib.py configures it: the env runner's environment is yawlab's
vector env (not Gymnasium's loop over single envs), a few training iterations sample and
learn without error, and the trained module drives a whole maneuver. Runs where RLlib is
installed (it pins gymnasium 1.2.2: CI's second environment)."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("ray.rllib")
ray = pytest.importorskip("ray")

import yawlab  # noqa: E402
from yawlab.envs import YawControlVectorEnv  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "train_rllib.py"


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("train_rllib", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def algo(example):
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    algo = example.config(envs=4, seed=0).build_algo()
    yield algo
    algo.stop()
    ray.shutdown()


def test_rllib_trains_on_the_native_vector_env(example, algo):
    env = algo.env_runner.env.unwrapped
    assert isinstance(env, YawControlVectorEnv) and env.num_envs == 4
    before = [p.detach().clone() for p in algo.get_module().parameters()]
    for _ in range(2):
        result = algo.train()
    runners = result["env_runners"]
    # Two iterations of 4 envs x 256 steps.
    assert runners["num_env_steps_sampled_lifetime"] >= 2 * 4 * 256
    after = list(algo.get_module().parameters())
    assert any(not np.allclose(a.detach().numpy(), b.numpy()) for a, b in zip(after, before))
    # The deterministic policy on raw observations: four finite shares in [-1, 1], and a
    # whole sine with dwell with it ends with a named ending and finite metrics.
    policy = example.deterministic_policy(algo)
    action = policy(np.zeros(11, np.float32))
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
    out = yawlab.run_maneuver("sine_with_dwell", policy, amplitude_factor=1.5)
    assert out["ending"] in ("completed", "spun", "left_course")
    assert all(math.isfinite(m["value"]) for m in out["metrics"])
