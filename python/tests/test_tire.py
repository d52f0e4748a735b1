"""yawlab.Tire from Python: the small-slip limit against the file's own coefficients,
broadcasting, mirroring, the slip modes, and clear errors for bad input."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import yawlab

DATA = Path(__file__).resolve().parents[2] / "data" / "tir"
SEED = DATA / "seed_car_pac89.tir"
SEDAN = DATA / "Sedan_Pac02Tire.tir"


def coefficient(path: Path, key: str) -> float:
    """A coefficient read from the property file's text (independently of the model)."""
    m = re.search(rf"^\s*{key}\s*=\s*([-+0-9.eE]+)", path.read_text(), re.MULTILINE | re.IGNORECASE)
    assert m, key
    return float(m.group(1))


def test_pac89_cornering_stiffness_is_the_files_bcd():
    # PAC89 (Bakker, Nyborg, Pacejka 1989): BCD = a3 sin(2 atan(Fz / a4)), N/deg, Fz in kN,
    # is the slope of Fy where the curve's argument x = alpha + Sh is zero, Sh = a9 Fz + a10
    # (deg) without camber; ISO-W Fy = -Fy_formula.
    tire = yawlab.Tire.from_tir(SEED)
    fz = 4000.0
    fz_kn = fz / 1000.0
    a3, a4 = coefficient(SEED, "a3"), coefficient(SEED, "a4")
    a9, a10 = coefficient(SEED, "a9"), coefficient(SEED, "a10")
    bcd_per_rad = a3 * math.sin(2.0 * math.atan(fz_kn / a4)) * 180.0 / math.pi
    alpha0 = -math.radians(a9 * fz_kn + a10)
    da = 1e-6
    f = tire.evaluate(fz, 0.0, alpha0 + np.array([-da, da]), combined=False)
    slope = (f["fy_n"][1] - f["fy_n"][0]) / (2 * da)
    assert slope == pytest.approx(-bcd_per_rad, rel=1e-6)


def test_inputs_broadcast_like_numpy():
    tire = yawlab.Tire.from_tir(SEDAN)
    loads = np.array([[2000.0], [4000.0], [6000.0]])
    alphas = np.deg2rad(np.linspace(-10, 10, 5))
    f = tire.evaluate(loads, 0.0, alphas)
    assert set(f) == {"fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm"}
    for v in f.values():
        assert v.shape == (3, 5) and v.dtype == np.float64
    np.testing.assert_array_equal(f["fz_n"], np.broadcast_to(loads, (3, 5)))
    # More load, more lateral force at the same slip angle; the force opposes the angle.
    assert np.all(np.abs(f["fy_n"][2, [0, -1]]) > np.abs(f["fy_n"][0, [0, -1]]))
    assert f["fy_n"][1, -1] < 0 < f["fy_n"][1, 0]
    # Scalars in, 0-d arrays out.
    assert tire.evaluate(3000.0, 0.05, 0.0)["fx_n"].shape == ()


def test_mounted_on_the_other_side_mirrors():
    left = yawlab.Tire.from_tir(SEDAN)
    right = left.mounted_on("right")
    alpha = np.deg2rad(np.array([-6.0, -1.0, 2.0, 8.0]))
    gamma = np.deg2rad(1.5)
    a = left.evaluate(4500.0, 0.03, alpha, gamma)
    b = right.evaluate(4500.0, 0.03, -alpha, -gamma)
    np.testing.assert_allclose(b["fy_n"], -a["fy_n"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(b["mz_nm"], -a["mz_nm"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(b["fx_n"], a["fx_n"], rtol=1e-12, atol=1e-9)


def test_slip_modes_and_no_load():
    tire = yawlab.Tire.from_tir(SEED)
    alpha = np.deg2rad(np.array([1.0, 4.0]))
    combined = tire.evaluate(4000.0, 0.0, alpha)
    pure = tire.evaluate(4000.0, 0.0, alpha, combined=False)
    # With no longitudinal slip the friction ellipse keeps Fy as it is.
    np.testing.assert_allclose(combined["fy_n"], pure["fy_n"], rtol=1e-12)
    # With both slips, combined slip reduces the lateral force.
    both = tire.evaluate(4000.0, 0.1, alpha)
    assert np.all(np.abs(both["fy_n"]) < np.abs(pure["fy_n"]))
    none = tire.evaluate(0.0, 0.1, alpha)
    for v in none.values():
        np.testing.assert_array_equal(v, 0.0)


def test_bad_input_is_a_clear_error():
    with pytest.raises(yawlab.TireFileError, match="no_such.tir"):
        yawlab.Tire.from_tir(DATA / "no_such.tir")
    assert issubclass(yawlab.TireFileError, yawlab.YawlabError)
    tire = yawlab.Tire.from_tir(SEED)
    with pytest.raises(ValueError, match=r"kappa\[1\] is NaN"):
        tire.evaluate(4000.0, [0.0, float("nan")], 0.0)
    with pytest.raises(ValueError, match=r"alpha\[0\] is inf"):
        tire.evaluate(4000.0, 0.0, [math.inf])
    with pytest.raises(ValueError):
        tire.evaluate(np.ones(3), np.ones(4), 0.0)
    with pytest.raises(ValueError, match="side"):
        tire.mounted_on("middle")
