"""Residual policies: an agent's action added to a Rust controller's command
(``base_controller``). An action of zeros over the PID is the PID, bit for bit, through
every path a policy runs on (one episode, the native batch, a policy with its base named,
the bench); a positive action takes the base's braking back; a bad base is refused."""

from __future__ import annotations

import json

import numpy as np
import pytest

import yawlab
from yawlab import _core
from yawlab.envs import YawControlEnv, YawControlVectorEnv
from yawlab.policies import MlpPolicy

WHEELS = ("fl", "fr", "rl", "rr")


def zeros(obs):
    return np.zeros(4)


def zero_policy(base_controller):
    """An MlpPolicy whose action is zero everywhere, trained (say) over ``base_controller``."""
    layers = [(np.ones((8, 11)) * 0.1, np.zeros(8)), (np.zeros((4, 8)), np.zeros(4))]
    return MlpPolicy(layers, np.zeros(11), np.ones(11), base_controller=base_controller)


@pytest.mark.parametrize(
    "maneuver,options",
    [
        ("sine_with_dwell", dict(mu=0.5, amplitude_factor=5.0, seed=3)),
        ("lane_change", dict(mu=1.0, seed=4)),
        # The driver brakes hard and the PID releases the low side's brake (a negative
        # brake torque change): zeros keep the release.
        ("split_mu_braking", dict(seed=1)),
    ],
)
def test_zero_action_over_the_pid_is_the_pid(maneuver, options):
    pid = yawlab.run_maneuver(maneuver, "pid", **options)
    residual = yawlab.run_maneuver(maneuver, zeros, base_controller="pid", **options)
    assert residual["ending"] == pid["ending"]
    assert set(residual["trace"]) == set(pid["trace"])
    for name, column in pid["trace"].items():
        assert np.array_equal(residual["trace"][name], column), name
    assert residual["metrics"] == pid["metrics"]
    # The PID did act (the comparison is not of two passive cars).
    assert max(np.abs(pid["trace"][f"brake_delta_{w}_nm"]).max() for w in WHEELS) > 100.0


def test_the_native_batch_steps_the_base_as_one_episode_does():
    spec = dict(speed_kmh=80.0, mu=0.5, seed=7, amplitude_factor=5.5)
    episode = _core.Episode(
        "sine_with_dwell", base_controller="pid", record_every=0, control_rate_hz=100.0, **spec
    )
    batch = _core.EpisodeBatch(2, base_controller="pid", threads=2)
    for i in range(2):
        batch.reset(i, "sine_with_dwell", 80.0, 0.5, 7, 5.5)
    steps = 0
    while not episode.done:
        packed = batch.step(np.zeros((2, 4)))
        episode.step(np.zeros(4))
        steps += 1
        assert np.array_equal(packed[0, :11], episode.observation())
        assert np.array_equal(packed[1, :11], episode.observation())
    assert steps > 400 and packed[0, 14] == 1.0  # completed
    # The PID keeps the car stable on mu 0.5 at 5.5 A, where the passive car's yaw rate
    # does not settle (ratio 1.00 s after COS 88 %, limit 35).
    def ratio(metrics):
        return next(m for m in metrics if m["name"] == "yaw-rate ratio 1.00 s after COS")

    passive = yawlab.run_maneuver("sine_with_dwell", "none", **spec)
    assert ratio(passive["metrics"])["passed"] is False
    assert episode.ending == "completed" and ratio(episode.report())["passed"] is True


def test_a_positive_action_takes_the_base_braking_back():
    options = dict(mu=0.5, amplitude_factor=5.0, seed=3)
    pid = yawlab.run_maneuver("sine_with_dwell", "pid", **options)["trace"]
    assert pid["brake_delta_fl_nm"].max() > 100.0 and pid["brake_delta_fr_nm"].max() > 100.0
    # +1 on the front wheels (no motor on the rear-driven seed car): no front braking left.
    out = yawlab.run_maneuver(
        "sine_with_dwell", lambda obs: np.array([1.0, 1.0, 0.0, 0.0]), base_controller="pid",
        **options,
    )["trace"]
    assert out["brake_delta_fl_nm"].max() == 0.0 and out["brake_delta_fr_nm"].max() == 0.0
    assert out["drive_delta_fl_nm"].max() == 0.0
    # -0.25 on every wheel over the passive car ("none") is -0.25 alone.
    alone = yawlab.run_maneuver("step_steer", lambda obs: np.full(4, -0.25), seed=1)["trace"]
    over = yawlab.run_maneuver(
        "step_steer", lambda obs: np.full(4, -0.25), base_controller="none", seed=1
    )["trace"]
    for name in ("speed_mps", "yaw_rate_radps", "brake_delta_rl_nm"):
        assert np.array_equal(alone[name], over[name]), name


def test_a_residual_policy_carries_its_base(tmp_path):
    policy = zero_policy("pid")
    policy.save(tmp_path / "policy.npz")
    loaded = MlpPolicy.load(tmp_path / "policy.npz")
    assert loaded.base_controller == "pid"
    assert MlpPolicy.load(tmp_path / "policy.npz").base_controller == "pid"
    options = dict(mu=0.5, amplitude_factor=5.0, seed=2)
    pid = yawlab.run_maneuver("sine_with_dwell", "pid", **options)
    out = yawlab.run_maneuver("sine_with_dwell", loaded, **options)
    assert out["metrics"] == pid["metrics"]
    # The bench runs it over its base too: the same metrics as the PID's cell.
    summary = yawlab.bench(
        {"pid": "pid", "residual": loaded},
        maneuvers=["sine_with_dwell"],
        vehicles=["seed_car"],
        roads=["wet"],
        out=tmp_path / "report",
        jobs=2,
    )
    assert summary["errors"] == 0, summary
    runs = {r["id"]: r for r in json.loads((tmp_path / "report" / "results.json").read_text())["runs"]}
    metrics = {
        label: [
            (m["name"], m["value"])
            for m in runs[f"{label}/sine_with_dwell/seed_car/wet/nominal"]["outcome"]["summary"][
                "metrics"
            ]
        ]
        for label in ("pid", "residual")
    }
    assert metrics["residual"] == metrics["pid"] and len(metrics["pid"]) > 5


def test_a_bad_base_controller_is_refused():
    with pytest.raises(ValueError, match="base_controller: unknown controller 'nope'"):
        _core.Episode("lane_change", base_controller="nope")
    with pytest.raises(ValueError, match="base_controller: unknown controller 'nope'"):
        _core.EpisodeBatch(2, base_controller="nope")
    with pytest.raises(ValueError, match="runs at 100 Hz: control_rate_hz must be the same"):
        _core.Episode("lane_change", base_controller="pid", control_rate_hz=50.0)
    with pytest.raises(ValueError, match="base_controller is for a Python policy"):
        yawlab.run_maneuver("lane_change", "pid", base_controller="pid")
    with pytest.raises(ValueError, match="base_controller"):
        YawControlEnv(base_controller="nope")
    with pytest.raises(ValueError, match="base_controller"):
        YawControlVectorEnv(2, base_controller="nope")
    with pytest.raises(ValueError, match="base_controller"):
        MlpPolicy([(np.zeros((4, 11)), np.zeros(4))], np.zeros(11), np.ones(11), base_controller=3)
