"""Controller benchmarks from Python: the `bench` command's grid and report, with Python
policies among the controllers."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Dict, Optional, Sequence, Union

import numpy as np

from . import _core

Policy = Callable[[np.ndarray], Any]


def bench(
    controllers: Dict[str, Union[str, Policy]],
    *,
    maneuvers: Optional[Sequence[str]] = None,
    vehicles: Optional[Sequence[str]] = None,
    roads: Optional[Sequence[str]] = None,
    speeds: Optional[Sequence[str]] = None,
    out: Union[str, Path] = "report",
    jobs: int = 0,
    baseline: Optional[Union[str, Path]] = None,
    quick: bool = False,
    control_rate_hz: float = 100.0,
    samples: Optional[int] = None,
    seed: int = 0,
) -> Dict[str, Any]:
    """Run every controller on every maneuver under each condition and write the report of
    ``cargo run --bin bench`` into ``out``: ``index.html``, ``report.md``, ``results.json``
    and each run's ``runs/<id>/trace.csv``.

    ``controllers`` maps a label to a Rust controller's name (``"none"``, ``"pid"``,
    ``"lqr"``, ``"mpc"``) or a Python policy: a callable taking the observation of
    :class:`yawlab.envs.YawControlEnv` (float64, 11) and returning its action (4 values in
    [-1, 1], clipped), called at ``control_rate_hz`` (a trained agent's ``predict``, say).
    One policy serves all its runs, which go in parallel and interleave their calls: it
    must be a function of the observation alone (no episode state) for the results not to
    depend on ``jobs``.
    ``maneuvers``, ``vehicles`` (presets or files), ``roads`` (``dry``, ``wet``, ``snow``,
    ``split_mu``) and ``speeds`` (``nominal``, ``near_limit``) default to the full grid's
    (every maneuver, every preset, dry / wet / snow, nominal), or the quick grid's with
    ``quick``. A policy that raises or returns a bad action makes its run an error cell
    with the message; the rest goes on. With ``baseline`` (an earlier ``results.json``) the
    report lists what got worse first. With ``samples`` (a count) each cell runs that many
    times, each sample with its own sensor seed, controller model mismatch and plant
    variation drawn from ``seed`` (as ``bench --samples``); the report gives pass rates with
    95 % Wilson intervals.

    Returns a dict: ``runs``, ``passed``, ``failed``, ``without_criterion``, ``errors``,
    ``wall_s``, ``regressions`` and ``worse`` (None without a baseline), ``folder``.
    """
    if not isinstance(controllers, dict) or not controllers:
        raise ValueError("controllers must be a non-empty dict: label -> name or policy")
    return dict(
        _core.bench(
            controllers,
            maneuvers=None if maneuvers is None else list(maneuvers),
            vehicles=None if vehicles is None else list(vehicles),
            roads=None if roads is None else list(roads),
            speeds=None if speeds is None else list(speeds),
            out=str(out),
            jobs=int(jobs),
            baseline=None if baseline is None else str(baseline),
            quick=bool(quick),
            control_rate_hz=float(control_rate_hz),
            samples=None if samples is None else int(samples),
            seed=int(seed),
        )
    )
