"""Stable-Baselines3's ``VecEnv`` API over yawlab's native vector environment.

Stable-Baselines3 does not take Gymnasium vector environments: it has a ``VecEnv`` API of
its own (step returns ``obs, rewards, dones, infos`` with one info dict per sub-env; a
sub-env that ends is reset in the same step, its last observation in
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` telling a
time-out from a termination). :class:`Sb3VecEnv` gives that API to
:class:`yawlab.envs.YawControlVectorEnv` (run in ``AutoresetMode.SAME_STEP``), which
keeps stepping all sub-envs in one native call. This module imports Stable-Baselines3; the
rest of yawlab does not::

    from stable_baselines3 import PPO
    from yawlab.sb3 import make_vec_env

    venv = make_vec_env("yawlab/YawControl-v0", num_envs=16)
    PPO("MlpPolicy", venv).learn(100_000)
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

__all__ = ["Sb3VecEnv", "make_vec_env"]


class Sb3VecEnv(VecEnv):
    """A Gymnasium ``VectorEnv`` in ``AutoresetMode.SAME_STEP`` (yawlab's
    :class:`~yawlab.envs.YawControlVectorEnv`) as a Stable-Baselines3 ``VecEnv``.

    Seeds and options set with SB3's ``seed()`` / ``set_options()`` reach the vector env's
    next ``reset``: the first sub-env's seed seeds the vector env's generator (its sub-envs
    draw their episodes from it in turn, so one seed fixes them all), and the options apply
    to every sub-env (they must be the same for all). Each info dict carries ``ending`` (how
    the episode ended) next to ``terminal_observation`` and ``TimeLimit.truncated``.
    ``get_attr`` / ``set_attr`` / ``env_method`` reach the vector env itself, whose sub-envs
    live in Rust and share its attributes.
    """

    def __init__(self, env: gym.vector.VectorEnv) -> None:
        mode = env.metadata.get("autoreset_mode")
        if mode != AutoresetMode.SAME_STEP:
            raise ValueError(
                f"the vector env must autoreset in the same step (AutoresetMode.SAME_STEP), "
                f"not {mode}: make it with autoreset_mode=AutoresetMode.SAME_STEP"
            )
        self.env = env
        self._actions: Optional[np.ndarray] = None
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)

    def reset(self) -> VecEnvObs:
        options = self._options[0]
        if any(o != options for o in self._options):
            raise ValueError("yawlab's vector env takes the same reset options for every sub-env")
        obs, info = self.env.reset(seed=self._seeds[0], options=options or None)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise RuntimeError("call step_async() before step_wait()")
        obs, rewards, terminated, truncated, info = self.env.step(self._actions)
        self._actions = None
        dones = terminated | truncated
        infos: List[Dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            infos[i]["ending"] = info["final_info"]["ending"][i]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.env.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> List[Any]:
        value = getattr(self.env, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        if len(list(self._get_indices(indices))) != self.num_envs:
            raise ValueError("the sub-envs share the vector env's attributes: set them for all")
        setattr(self.env, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> List[Any]:
        result = getattr(self.env, method_name)(*method_args, **method_kwargs)
        return [result for _ in self._get_indices(indices)]

    def env_is_wrapped(
        self, wrapper_class: type, indices: VecEnvIndices = None
    ) -> List[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[Optional[np.ndarray]]:
        return [None for _ in range(self.num_envs)]


def make_vec_env(env_id: str = "yawlab/YawControl-v0", num_envs: int = 8, **kwargs: Any) -> Sb3VecEnv:
    """``gymnasium.make_vec(env_id, num_envs, autoreset_mode=SAME_STEP, **kwargs)`` (the
    native vector env; ``kwargs`` are its constructor's) as a Stable-Baselines3 ``VecEnv``."""
    import yawlab  # noqa: F401  (registers the environments)

    env = gym.make_vec(
        env_id, num_envs=num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs
    )
    return Sb3VecEnv(env)
