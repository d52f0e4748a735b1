"""Type stubs of the native module (crates/py)."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class YawlabError(Exception): ...
class TireFileError(YawlabError): ...
class VehicleFileError(YawlabError): ...

class Vehicle:
    @staticmethod
    def load(spec: str) -> Vehicle: ...
    @staticmethod
    def presets() -> List[str]: ...
    def params_json(self) -> str: ...
    @property
    def static_loads_n(self) -> Tuple[float, float, float, float]: ...
    @property
    def wheel_positions_m(self) -> Tuple[Tuple[float, float], ...]: ...
    def tire(self, corner: int) -> Tire: ...

class Tire:
    @staticmethod
    def from_tir(path: str) -> Tire: ...
    @property
    def model(self) -> str: ...
    @property
    def nominal_load_n(self) -> float: ...
    @property
    def unloaded_radius_m(self) -> float: ...
    def mounted_on(self, side: str) -> Tire: ...
    def evaluate_arrays(
        self,
        fz: npt.NDArray[np.float64],
        kappa: npt.NDArray[np.float64],
        alpha: npt.NDArray[np.float64],
        gamma: npt.NDArray[np.float64],
        vx: npt.NDArray[np.float64],
        mu: npt.NDArray[np.float64],
        combined: bool,
    ) -> Dict[str, npt.NDArray[np.float64]]: ...

OBSERVATION: List[str]

class Episode:
    def __init__(
        self,
        maneuver: str,
        vehicle: str = "seed_car",
        *,
        speed_kmh: Optional[float] = None,
        mu: Optional[float] = None,
        split_mu: Optional[Tuple[float, float]] = None,
        mirrored: bool = False,
        duration_s: Optional[float] = None,
        sensors: str = "production",
        seed: int = 0,
        control_rate_hz: float = 100.0,
        amplitude_factor: Optional[float] = None,
        record_every: int = 1,
        track_cones: bool = False,
        base_controller: Optional[str] = None,
    ) -> None: ...
    def observation(self) -> npt.NDArray[np.float64]: ...
    def truth(self) -> Dict[str, float]: ...
    def step(self, action: npt.NDArray[np.float64]) -> None: ...
    def steer(self, steering_wheel_angle_rad: float, rate_limit_radps: float) -> None: ...
    @property
    def cones_hit(self) -> Optional[int]: ...
    def path_view(self, distances_m: List[float]) -> npt.NDArray[np.float64]: ...
    @property
    def done(self) -> bool: ...
    @property
    def ending(self) -> Optional[str]: ...
    @property
    def time_s(self) -> float: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def ideal_sensors(self) -> bool: ...
    def report(self) -> List[Dict[str, Any]]: ...
    def trace(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    def course(self) -> Dict[str, Any]: ...

def run_maneuver(
    maneuver: str,
    controller: str = "none",
    vehicle: str = "seed_car",
    *,
    config: Optional[Dict[str, Any]] = None,
    speed_kmh: Optional[float] = None,
    mu: Optional[float] = None,
    split_mu: Optional[Tuple[float, float]] = None,
    mirrored: bool = False,
    duration_s: Optional[float] = None,
    sensors: str = "production",
    seed: int = 0,
    amplitude_factor: Optional[float] = None,
) -> Dict[str, Any]: ...

class EpisodeBatch:
    def __init__(
        self,
        n: int,
        vehicle: str = "seed_car",
        *,
        sensors: str = "production",
        control_rate_hz: float = 100.0,
        threads: int = 0,
        record_every: int = 0,
        base_controller: Optional[str] = None,
    ) -> None: ...
    def __len__(self) -> int: ...
    def reset(
        self,
        i: int,
        maneuver: str,
        speed_kmh: float,
        mu: float,
        seed: int,
        amplitude_factor: Optional[float] = None,
        mirrored: bool = False,
        split_mu: Optional[Tuple[float, float]] = None,
    ) -> None: ...
    def step(
        self, actions: npt.NDArray[np.float64], step: Optional[List[bool]] = None
    ) -> npt.NDArray[np.float64]: ...
    def packed(self) -> npt.NDArray[np.float64]: ...
    def report(self, i: int) -> List[Dict[str, Any]]: ...

def bench(
    controllers: Dict[str, Any],
    *,
    maneuvers: Optional[List[str]] = None,
    vehicles: Optional[List[str]] = None,
    roads: Optional[List[str]] = None,
    speeds: Optional[List[str]] = None,
    out: str = "report",
    jobs: int = 0,
    baseline: Optional[str] = None,
    quick: bool = False,
    control_rate_hz: float = 100.0,
    samples: Optional[int] = None,
    seed: int = 0,
) -> Dict[str, Any]: ...

def bench_plan(
    controllers: Dict[str, Any],
    *,
    maneuvers: Optional[List[str]] = None,
    vehicles: Optional[List[str]] = None,
    roads: Optional[List[str]] = None,
    speeds: Optional[List[str]] = None,
    quick: bool = False,
    samples: Optional[int] = None,
    seed: int = 0,
) -> Tuple[str, int]: ...
def bench_run_cells(grid: str, indices: List[int], out: Optional[str], first_pass: bool) -> str: ...
def bench_error_cells(grid: str, indices: List[int], message: str) -> str: ...
def bench_plotted_again(grid: str, outputs: List[str]) -> List[int]: ...
def bench_report(
    grid: str,
    outputs: List[str],
    out: str,
    baseline: Optional[str],
    wall_s: float,
    jobs: int,
) -> Dict[str, Any]: ...
