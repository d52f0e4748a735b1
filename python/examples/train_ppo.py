"""Train Stable-Baselines3 PPO on yawlab/YawControl-v0 through the native vector env, then
judge the policy on the FMVSS 126 sine-with-dwell amplitude series with
`yawlab.run_maneuver`, side by side with the passive car and yawlab's PID ESC.

Run (after `pip install "./python[sb3]"`):

    python python/examples/train_ppo.py --timesteps 300000 --out ppo_yawcontrol

It prints the training time, the evaluation's mean return against the passive car's on
held-out episodes, and per amplitude the sine with dwell's yaw-rate ratios at COS + 1.0 s
and + 1.75 s (limits 35 % and 20 %), the lateral displacement at BOS + 1.07 s (at least
1.83 m for the seed car's class, from 5 A on) and the verdict, the worse of the left and
right runs, for the passive car, yawlab's PID ESC and the policy, on the standard's dry road
and on mu 0.5.
The model and the observation normalisation are saved under --out.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

import yawlab
from yawlab.envs import _OBS_HIGH, _OBS_LOW
from yawlab.sb3 import make_vec_env

AMPLITUDES = (1.5, 3.0, 4.5, 5.0, 5.5, 6.0, 6.5)
ENV_KWARGS = dict(speed_kmh=(60.0, 100.0), mu=(0.5, 1.0))


def held_out_returns(policy, episodes: int = 24) -> float:
    """Mean return of `policy` (observation -> action) on held-out YawControl-v0 episodes."""
    env = gym.make("yawlab/YawControl-v0", **ENV_KWARGS)
    total = 0.0
    for seed in range(10_000, 10_000 + episodes):
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total += reward
            done = terminated or truncated
    return total / episodes


def sine_with_dwell_series(controller, mu: float) -> list:
    """Per amplitude (times A): the worse (larger) side's signed yaw-rate ratios at COS + 1.0 s
    and + 1.75 s, the smaller lateral displacement at BOS + 1.07 s (m), and whether both sides passed,
    with `controller` a Rust controller's name or a Python policy."""
    rows = []
    for factor in AMPLITUDES:
        sides = []
        for mirrored in (False, True):
            out = yawlab.run_maneuver(
                "sine_with_dwell",
                controller,
                amplitude_factor=factor,
                mirrored=mirrored,
                mu=mu,
                seed=1,
            )
            # A criterion's instant a run never reached (it spun first) has no metric.
            m = {x["name"]: x["value"] for x in out["metrics"]}
            passed = out["ending"] == "completed" and all(
                x["passed"] is not False for x in out["metrics"]
            )
            sides.append(
                (
                    m.get("yaw-rate ratio 1.00 s after COS", math.nan),
                    m.get("yaw-rate ratio 1.75 s after COS", math.nan),
                    m.get("lateral displacement 1.07 s after BOS", math.nan),
                    passed,
                )
            )
        rows.append(
            (
                factor,
                max((s[0] for s in sides if not math.isnan(s[0])), default=math.nan),
                max((s[1] for s in sides if not math.isnan(s[1])), default=math.nan),
                min((s[2] for s in sides if not math.isnan(s[2])), default=math.nan),
                all(s[3] for s in sides),
            )
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=300_000)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("ppo_yawcontrol"))
    args = parser.parse_args()
    # One core for torch, the rest for the vector env's Rust threads.
    torch.set_num_threads(1)

    venv = VecNormalize(VecMonitor(make_vec_env(num_envs=args.envs, **ENV_KWARGS)), gamma=0.99)
    venv.seed(args.seed)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=256,
        batch_size=1024,
        n_epochs=5,
        learning_rate=3e-4,
        gamma=0.99,
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    start = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    seconds = time.perf_counter() - start
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "model")
    venv.save(str(args.out / "vecnormalize.pkl"))
    print(f"trained {model.num_timesteps} steps in {seconds:.0f} s "
          f"({model.num_timesteps / seconds:.0f} steps/s, {args.envs} envs)")

    def policy(obs: np.ndarray) -> np.ndarray:
        obs = np.clip(np.asarray(obs, np.float32), _OBS_LOW, _OBS_HIGH)
        action, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
        return action

    learned = held_out_returns(policy)
    passive = held_out_returns(lambda obs: np.zeros(4, np.float32))
    print(f"held-out mean return: PPO {learned:.2f}, passive {passive:.2f}")

    for mu in (1.0, 0.5):
        print(f"\nFMVSS 126 sine with dwell, seed car, 80 km/h, mu {mu} (worse side of left and"
              " right; yaw-rate ratios in %, limits 35 and 20; displacement >= 1.83 m from 5 A on):")
        print("amplitude" + "".join(f"{n:>29s}" for n in ("none", "pid", "ppo")))
        columns = [sine_with_dwell_series(c, mu) for c in ("none", "pid", policy)]
        for k, factor in enumerate(AMPLITUDES):
            cells = [
                f"{r1:6.2f} {r2:5.2f} {y:5.2f} m {'pass' if ok else 'FAIL'}"
                for _, r1, r2, y, ok in (col[k] for col in columns)
            ]
            print(f"{factor:5.1f} A " + "".join(f"{c:>29s}" for c in cells))

if __name__ == "__main__":
    main()
