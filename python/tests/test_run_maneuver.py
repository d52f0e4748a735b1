"""yawlab.run_maneuver: Rust controllers by name through the runner, Python policies
through the episode loop; the two agree for the passive car, and a controller shows."""

from __future__ import annotations

import numpy as np
import pytest

import yawlab


def metric(result, name):
    return next(m for m in result["metrics"] if m["name"] == name)


def test_the_passive_car_is_the_same_through_either_loop():
    rust = yawlab.run_maneuver("lane_change", "none", speed_kmh=60.0, sensors="ideal")
    python = yawlab.run_maneuver(
        "lane_change", lambda obs: np.zeros(4), speed_kmh=60.0, sensors="ideal"
    )
    assert rust["ending"] == python["ending"] == "finished"
    for channel in ("x_m", "y_m", "yaw_rate_radps", "steering_wheel_angle_rad"):
        np.testing.assert_array_equal(rust["trace"][channel], python["trace"][channel])
    assert metric(rust, "course completed")["value"] == 1.0
    assert rust["simulated_s"] == python["simulated_s"]


def test_a_rust_controller_brakes_where_the_passive_car_does_not():
    passive = yawlab.run_maneuver("lane_change", "none", speed_kmh=100.0, mu=0.5)
    pid = yawlab.run_maneuver("lane_change", "pid", speed_kmh=100.0, mu=0.5)
    assert pid["controller_calls"] > 100
    brake = sum(np.abs(pid["trace"][f"brake_delta_{w}_nm"]).max() for w in ("fl", "fr", "rl", "rr"))
    assert brake > 100.0
    assert not any(
        np.abs(passive["trace"][f"brake_delta_{w}_nm"]).max() for w in ("fl", "fr", "rl", "rr")
    )


def test_bad_arguments_are_clear_errors():
    with pytest.raises(ValueError, match="unknown controller"):
        yawlab.run_maneuver("lane_change", "no_such_controller")
    with pytest.raises(ValueError, match="unknown maneuver"):
        yawlab.run_maneuver("no_such_maneuver")
    with pytest.raises(TypeError, match="kp"):
        yawlab.run_maneuver("lane_change", "pid", config={"kp": [1, 2]})
    with pytest.raises(ValueError, match="config"):
        yawlab.run_maneuver("lane_change", lambda obs: np.zeros(4), config={"kp": 1.0})


def test_a_speed_beyond_the_plant_is_refused_naming_the_limit():
    with pytest.raises(ValueError, match="250 km/h"):
        yawlab.run_maneuver("lane_change", "none", speed_kmh=1e9)
    with pytest.raises(ValueError, match="mu = 2.5"):
        yawlab.run_maneuver("lane_change", "none", mu=2.5)
