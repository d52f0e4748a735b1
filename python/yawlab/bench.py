"""Controller benchmarks from Python: the `bench` command's grid and report, with Python
policies among the controllers."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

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
    executor: str = "local",
    chunk_size: Optional[int] = None,
) -> Dict[str, Any]:
    """Run every controller on every maneuver under each condition and write the report of
    ``cargo run --bin bench`` into ``out``: ``index.html``, ``report.md``, ``results.json``
    and each run's ``runs/<id>/trace.csv``.

    ``controllers`` maps a label to a Rust controller's name (``"none"``, ``"pid"``,
    ``"lqr"``, ``"mpc"``, ``"fmu:PATH"``: a co-simulation FMU) or a Python policy: a callable taking the observation of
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

    ``executor="ray"`` runs the grid on Ray instead of this process's threads: chunks of
    ``chunk_size`` cells (default: about four chunks per CPU of the cluster) go to Ray
    tasks, each running its cells in Rust with the GIL released, and the report is written
    here from their records, the same as a local run's apart from timing. Ray must be
    installed (``pip install 'yawlab[ray]'``); it is started on this machine unless
    ``ray.init`` was called first (``ray.init(address="auto")`` for a cluster; the workers
    need yawlab, e.g. ``runtime_env={"py_modules": [yawlab]}`` or the wheel installed), and
    the traces are written into ``out`` by the workers, so on a cluster ``out`` should be
    on a shared file system. Registry controllers only (a Python policy runs in this
    process). A task that fails makes its cells error cells with the reason; Ctrl-C
    cancels the tasks and writes nothing.

    Returns a dict: ``runs``, ``passed``, ``failed``, ``without_criterion``, ``errors``,
    ``wall_s``, ``regressions`` and ``worse`` (None without a baseline), ``folder``.
    """
    if not isinstance(controllers, dict) or not controllers:
        raise ValueError("controllers must be a non-empty dict: label -> name or policy")
    if executor == "ray":
        return _bench_ray(
            controllers,
            maneuvers=maneuvers,
            vehicles=vehicles,
            roads=roads,
            speeds=speeds,
            out=out,
            baseline=baseline,
            quick=quick,
            samples=samples,
            seed=seed,
            chunk_size=chunk_size,
        )
    if executor != "local":
        raise ValueError(f"executor must be 'local' or 'ray', not {executor!r}")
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


def _run_chunk(grid: str, indices: List[int], out: Optional[str], first_pass: bool) -> str:
    """A Ray task: cells ``indices`` of the plan ``grid``, their records as JSON."""
    from yawlab import _core as core

    return core.bench_run_cells(grid, indices, out, first_pass)


def _bench_ray(
    controllers: Dict[str, Union[str, Policy]],
    *,
    maneuvers: Optional[Sequence[str]],
    vehicles: Optional[Sequence[str]],
    roads: Optional[Sequence[str]],
    speeds: Optional[Sequence[str]],
    out: Union[str, Path],
    baseline: Optional[Union[str, Path]],
    quick: bool,
    samples: Optional[int],
    seed: int,
    chunk_size: Optional[int],
) -> Dict[str, Any]:
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError(
            "executor='ray' needs Ray: pip install 'yawlab[ray]'"
        ) from e
    if chunk_size is not None and (not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size must be an int >= 1, not {chunk_size!r}")
    grid, n = _core.bench_plan(
        controllers,
        maneuvers=None if maneuvers is None else list(maneuvers),
        vehicles=None if vehicles is None else list(vehicles),
        roads=None if roads is None else list(roads),
        speeds=None if speeds is None else list(speeds),
        quick=bool(quick),
        samples=None if samples is None else int(samples),
        seed=int(seed),
    )
    if not ray.is_initialized():
        ray.init()
    cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
    size = chunk_size or max(1, -(-n // (4 * cpus)))
    out_s = str(out)
    Path(out_s).mkdir(parents=True, exist_ok=True)
    task = ray.remote(num_cpus=1)(_run_chunk)
    started = time.perf_counter()

    def run(indices: List[int], first_pass: bool) -> List[str]:
        chunks = [indices[i : i + size] for i in range(0, len(indices), size)]
        futures = [task.remote(grid, c, out_s, first_pass) for c in chunks]
        outputs = []
        try:
            for chunk, future in zip(chunks, futures):
                try:
                    outputs.append(ray.get(future))
                except (ray.exceptions.RayError, ray.exceptions.RayTaskError) as e:
                    reason = f"the Ray task of this cell failed: {type(e).__name__}: {e}"
                    outputs.append(_core.bench_error_cells(grid, chunk, reason.strip()))
        except KeyboardInterrupt:
            for f in futures:
                ray.cancel(f, force=True)
            raise
        return outputs

    outputs = run(list(range(n)), True)
    again = _core.bench_plotted_again(grid, outputs)
    if again:
        outputs += run(list(again), False)
    wall = time.perf_counter() - started
    return dict(
        _core.bench_report(
            grid,
            outputs,
            out_s,
            None if baseline is None else str(baseline),
            wall,
            cpus,
        )
    )
