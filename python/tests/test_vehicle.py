"""yawlab.Vehicle: presets and files, parameters against the static loads they imply."""

from __future__ import annotations

from pathlib import Path

import pytest

import yawlab

GRAVITY = 9.80665


def test_presets_and_their_static_loads():
    assert {"seed_car", "sedan", "ev_awd"} <= set(yawlab.Vehicle.presets())
    car = yawlab.Vehicle.preset("sedan")
    p = car.params
    mass = p["mass"]["mass_kg"]
    wheelbase = p["geometry"]["wheelbase_m"]
    b = p["geometry"]["cg_to_rear_axle_m"]
    loads = car.static_loads_n
    # Statics: the loads carry the weight, split by the CG's position along the wheelbase.
    assert sum(loads) == pytest.approx(mass * GRAVITY, rel=1e-12)
    assert loads[0] + loads[1] == pytest.approx(mass * GRAVITY * b / wheelbase, rel=1e-12)
    (xf, yl), (_, yr) = car.wheel_positions_m[0], car.wheel_positions_m[1]
    assert xf == pytest.approx(wheelbase - b) and yl == -yr > 0
    # Its tires: the sedan's PAC2002, the right one mirrored.
    left, right = car.tire(0), car.tire(1)
    assert left.model == "PAC2002"
    fl = left.evaluate(4000.0, 0.0, 0.05)["fy_n"]
    fr = right.evaluate(4000.0, 0.0, -0.05)["fy_n"]
    assert float(fr) == pytest.approx(-float(fl), rel=1e-12)


def test_a_vehicle_file_and_bad_ones(tmp_path: Path):
    with pytest.raises(yawlab.VehicleFileError):
        yawlab.Vehicle.preset("no_such_car")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[mass]\nmass_kg = -5\n")
    with pytest.raises(yawlab.VehicleFileError):
        yawlab.Vehicle.from_toml(bad)
    with pytest.raises(ValueError, match="corner"):
        yawlab.Vehicle.preset("seed_car").tire(4)
