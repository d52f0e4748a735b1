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
The model and the observation normalisation are saved under --out, with the policy
exported to numpy (`policy.npz`, `yawlab.policies.MlpPolicy.load` reads it; it runs
without torch and is the policy judged here).

With `--base-controller pid` the policy is a residual one: its action is added to the PID
ESC's command at every step (`YawControlEnv(base_controller="pid")`), it starts from the
PID's behaviour (the action head's initial weights are near zero) and explores around it
with a smaller initial spread (`--log-std-init`, default -1.0 then, 0.0 without a base).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from yawlab.evaluation import report
from yawlab.policies import MlpPolicy
from yawlab.sb3 import make_vec_env

ENV_KWARGS = dict(speed_kmh=(60.0, 100.0), mu=(0.5, 1.0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=300_000)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("ppo_yawcontrol"))
    parser.add_argument("--env", default="yawlab/YawControl-v1")
    parser.add_argument("--base-controller", default=None, help="e.g. pid: a residual policy")
    parser.add_argument("--log-std-init", type=float, default=None)
    args = parser.parse_args()
    env_kwargs = dict(ENV_KWARGS, base_controller=args.base_controller)
    log_std_init = args.log_std_init
    if log_std_init is None:
        log_std_init = -1.0 if args.base_controller else 0.0
    # One core for torch, the rest for the vector env's Rust threads.
    torch.set_num_threads(1)

    venv = VecNormalize(VecMonitor(make_vec_env(args.env, num_envs=args.envs, **env_kwargs)), gamma=0.99)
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
        policy_kwargs=dict(log_std_init=log_std_init),
    )
    start = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    seconds = time.perf_counter() - start
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "model")
    venv.save(str(args.out / "vecnormalize.pkl"))
    print(f"trained {model.num_timesteps} steps in {seconds:.0f} s "
          f"({model.num_timesteps / seconds:.0f} steps/s, {args.envs} envs)")

    policy = MlpPolicy.from_sb3(
        model,
        venv,
        base_controller=args.base_controller,
        env=args.env,
        timesteps=model.num_timesteps,
        seed=args.seed,
    )
    policy.save(args.out / "policy.npz")

    print(report(policy, "ppo", env_kwargs, env_id=args.env))


if __name__ == "__main__":
    main()
