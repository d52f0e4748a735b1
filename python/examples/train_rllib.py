"""Train RLlib PPO (Ray's new API stack) on yawlab/YawControl-v0 through the native vector
env, then judge the policy as train_ppo.py does: its mean return on held-out episodes beside
the passive car's, and the FMVSS 126 sine-with-dwell amplitude series beside the passive
car and yawlab's PID ESC, on the dry road and on mu 0.5.

Run (RLlib pins gymnasium 1.2.2, so in an environment of its own):

    python -m venv rllib && rllib/bin/pip install "./python[rllib]"
    rllib/bin/python python/examples/train_rllib.py --iterations 100

RLlib's env runner builds its environments with ``gymnasium.make_vec``; with
``gym_env_vectorize_mode="vector_entry_point"`` that is yawlab's native vector env
(:class:`yawlab.envs.YawControlVectorEnv`: all sub-envs stepped in one call into Rust), not
Gymnasium's Python loop over single envs. The observations reach the policy divided by
fixed scales (:class:`ScaleObservations`, an env-to-module connector), so the evaluation
applies the same scaling without RLlib's pipeline. Checkpoint under --out.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.connectors.env_to_module.observation_preprocessor import (
    SingleAgentObservationPreprocessor,
)
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

from yawlab.envs import _OBS_HIGH, _OBS_LOW
from yawlab.evaluation import report

#: "module:id": the env runner imports yawlab (which registers the id) before making it.
ENV_ID = "yawlab:yawlab/YawControl-v0"
ENV_KWARGS = dict(speed_kmh=(60.0, 100.0), mu=(0.5, 1.0))

#: Typical magnitudes of the observation's channels (speed m/s, yaw rate and its reference
#: rad/s, a_x and a_y m/s^2, steering-wheel angle rad, four wheel speeds rad/s, sideslip
#: rad): the policy sees the observation divided by them.
OBS_SCALE = np.array([30, 0.5, 0.5, 5, 10, 3, 80, 80, 80, 80, 0.1], np.float32)


class ScaleObservations(SingleAgentObservationPreprocessor):
    """The observation divided by :data:`OBS_SCALE` (float32)."""

    def recompute_output_observation_space(
        self, input_observation_space: gym.Space, input_action_space: gym.Space
    ) -> gym.Space:
        return gym.spaces.Box(_OBS_LOW / OBS_SCALE, _OBS_HIGH / OBS_SCALE, dtype=np.float32)

    def preprocess(self, observation: Any, episode: Any) -> Any:
        return (np.asarray(observation, np.float32) / OBS_SCALE).astype(np.float32)


def config(envs: int, seed: int) -> PPOConfig:
    """PPO on the native vector env in this process (no remote env runners: on two cores
    the sub-envs' Rust threads use the second)."""
    return (
        PPOConfig()
        .environment(ENV_ID, env_config=ENV_KWARGS)
        .env_runners(
            num_env_runners=0,
            num_envs_per_env_runner=envs,
            gym_env_vectorize_mode="vector_entry_point",
            env_to_module_connector=lambda env, spaces, device: ScaleObservations(),
            rollout_fragment_length=256,
        )
        .training(
            lr=3e-4,
            gamma=0.99,
            lambda_=0.95,
            train_batch_size_per_learner=256 * envs,
            minibatch_size=1024,
            num_epochs=5,
            vf_clip_param=100.0,
            entropy_coeff=0.0,
        )
        .rl_module(model_config=DefaultModelConfig(fcnet_hiddens=[64, 64], fcnet_activation="tanh"))
        .debugging(seed=seed)
    )


def deterministic_policy(algo: Any):
    """The trained module's mean action for one raw observation, clipped to [-1, 1]."""
    module = algo.get_module()
    dist_cls = module.get_inference_action_dist_cls()

    def policy(obs: np.ndarray) -> np.ndarray:
        obs = np.clip(np.asarray(obs, np.float32), _OBS_LOW, _OBS_HIGH) / OBS_SCALE
        with torch.no_grad():
            out = module.forward_inference({Columns.OBS: torch.from_numpy(obs[None])})
        dist = dist_cls.from_logits(out[Columns.ACTION_DIST_INPUTS]).to_deterministic()
        return np.clip(dist.sample()[0].numpy(), -1.0, 1.0).astype(np.float32)

    return policy


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("rllib_yawcontrol"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    algo = config(args.envs, args.seed).build_algo()
    start = time.perf_counter()
    steps = 0
    for i in range(args.iterations):
        result = algo.train()
        steps = result["env_runners"]["num_env_steps_sampled_lifetime"]
        mean = result["env_runners"].get("episode_return_mean", float("nan"))
        if (i + 1) % 10 == 0:
            print(f"iteration {i + 1}: {steps} steps, episode return mean {mean:.2f}")
    seconds = time.perf_counter() - start
    print(f"trained {steps} steps in {seconds:.0f} s ({steps / seconds:.0f} steps/s, "
          f"{args.envs} envs)")
    args.out.mkdir(parents=True, exist_ok=True)
    algo.save_to_path(str(args.out.resolve()))

    policy = deterministic_policy(algo)
    print(report(policy, "rllib", ENV_KWARGS))
    algo.stop()
    ray.shutdown()


if __name__ == "__main__":
    main()
