"""Trained policies as plain numpy functions.

A :class:`MlpPolicy` is a multilayer perceptron from the observation of
:class:`yawlab.envs.YawControlEnv` to its action, with the observation normalisation it was
trained with, evaluated in numpy: it needs neither torch nor the library that trained it,
and it is a policy wherever yawlab takes one (:func:`yawlab.run_maneuver`,
:func:`yawlab.bench`, :mod:`yawlab.evaluation`)::

    import yawlab
    from yawlab.policies import MlpPolicy

    policy = MlpPolicy.load("ppo_yawcontrol/policy.npz")  # train_ppo.py writes it
    out = yawlab.run_maneuver("sine_with_dwell", policy, mu=0.5, amplitude_factor=5.0)

:meth:`MlpPolicy.from_sb3` exports a Stable-Baselines3 PPO model (its deterministic action:
the Gaussian's mean, clipped to the action space) with its ``VecNormalize`` statistics;
:meth:`MlpPolicy.save` and :meth:`MlpPolicy.load` keep it in one ``.npz`` file.
:func:`pretrained` loads a policy shipped with yawlab (:data:`PRETRAINED`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .envs import _OBS_HIGH, _OBS_LOW

_ACTIVATIONS = {"tanh": np.tanh, "relu": lambda x: np.maximum(x, 0.0)}

#: The policies shipped with yawlab (``yawlab/pretrained/<name>.npz``), by name, with how
#: each was trained (``MlpPolicy.meta`` has the details).
PRETRAINED = {
    "yawcontrol_v1_residual_pid": (
        "Stable-Baselines3 PPO on yawlab/YawControl-v1 as a residual of the PID ESC, seed car: "
        "python/examples/train_ppo.py --base-controller pid --log-std-init -2 "
        "--timesteps 2000000 --seed 0 (234 s of training here)"
    ),
}


class MlpPolicy:
    """``action = clip(W_n f(... f(W_1 z + b_1) ...) + b_n, -1, 1)`` with ``f`` the hidden
    layers' activation and ``z = clip((clip(obs, low, high) - mean) / sqrt(var + eps),
    -clip_obs, clip_obs)``, where ``low`` and ``high`` are the environment's observation
    bounds. ``layers`` are (weight (out, in), bias (out,)) pairs; ``meta`` is free-form
    (how it was trained). A policy trained as a residual of a Rust controller
    (``YawControlEnv(base_controller=...)``) names it in ``base_controller``: wherever it
    runs (:func:`yawlab.run_maneuver`, :func:`yawlab.bench`), its action is added to that
    controller's command."""

    def __init__(
        self,
        layers: Sequence[Tuple[np.ndarray, np.ndarray]],
        obs_mean: np.ndarray,
        obs_var: np.ndarray,
        *,
        clip_obs: float = 10.0,
        epsilon: float = 1e-8,
        activation: str = "tanh",
        meta: Optional[Dict[str, Any]] = None,
        base_controller: Optional[str] = None,
    ) -> None:
        if base_controller is not None and not isinstance(base_controller, str):
            raise ValueError(f"base_controller must be a controller's name, not {base_controller!r}")
        self.base_controller = base_controller
        if activation not in _ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(_ACTIVATIONS)}, not {activation!r}")
        if not layers:
            raise ValueError("a policy needs at least one layer")
        self.layers: List[Tuple[np.ndarray, np.ndarray]] = []
        width = len(_OBS_LOW)
        for k, (w, b) in enumerate(layers):
            w = np.asarray(w, np.float64)
            b = np.asarray(b, np.float64)
            if w.ndim != 2 or w.shape[1] != width or b.shape != (w.shape[0],):
                raise ValueError(
                    f"layer {k}: weight {w.shape} and bias {b.shape} do not take {width} inputs"
                )
            if not (np.isfinite(w).all() and np.isfinite(b).all()):
                raise ValueError(f"layer {k} has a value that is not finite")
            self.layers.append((w, b))
            width = w.shape[0]
        if width != 4:
            raise ValueError(f"the last layer gives {width} values, not the action's 4")
        self.obs_mean = np.asarray(obs_mean, np.float64)
        self.obs_var = np.asarray(obs_var, np.float64)
        n = len(_OBS_LOW)
        if self.obs_mean.shape != (n,) or self.obs_var.shape != (n,):
            raise ValueError(f"the observation mean and variance must have shape ({n},)")
        if not (np.isfinite(self.obs_mean).all() and (self.obs_var >= 0).all()):
            raise ValueError("the observation mean must be finite and its variance >= 0")
        self.clip_obs = float(clip_obs)
        self.epsilon = float(epsilon)
        self.activation = activation
        self.meta: Dict[str, Any] = dict(meta or {})
        self._scale = 1.0 / np.sqrt(self.obs_var + self.epsilon)

    def __call__(self, obs: Any) -> np.ndarray:
        """The action (float32, 4, in [-1, 1]) for one observation, or (n, 4) for n."""
        x = np.clip(np.asarray(obs, np.float64), _OBS_LOW, _OBS_HIGH)
        x = np.clip((x - self.obs_mean) * self._scale, -self.clip_obs, self.clip_obs)
        f = _ACTIVATIONS[self.activation]
        for k, (w, b) in enumerate(self.layers):
            x = x @ w.T + b
            if k + 1 < len(self.layers):
                x = f(x)
        return np.clip(x, -1.0, 1.0).astype(np.float32)

    @classmethod
    def from_sb3(
        cls,
        model: Any,
        vec_normalize: Any = None,
        base_controller: Optional[str] = None,
        **meta: Any,
    ) -> "MlpPolicy":
        """The deterministic policy of a Stable-Baselines3 PPO ``model`` with an ``MlpPolicy``
        (linear layers and one activation), with the observation statistics of its
        ``VecNormalize`` wrapper (none: identity), and the base controller it was trained
        over, if any."""
        import torch

        policy = model.policy
        if policy.features_extractor.__class__.__name__ != "FlattenExtractor":
            raise ValueError("only the MlpPolicy's flat features can be exported")
        layers: List[Tuple[np.ndarray, np.ndarray]] = []
        activation = None
        for module in policy.mlp_extractor.policy_net:
            if isinstance(module, torch.nn.Linear):
                layers.append(
                    (module.weight.detach().cpu().numpy(), module.bias.detach().cpu().numpy())
                )
            else:
                name = module.__class__.__name__.lower()
                if name not in _ACTIVATIONS or activation not in (None, name):
                    raise ValueError(f"cannot export the layer {module!r}")
                activation = name
        head = policy.action_net
        layers.append((head.weight.detach().cpu().numpy(), head.bias.detach().cpu().numpy()))
        n = len(_OBS_LOW)
        if vec_normalize is not None and vec_normalize.norm_obs:
            mean, var = vec_normalize.obs_rms.mean, vec_normalize.obs_rms.var
            clip_obs, eps = vec_normalize.clip_obs, vec_normalize.epsilon
        else:
            mean, var, clip_obs, eps = np.zeros(n), np.ones(n), np.inf, 0.0
        return cls(
            layers,
            mean,
            var,
            clip_obs=clip_obs,
            epsilon=eps,
            activation=activation or "tanh",
            meta=meta,
            base_controller=base_controller,
        )

    def save(self, path: Union[str, Path]) -> None:
        """Write the policy to ``path`` (``.npz``)."""
        arrays: Dict[str, np.ndarray] = {
            "obs_mean": self.obs_mean,
            "obs_var": self.obs_var,
            "header": np.array(
                json.dumps(
                    {
                        "layers": len(self.layers),
                        "clip_obs": self.clip_obs,
                        "epsilon": self.epsilon,
                        "activation": self.activation,
                        "meta": self.meta,
                        "base_controller": self.base_controller,
                    }
                )
            ),
        }
        for k, (w, b) in enumerate(self.layers):
            arrays[f"w{k}"] = w
            arrays[f"b{k}"] = b
        np.savez(path, **arrays)

    @classmethod
    def load(cls, path: Union[str, Path]) -> "MlpPolicy":
        """Read a policy :meth:`save` wrote; ValueError naming the file if it is not one."""
        try:
            with np.load(path, allow_pickle=False) as f:
                header = json.loads(str(f["header"]))
                layers = [(f[f"w{k}"], f[f"b{k}"]) for k in range(int(header["layers"]))]
                return cls(
                    layers,
                    f["obs_mean"],
                    f["obs_var"],
                    clip_obs=header["clip_obs"],
                    epsilon=header["epsilon"],
                    activation=header["activation"],
                    meta=header.get("meta"),
                    base_controller=header.get("base_controller"),
                )
        except (KeyError, ValueError, TypeError, OSError) as e:
            raise ValueError(f"{path}: not a yawlab policy file ({e})") from e



def pretrained(name: str = "yawcontrol_v1_residual_pid") -> MlpPolicy:
    """A policy shipped with yawlab, by its name in :data:`PRETRAINED`."""
    if name not in PRETRAINED:
        raise ValueError(f"no pretrained policy {name!r}; there are {sorted(PRETRAINED)}")
    return MlpPolicy.load(Path(__file__).parent / "pretrained" / f"{name}.npz")
