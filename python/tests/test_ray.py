"""The Ray executor: `yawlab.bench(..., executor="ray")` on real Ray (`ray.init(num_cpus=2)`
on this machine) writes the same results.json as the local executor, apart from timing,
for a nominal and a sampled grid."""

from __future__ import annotations

import json

import pytest

import yawlab

ray = pytest.importorskip("ray")

# Wall-clock figures, as yawlab_bench::results::is_timing names them.
TIMING = ("solve time", "solver time", "per call", "call time", "longer than the control period")


def without_timing(path):
    r = json.loads(path.read_text())
    r["wall_s"], r["jobs"] = 0, 0
    for run in r["runs"]:
        s = run["outcome"].get("summary")
        if s is None:
            continue
        s["timing"]["wall_s"] = 0
        s["timing"]["realtime_factor"] = None
        s["timing"]["controller"] = None
        for m in s["controller"]["statistics"] + s["metrics"]:
            if any(w in m["name"].lower() for w in TIMING):
                m["value"] = 0
    return r


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


GRID = dict(maneuvers=["lane_change", "step_steer"], vehicles=["seed_car"], roads=["dry", "snow"])


@pytest.mark.parametrize("samples", [None, 2])
def test_ray_writes_the_local_results(tmp_path, local_ray, samples):
    controllers = {"none": "none", "pid": "pid"}
    local = yawlab.bench(controllers, out=tmp_path / "local", samples=samples, **GRID)
    remote = yawlab.bench(
        controllers, out=tmp_path / "ray", samples=samples, executor="ray", chunk_size=3, **GRID
    )
    assert remote["runs"] == local["runs"] == 8 * (samples or 1)
    assert remote["passed"] == local["passed"] and remote["errors"] == 0
    a = without_timing(tmp_path / "local" / "results.json")
    b = without_timing(tmp_path / "ray" / "results.json")
    assert a == b
    # The traces are written by the workers into the same folders.
    for run in b["runs"]:
        local_trace = tmp_path / "local" / "runs" / run["id"] / "trace.csv"
        remote_trace = tmp_path / "ray" / "runs" / run["id"] / "trace.csv"
        assert local_trace.exists() == remote_trace.exists(), run["id"]
    html = (tmp_path / "ray" / "index.html").read_text()
    assert html.count("<svg") == (tmp_path / "local" / "index.html").read_text().count("<svg")


def test_ray_refuses_python_policies_and_bad_chunks(tmp_path, local_ray):
    with pytest.raises(ValueError, match="Python policy"):
        yawlab.bench({"p": lambda obs: [0, 0, 0, 0]}, quick=True, executor="ray", out=tmp_path)
    with pytest.raises(ValueError, match="chunk_size"):
        yawlab.bench({"none": "none"}, quick=True, executor="ray", chunk_size=0, out=tmp_path)
    with pytest.raises(ValueError, match="executor"):
        yawlab.bench({"none": "none"}, quick=True, executor="dask", out=tmp_path)


def test_a_failed_task_is_its_cells_error_and_the_rest_completes(tmp_path, local_ray, monkeypatch):
    import importlib
    import os

    module = importlib.import_module("yawlab.bench")
    original = module._run_chunk

    # A local function, so Ray ships it by value; it calls the real chunk runner (by
    # reference, the workers' own yawlab) except for the chunk holding cell 0 (raises) or
    # cell 1 (its worker process dies: Ray retries it, then gives up).
    def flaky(grid, indices, out, first_pass):
        if 0 in indices:
            raise RuntimeError("injected failure")
        if 1 in indices:
            os._exit(1)
        return original(grid, indices, out, first_pass)

    monkeypatch.setattr(module, "_run_chunk", flaky)
    controllers = {"none": "none", "pid": "pid"}
    result = yawlab.bench(controllers, out=tmp_path, executor="ray", chunk_size=1, **GRID)
    assert result["runs"] == 8 and result["errors"] == 2
    runs = json.loads((tmp_path / "results.json").read_text())["runs"]
    errors = {i: r["outcome"]["message"] for i, r in enumerate(runs) if "message" in r["outcome"]}
    assert sorted(errors) == [0, 1], errors
    assert "RayTaskError" in errors[0] and "injected failure" in errors[0], errors[0]
    assert "WorkerCrashedError" in errors[1] or "worker" in errors[1].lower(), errors[1]
    # The other six cells ran, as they do locally.
    local = yawlab.bench(controllers, out=tmp_path / "local", **GRID)
    a = without_timing(tmp_path / "local" / "results.json")["runs"]
    b = without_timing(tmp_path / "results.json")["runs"]
    assert [x for i, x in enumerate(a) if i > 1] == [x for i, x in enumerate(b) if i > 1]
    assert local["errors"] == 0


CTRL_C_SCRIPT = """
import signal, sys, time
import ray, yawlab
# Ctrl-C raises KeyboardInterrupt even if this process was started with SIGINT ignored
# (as a background job of a non-interactive shell is).
signal.signal(signal.SIGINT, signal.default_int_handler)
ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
print("ready", flush=True)
try:
    yawlab.bench(
        {"none": "none", "pid": "pid"},
        maneuvers=["sine_with_dwell"],
        vehicles=["seed_car", "sedan"],
        roads=["dry", "wet", "snow", "split_mu"],
        out=sys.argv[1],
        executor="ray",
        chunk_size=1,
    )
except KeyboardInterrupt:
    started = time.perf_counter()
    assert ray.get(ray.remote(lambda: 42).remote()) == 42
    print(f"interrupted; a new task ran in {time.perf_counter() - started:.2f} s", flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def test_ctrl_c_cancels_a_ray_grid(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    # A real Ctrl-C (SIGINT) to a process running a Ray grid of 16 sine-with-dwell
    # procedures (about a minute on two workers), 3 s after its tasks started: bench raises
    # KeyboardInterrupt soon after, writes no report, and the cancelled tasks free the
    # cluster (a new task runs at once, not after the grid's remaining cells).
    def interrupted_run():
        proc = subprocess.Popen(
            [sys.executable, "-c", CTRL_C_SCRIPT, str(tmp_path)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            assert proc.stdout.readline().strip() == "ready"
            time.sleep(3.0)
            sent = time.perf_counter()
            proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=120)
        finally:
            proc.kill()
        return proc.returncode, out, err, sent

    code, out, err, sent = interrupted_run()
    for _ in range(3):
        if not (code != 130 and "grpc" in err and "interrupted" not in out):
            break
        # Ray's own driver sometimes aborts in its gRPC client when the SIGINT lands (a C++
        # stack trace, exit 1; seen in CI in both venvs, twice in a row once): the grid still
        # stopped and wrote nothing. Again (up to three more times), to check the
        # cancellation itself.
        assert not (tmp_path / "results.json").exists()
        code, out, err, sent = interrupted_run()
    assert code == 130, (code, out, err[-2000:])
    assert time.perf_counter() - sent < 30.0
    seconds = float(out.split("a new task ran in ")[1].split(" s")[0])
    assert seconds < 15.0, out
    assert not (tmp_path / "results.json").exists()
