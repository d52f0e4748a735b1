"""The Ray executor's overhead, measured in one run: the same grid through
`yawlab.bench(...)` (the local rayon pool) and `yawlab.bench(..., executor="ray")` on a
local Ray with all the machine's CPUs, alternately, and the results compared (equal apart
from timing). A benchmark, not a test.

Run: `python python/examples/bench_ray.py [--quick] [--rounds N]` (after
`pip install './python[ray]'`). The default grid is the bench command's (every controller
on every maneuver, each preset, dry / wet / snow, nominal speed: 360 runs).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import ray

import yawlab


# Wall-clock figures, as yawlab_bench::results::is_timing names them.
TIMING = ("solve time", "solver time", "per call", "call time", "longer than the control period")


def metrics(path: Path) -> list:
    """Each run's metrics and controller statistics, wall-clock figures left out."""
    runs = json.loads(path.read_text())["runs"]
    out = []
    for run in runs:
        s = run["outcome"].get("summary")
        if s is None:
            out.append(run["outcome"])
            continue
        out.append(
            [
                (m["name"], m["value"])
                for m in s["metrics"] + s["controller"]["statistics"]
                if not any(w in m["name"].lower() for w in TIMING)
            ]
        )
    return out


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--quick", action="store_true", help="the quick grid instead of the default")
    p.add_argument("--rounds", type=int, default=2)
    args = p.parse_args()
    controllers = {c: c for c in ("none", "pid", "lqr", "mpc")}
    if args.quick:
        controllers = {"none": "none", "pid": "pid"}
    cpus = os.cpu_count() or 1
    ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False)
    times = {"local": [], "ray": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.rounds):
            for executor in ("local", "ray"):
                out = Path(tmp) / f"{executor}{i}"
                t = time.perf_counter()
                r = yawlab.bench(controllers, quick=args.quick, out=out, executor=executor)
                times[executor].append(time.perf_counter() - t)
                print(f"round {i + 1} {executor:>5}: {r['runs']} runs in {times[executor][-1]:.1f} s")
        same = metrics(Path(tmp) / "local0" / "results.json") == metrics(
            Path(tmp) / "ray0" / "results.json"
        )
    local, remote = min(times["local"]), min(times["ray"])
    print(
        f"best of {args.rounds}: local {local:.1f} s, Ray {remote:.1f} s on {cpus} CPUs: "
        f"Ray overhead {100 * (remote / local - 1):+.0f} %; metrics identical: {same}"
    )
    ray.shutdown()


if __name__ == "__main__":
    main()
