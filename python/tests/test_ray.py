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
