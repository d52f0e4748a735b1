"""Steps per second of yawlab/YawControl-v0, measured in one run (a benchmark, not a test).

- the Rust loop alone: `_core.EpisodeBatch.step` on N episodes (one Python call per N
  env-steps, returning the packed state array the vector env reads; 10 plant steps each at
  the default 100 Hz, the trace recorded once per control step, as the environments record
  it);
- the single env through Python and Gymnasium (`gymnasium.make`, one step per call);
- the vector env (`gymnasium.make_vec`) at N = 1, 16, 64, 256;
- the baseline, measured in the same rounds: Gymnasium's pure-Python `CartPole-v1`, one
  step per call (this machine's speed swings by up to 4x between days, so the figures are
  also given as multiples of it).

Run: `python python/examples/bench_env.py` (after `pip install ./python`).
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

import yawlab  # noqa: F401
from yawlab import _core

SECONDS = 2.0


#: Per measure, the cores kept busy: process CPU time (all threads) over wall time.
CORES: dict = {}


def rate(step, per_call: int) -> float:
    """env-steps per second of `step()`, each call doing `per_call` env-steps; the cores it
    kept busy go to CORES[rate.current]."""
    calls, start, cpu = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - start < SECONDS:
        step()
        calls += 1
    wall = time.perf_counter() - start
    CORES[rate.current] = (time.process_time() - cpu) / wall
    return calls * per_call / wall


rate.current = ""


def rust_loop(n: int) -> float:
    batch = _core.EpisodeBatch(n)
    actions = np.zeros((n, 4))
    calls = [0]

    def step():
        # Every 700 control steps (7 s of the 8 s constant-radius run) all restart, so no
        # step is an ended episode's no-op; the restarts are part of the cost.
        if calls[0] % 700 == 0:
            for i in range(n):
                batch.reset(i, "constant_radius", 60.0, 1.0, i)
        batch.step(actions)
        calls[0] += 1

    return rate(step, n)


def single_env() -> float:
    env = gym.make("yawlab/YawControl-v0", maneuvers=("constant_radius",))
    env.reset(seed=0)
    a = np.zeros(4, np.float32)

    def step():
        *_, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()

    return rate(step, 1)


def vector_env(n: int) -> float:
    env = gym.make_vec("yawlab/YawControl-v0", num_envs=n, maneuvers=("constant_radius",))
    env.reset(seed=0)
    a = np.zeros((n, 4), np.float32)
    return rate(lambda: env.step(a), n)


def cartpole() -> float:
    env = gym.make("CartPole-v1")
    env.reset(seed=0)

    def step():
        *_, terminated, truncated, _ = env.step(0)
        if terminated or truncated:
            env.reset()

    return rate(step, 1)


def main() -> None:
    measures = [
        ("CartPole-v1 (baseline)", cartpole),
        ("Rust loop, N = 64", lambda: rust_loop(64)),
        ("Rust loop, N = 256", lambda: rust_loop(256)),
        ("single env through Gymnasium", single_env),
    ] + [(f"vector env, N = {n}", (lambda n=n: vector_env(n))) for n in (1, 16, 64, 256)]
    # Three rounds, interleaved, and the median of each (this machine's runs vary by 10-30 %).
    rounds = []
    for _ in range(3):
        row = []
        for what, m in measures:
            rate.current = what
            row.append(m())
        rounds.append(row)
    medians = [float(np.median([r[i] for r in rounds])) for i in range(len(measures))]
    base = medians[0]
    print(f"{'what':<34} {'env-steps/s':>12}  {'x CartPole':>10}  cores busy (last round)")
    for (what, _), r in zip(measures, medians):
        print(f"{what:<34} {r:>12.0f}  {r / base:>10.2f}  {CORES[what]:>10.2f}")
    print("(medians of 3 interleaved rounds)")
    rust64, vec64 = medians[1], medians[6]
    print(f"Python overhead of the vector env at N = 64: {100 * (rust64 / vec64 - 1):.0f} %")


if __name__ == "__main__":
    main()
