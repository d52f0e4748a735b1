"""Type stubs of the native module (crates/py)."""

from typing import Dict

import numpy as np
import numpy.typing as npt

__version__: str

class YawlabError(Exception): ...
class TireFileError(YawlabError): ...
class VehicleFileError(YawlabError): ...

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
