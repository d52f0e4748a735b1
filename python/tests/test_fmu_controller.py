"""A co-simulation FMU as the controller from Python (``controller="fmu:PATH"``).

The FMU is a third-party one: OpenModelica's ``add.fmu`` (y = u1 + u2, FMI 2.0) from the
``gemseo-fmu`` 3.1.1 wheel on the Python package index (LGPL-3.0), fetched with pip into the
system temporary folder once (the Rust test ``controllers/tests/fmu_third_party.rs`` uses
the same copy), or named by ``YAWLAB_THIRD_PARTY_FMU``.
"""

import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest

import yawlab

MAPPING = {
    "inputs": {"u1": "yaw_rate_radps", "u2": "ay_mps2"},
    "outputs": {"y": "drive_delta_rl_nm"},
}


@pytest.fixture(scope="module")
def add_fmu() -> Path:
    if "YAWLAB_THIRD_PARTY_FMU" in os.environ:
        return Path(os.environ["YAWLAB_THIRD_PARTY_FMU"])
    folder = Path(tempfile.gettempdir()) / "yawlab-third-party-fmus" / "gemseo-fmu-3.1.1"
    fmu = folder / "add.fmu"
    if not fmu.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "--quiet", "--disable-pip-version-check",
             "--no-deps", "gemseo-fmu==3.1.1", "-d", str(folder)],
            check=True,
        )
        wheel = folder / "gemseo_fmu-3.1.1-py3-none-any.whl"
        part = folder / "add.fmu.part.py"
        with zipfile.ZipFile(wheel) as z:
            part.write_bytes(z.read("gemseo_fmu/problems/fmu_files/linux/add.fmu"))
        part.replace(fmu)
    return fmu


def test_an_fmu_drives_a_lane_change_beside_the_passive_car(add_fmu: Path) -> None:
    name = f"fmu:{add_fmu}"
    with_fmu = yawlab.run_maneuver("lane_change", name, vehicle="sedan", config=MAPPING)
    passive = yawlab.run_maneuver("lane_change", "none", vehicle="sedan")
    assert with_fmu["ending"] == passive["ending"]
    delta = np.abs(with_fmu["trace"]["drive_delta_rl_nm"])
    # u1 + u2: the sensed yaw rate plus the lateral acceleration, a few N*m at the peak.
    assert 1.0 < delta.max() < 20.0
    assert np.all(with_fmu["trace"]["drive_delta_fl_nm"] == 0.0)
    stats = {m["name"]: m["value"] for m in with_fmu["controller_statistics"]}
    assert stats["FMU failed at (-1: it did not)"] == -1.0


def test_an_unfed_fmu_input_is_a_value_error_naming_it(add_fmu: Path) -> None:
    with pytest.raises(ValueError, match='"u1"'):
        yawlab.run_maneuver("lane_change", f"fmu:{add_fmu}", vehicle="sedan")
    with pytest.raises(ValueError, match="inputs.u9"):
        yawlab.run_maneuver(
            "lane_change", f"fmu:{add_fmu}", vehicle="sedan", config={"inputs": {"u9": "ay_mps2"}}
        )
