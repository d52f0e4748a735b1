"""yawlab.evaluation, the examples' judge: the sine-with-dwell series reproduces the
passive car's known verdicts (passes on the dry road at 1.5 and 6.5 A, spins on mu 0.5 at
6.5 A) and the PID ESC's (passes there), and the held-out return is the mean of the
episodes' returns."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

import yawlab  # noqa: F401  (registers the environments)
from yawlab.evaluation import held_out_return, series_passed, series_table, sine_with_dwell_series


def test_the_series_gives_the_passive_cars_and_the_pids_verdicts():
    dry = sine_with_dwell_series("none", mu=1.0, amplitudes=(1.5, 6.5))
    assert [r.amplitude_factor for r in dry] == [1.5, 6.5]
    assert series_passed(dry)
    assert all(abs(r.ratio_1_00_percent) < 35 and abs(r.ratio_1_75_percent) < 20 for r in dry)
    assert dry[1].displacement_m > 1.83
    wet = sine_with_dwell_series("none", mu=0.5, amplitudes=(6.5,))
    assert not series_passed(wet) and wet[0].ratio_1_00_percent > 35
    pid = sine_with_dwell_series("pid", mu=0.5, amplitudes=(6.5,))
    assert series_passed(pid)
    # A policy that does nothing is the passive car.
    zero = sine_with_dwell_series(lambda obs: np.zeros(4, np.float32), mu=0.5, amplitudes=(6.5,))
    assert zero == wet
    table = series_table({"none": wet, "pid": pid}).splitlines()
    assert len(table) == 2 and "FAIL" in table[1] and "pass" in table[1]


def test_held_out_return_is_the_mean_of_the_episodes():
    env = gym.make("yawlab/YawControl-v0", maneuvers=("sine_with_dwell",))
    returns = []
    for seed in (7, 8):
        env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            _, r, terminated, truncated, _ = env.step(np.zeros(4, np.float32))
            total += r
            done = terminated or truncated
        returns.append(total)
    value = held_out_return(
        lambda obs: np.zeros(4, np.float32),
        episodes=2,
        first_seed=7,
        maneuvers=("sine_with_dwell",),
    )
    assert math.isclose(value, np.mean(returns), rel_tol=1e-12)
