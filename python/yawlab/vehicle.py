"""Vehicles: the presets and TOML vehicle files, their parameters and tires."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Tuple, Union

from . import _core
from .tire import Tire


class Vehicle:
    """A vehicle: parameters (SI units, ISO 8855 axes) and its four tires."""

    __slots__ = ("_inner",)

    def __init__(self, inner: _core.Vehicle) -> None:
        self._inner = inner

    @classmethod
    def preset(cls, name: str) -> "Vehicle":
        """A preset by name (:meth:`presets` lists them); raises
        :class:`yawlab.VehicleFileError` for an unknown one."""
        return cls(_core.Vehicle.load(name))

    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "Vehicle":
        """A vehicle file; raises :class:`yawlab.VehicleFileError` naming what is wrong."""
        return cls(_core.Vehicle.load(os.fspath(path)))

    @staticmethod
    def presets() -> List[str]:
        """The preset names."""
        return list(_core.Vehicle.presets())

    @property
    def params(self) -> Dict[str, Any]:
        """The parameters, as the vehicle file's tables and keys (a new dict)."""
        return json.loads(self._inner.params_json())

    @property
    def static_loads_n(self) -> Tuple[float, float, float, float]:
        """Static normal loads on a flat road at rest, N (FL, FR, RL, RR)."""
        return tuple(self._inner.static_loads_n)

    @property
    def wheel_positions_m(self) -> Tuple[Tuple[float, float], ...]:
        """Wheel positions relative to the CG, (x, y) in m (FL, FR, RL, RR)."""
        return tuple(tuple(p) for p in self._inner.wheel_positions_m)

    def tire(self, corner: int) -> Tire:
        """The tire of corner 0 (FL), 1 (FR), 2 (RL) or 3 (RR), mounted on its side."""
        return Tire(self._inner.tire(corner))

    def __repr__(self) -> str:
        return repr(self._inner)
