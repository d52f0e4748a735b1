"""The learned controller shipped with yawlab (``yawlab.policies.pretrained()``): PPO trained
on yawlab/YawControl-v1 as a residual of the PID ESC. Judged side by side with the passive
car and the PID alone: it passes the FMVSS 126 sine-with-dwell series on the seed car on
the dry road and on mu 0.5 with four sensor seeds, where the passive car fails on mu 0.5;
it acts (it is not the PID under another name), its held-out return lies between the passive
car's and the PID's; and where the PID completes a maneuver at
the limit (low and split friction, hard braking), so does it."""

from __future__ import annotations

import numpy as np
import pytest

import yawlab
from yawlab.evaluation import series_passed, sine_with_dwell_series
from yawlab.policies import PRETRAINED, MlpPolicy, pretrained

NAME = "yawcontrol_v1_residual_pid"


@pytest.fixture(scope="module")
def policy() -> MlpPolicy:
    return pretrained(NAME)


def test_it_is_a_residual_of_the_pid_trained_on_v1(policy):
    assert NAME in PRETRAINED
    assert policy.base_controller == "pid"
    assert policy.meta["env"] == "yawlab/YawControl-v1"
    with pytest.raises(ValueError, match="no pretrained policy 'nope'"):
        pretrained("nope")


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_it_passes_the_fmvss_126_series_on_dry_and_on_mu_0_5(policy, seed):
    for mu in (1.0, 0.5):
        rows = sine_with_dwell_series(policy, mu=mu, seed=seed)
        assert series_passed(rows), (mu, rows)
        # The responsiveness criterion with a margin: at least 1.83 m from 5 A on.
        assert min(r.displacement_m for r in rows if r.amplitude_factor >= 5.0) >= 1.84


def test_side_by_side_the_passive_car_fails_on_mu_0_5_and_the_pid_passes():
    assert not series_passed(sine_with_dwell_series("none", mu=0.5, amplitudes=(5.0,)))
    assert series_passed(sine_with_dwell_series("pid", mu=0.5, amplitudes=(5.0,)))
    assert series_passed(sine_with_dwell_series("none", mu=1.0, amplitudes=(1.5, 6.5)))


def test_it_acts(policy):
    actions = []

    def recording(obs):
        a = policy(obs)
        actions.append(a)
        return a

    recording.base_controller = "pid"  # type: ignore[attr-defined]
    options = dict(mu=0.5, amplitude_factor=5.0, seed=1)
    out = yawlab.run_maneuver("sine_with_dwell", recording, **options)
    pid = yawlab.run_maneuver("sine_with_dwell", "pid", **options)
    assert np.abs(np.array(actions)).mean() > 0.01
    assert np.abs(out["trace"]["yaw_rate_radps"] - pid["trace"]["yaw_rate_radps"]).max() > 0.01


@pytest.mark.parametrize(
    "maneuver,options",
    [
        ("lane_change", dict(mu=1.0)),
        ("lane_change", dict(mu=0.5)),
        ("lane_change", dict(split_mu=(1.0, 0.3))),
        ("split_mu_braking", {}),
        ("split_mu_braking", dict(mirrored=True)),
        ("pulse_steer", dict(mu=0.5)),
        ("step_steer", dict(mu=0.5)),
        ("constant_radius", dict(mu=0.5)),
        ("sine_with_dwell", dict(split_mu=(1.0, 0.3), amplitude_factor=5.0)),
    ],
)
def test_where_the_pid_holds_the_car_so_does_it(policy, maneuver, options):
    for seed in (1, 2):
        pid = yawlab.run_maneuver(maneuver, "pid", seed=seed, **options)
        out = yawlab.run_maneuver(maneuver, policy, seed=seed, **options)
        assert pid["ending"] in ("completed", "finished")
        assert out["ending"] == pid["ending"], (seed, out["ending"])
        pid_passed = all(m["passed"] is not False for m in pid["metrics"])
        passed = all(m["passed"] is not False for m in out["metrics"])
        assert passed or not pid_passed, (seed, out["metrics"])


def test_its_held_out_return_lies_between_the_passive_cars_and_the_pids(policy):
    # The README's figures: 24 held-out v1 episodes (60-100 km/h, mu 0.5-1.0, as trained).
    from yawlab.evaluation import _Zeros, held_out_return

    kwargs = dict(speed_kmh=(60.0, 100.0), mu=(0.5, 1.0))
    learned = held_out_return(policy, "yawlab/YawControl-v1", **kwargs)
    pid = held_out_return(_Zeros("pid"), "yawlab/YawControl-v1", **kwargs)
    passive = held_out_return(_Zeros(), "yawlab/YawControl-v1", **kwargs)
    assert learned == pytest.approx(1.52, abs=0.01)
    assert pid == pytest.approx(2.24, abs=0.01)
    assert passive == pytest.approx(-6.10, abs=0.01)
    # It does not beat its base: the README says so, and this holds it to that.
    assert passive < learned < pid
