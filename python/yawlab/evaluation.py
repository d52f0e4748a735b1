"""Judging a learned controller as the examples and the README do: its mean return on
held-out episodes beside the passive car's, and the FMVSS 126 sine-with-dwell amplitude
series through :func:`yawlab.run_maneuver`, side by side with the passive car and the
registry's controllers.

A *policy* is a callable from the observation of :class:`yawlab.envs.YawControlEnv`
(float32, 11) to its action (4 values in [-1, 1]); a registry controller is named by a
string (``"none"``, ``"pid"``, ...)::

    from yawlab.evaluation import held_out_return, sine_with_dwell_series, series_table

    columns = {c: sine_with_dwell_series(c, mu=0.5) for c in ("none", "pid")}
    print(series_table(columns))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Sequence, Union

import gymnasium as gym
import numpy as np

from .run import run_maneuver

Policy = Callable[[np.ndarray], Any]

#: The amplitudes (times A, FMVSS 126's A) of the series: the standard's 1.5 A and 3.0 A
#: steps, then 5.0 A to 6.5 A in 0.5 A steps (S7.6: up to the larger of 6.5 A and 270 deg).
AMPLITUDES = (1.5, 3.0, 4.5, 5.0, 5.5, 6.0, 6.5)

#: The held-out episodes' seeds (training seeds start at 0 in the examples).
HELD_OUT_FIRST_SEED = 10_000


def held_out_return(
    policy: Policy,
    env_id: str = "yawlab/YawControl-v0",
    episodes: int = 24,
    first_seed: int = HELD_OUT_FIRST_SEED,
    **env_kwargs: Any,
) -> float:
    """Mean return of ``policy`` over ``episodes`` episodes of ``env_id`` (made with
    ``env_kwargs``) reset with seeds ``first_seed``, ``first_seed + 1``, ... A residual
    policy (one with a ``base_controller`` attribute) runs over its base controller unless
    ``env_kwargs`` names one."""
    base = getattr(policy, "base_controller", None)
    if base is not None:
        env_kwargs = {"base_controller": base, **env_kwargs}
    env = gym.make(env_id, **env_kwargs)
    total = 0.0
    for seed in range(first_seed, first_seed + episodes):
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total += float(reward)
            done = terminated or truncated
    env.close()
    return total / episodes


@dataclass(frozen=True)
class SeriesRow:
    """One amplitude of the sine with dwell series, the worse of the left and right runs."""

    #: The steering amplitude, times A.
    amplitude_factor: float
    #: The larger yaw-rate ratio 1.00 s after the completion of steer (%; limit 35).
    ratio_1_00_percent: float
    #: The larger yaw-rate ratio 1.75 s after the completion of steer (%; limit 20).
    ratio_1_75_percent: float
    #: The smaller lateral displacement 1.07 s after the beginning of steer (m; at least
    #: 1.83 m from 5 A on for a car of the seed car's class).
    displacement_m: float
    #: Both runs completed (no spin) and passed every criterion.
    passed: bool


def sine_with_dwell_series(
    controller: Union[str, Policy],
    *,
    mu: float = 1.0,
    vehicle: str = "seed_car",
    amplitudes: Sequence[float] = AMPLITUDES,
    seed: int = 1,
) -> List[SeriesRow]:
    """The FMVSS 126 sine with dwell at each of ``amplitudes`` (times A), steering left and
    right, at 80 km/h on a road of friction ``mu`` with ``vehicle`` and ``controller`` (a
    registry name or a policy), the sensors seeded with ``seed``: per amplitude the worse
    side's ratios and displacement, and whether both sides passed. A criterion's instant a
    run never reached (it spun first) counts as NaN."""
    rows = []
    for factor in amplitudes:
        sides = []
        for mirrored in (False, True):
            out = run_maneuver(
                "sine_with_dwell",
                controller,
                vehicle,
                amplitude_factor=float(factor),
                mirrored=mirrored,
                mu=float(mu),
                seed=seed,
            )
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

        def worst(values: List[float], pick: Callable[..., float]) -> float:
            finite = [v for v in values if not math.isnan(v)]
            return pick(finite) if finite else math.nan

        rows.append(
            SeriesRow(
                float(factor),
                worst([s[0] for s in sides], max),
                worst([s[1] for s in sides], max),
                worst([s[2] for s in sides], min),
                all(s[3] for s in sides),
            )
        )
    return rows


def series_passed(rows: Sequence[SeriesRow]) -> bool:
    """Every amplitude of the series passed on both sides."""
    return all(r.passed for r in rows)


def series_table(columns: Dict[str, Sequence[SeriesRow]]) -> str:
    """The series of several controllers (label -> rows over the same amplitudes) as a
    text table: per amplitude and controller the ratios at COS + 1.00 s / 1.75 s in %, the
    displacement and the verdict."""
    labels = list(columns)
    lines = ["amplitude" + "".join(f"{label:>29s}" for label in labels)]
    for k, row in enumerate(next(iter(columns.values()))):
        cells = []
        for label in labels:
            r = columns[label][k]
            verdict = "pass" if r.passed else "FAIL"
            cells.append(
                f"{r.ratio_1_00_percent:6.2f} {r.ratio_1_75_percent:5.2f} "
                f"{r.displacement_m:5.2f} m {verdict}"
            )
        lines.append(f"{row.amplitude_factor:5.1f} A " + "".join(f"{c:>29s}" for c in cells))
    return "\n".join(lines)


def report(
    policy: Policy,
    label: str,
    env_kwargs: Dict[str, Any],
    env_id: str = "yawlab/YawControl-v0",
) -> str:
    """What the training examples print for a trained ``policy``: its held-out mean return
    beside the passive car's and the PID ESC's (episodes of ``env_id`` made with
    ``env_kwargs``), then the
    sine-with-dwell series on the dry road and on mu 0.5 beside the passive car and the PID
    ESC."""
    learned = held_out_return(policy, env_id, **env_kwargs)
    kwargs = {k: v for k, v in env_kwargs.items() if k != "base_controller"}
    passive = held_out_return(_Zeros(), env_id, **kwargs)
    pid = held_out_return(_Zeros("pid"), env_id, **kwargs)
    lines = [
        f"held-out mean return: {label} {learned:.2f}, passive {passive:.2f}, pid {pid:.2f}"
    ]
    for mu in (1.0, 0.5):
        lines.append(
            f"\nFMVSS 126 sine with dwell, seed car, 80 km/h, mu {mu} (worse side of left and"
            " right; yaw-rate ratios in %, limits 35 and 20; displacement >= 1.83 m from 5 A on):"
        )
        columns = {c: sine_with_dwell_series(c, mu=mu) for c in ("none", "pid")}
        columns[label] = sine_with_dwell_series(policy, mu=mu)
        lines.append(series_table(columns))
    return "\n".join(lines)


class _Zeros:
    """The policy of no action: the passive car, or ``base_controller`` alone."""

    def __init__(self, base_controller: Union[str, None] = None) -> None:
        self.base_controller = base_controller

    def __call__(self, obs: Any) -> np.ndarray:
        return np.zeros(4, np.float32)
