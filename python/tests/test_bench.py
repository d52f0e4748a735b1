"""yawlab.bench: Python policies benchmarked beside the Rust controllers in the bench
command's report; a policy that raises is an error cell, the rest goes on."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import yawlab


def yaw_damper(obs: np.ndarray) -> np.ndarray:
    """Brake the inner rear wheel in proportion to the yaw-rate error."""
    error = float(obs[1] - obs[2])
    action = np.zeros(4)
    action[2 if error > 0 else 3] = -min(1.0, 3.0 * abs(error))
    return action


def test_python_policies_join_the_report(tmp_path):
    out = tmp_path / "report"
    summary = yawlab.bench(
        {"none": "none", "damper": yaw_damper},
        maneuvers=["lane_change", "step_steer"],
        vehicles=["seed_car"],
        roads=["dry", "snow"],
        out=out,
        jobs=2,
    )
    assert summary["runs"] == 8 and summary["errors"] == 0, summary
    assert summary["regressions"] is None
    results = json.loads((out / "results.json").read_text())
    assert results["schema_version"] == 2
    runs = {r["id"]: r for r in results["runs"]}
    damper = runs["damper/lane_change/seed_car/dry/nominal"]["outcome"]
    assert damper["status"] == "ran"
    assert damper["summary"]["controller"]["name"] == "damper"
    assert damper["summary"]["timing"]["controller"]["calls"] > 400
    assert (out / "runs" / "damper" / "lane_change" / "seed_car" / "dry" / "nominal" / "trace.csv").exists()
    # The page parses and has the Python controller's column.
    page = ET.parse(out / "index.html").getroot()
    headers = [th.text for th in page.iter("{http://www.w3.org/1999/xhtml}th")]
    assert "damper" in headers
    md = (out / "report.md").read_text()
    assert "| maneuver | none | damper |" in md
    # Against itself: no regression.
    again = yawlab.bench(
        {"none": "none", "damper": yaw_damper},
        maneuvers=["lane_change", "step_steer"],
        vehicles=["seed_car"],
        roads=["dry", "snow"],
        out=tmp_path / "again",
        baseline=out / "results.json",
    )
    assert again["regressions"] == 0


def test_a_policy_that_raises_is_an_error_cell(tmp_path):
    def broken(obs):
        raise RuntimeError("no policy here")

    summary = yawlab.bench(
        {"none": "none", "broken": broken},
        maneuvers=["step_steer"],
        vehicles=["seed_car"],
        roads=["dry"],
        out=tmp_path,
    )
    assert summary["runs"] == 2 and summary["errors"] == 1
    results = json.loads((tmp_path / "results.json").read_text())
    outcome = results["runs"][1]["outcome"]
    assert outcome["status"] == "error"
    assert "broken" in outcome["message"] and "no policy here" in outcome["message"]


def test_bad_arguments_are_refused(tmp_path):
    with pytest.raises(ValueError, match="non-empty dict"):
        yawlab.bench({}, out=tmp_path)
    with pytest.raises(ValueError, match="unknown maneuver"):
        yawlab.bench({"none": "none"}, maneuvers=["nope"], out=tmp_path)
    with pytest.raises(ValueError, match="unknown controller"):
        yawlab.bench({"x": "nope"}, out=tmp_path)
    with pytest.raises(ValueError, match="callable"):
        yawlab.bench({"x": 3}, out=tmp_path)
    with pytest.raises(ValueError, match="samples=0"):
        yawlab.bench({"none": "none"}, quick=True, samples=0, out=tmp_path)


def test_a_sampled_grid_from_python_gives_pass_rates(tmp_path):
    summary = yawlab.bench(
        {"none": "none", "pid": "pid"},
        maneuvers=["lane_change"],
        vehicles=["seed_car"],
        roads=["wet"],
        samples=3,
        seed=2,
        out=tmp_path,
    )
    assert summary["runs"] == 6
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["grid"]["samples"] == 3 and results["grid"]["seed"] == 2
    ids = [r["id"] for r in results["runs"]]
    assert "pid/lane_change/seed_car/wet/nominal/s2" in ids
    draws: dict = {}
    for r in results["runs"]:
        draws.setdefault(r["id"].split("/", 1)[1], []).append(r["cell"]["draw"])
    # The passive car and the PID share each sample's draw.
    assert len(draws) == 3 and all(a == b for a, b in draws.values())
    assert "## Samples" in (tmp_path / "report.md").read_text()


def test_ctrl_c_stops_the_grid(tmp_path):
    import _thread
    import threading
    import time

    # Ctrl-C (as _thread.interrupt_main gives it) 0.2 s in: the grid of 16 sine-with-dwell
    # procedures (12 s here on one thread) stops after the cell it is running (under 1 s),
    # skipping the rest, and writes no report.
    import signal

    # Python's own SIGINT handler, even if pytest was started with SIGINT ignored (as a
    # background job of a non-interactive shell is; interrupt_main then does nothing).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.2, _thread.interrupt_main)
    started = time.perf_counter()
    timer.start()
    try:
        interrupted(tmp_path)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert time.perf_counter() - started < 8.0
    assert not (tmp_path / "results.json").exists()


def interrupted(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        yawlab.bench(
            {"none": "none", "pid": "pid"},
            maneuvers=["sine_with_dwell"],
            vehicles=["seed_car", "sedan"],
            roads=["dry", "wet", "snow", "split_mu"],
            out=tmp_path,
            jobs=1,
        )
