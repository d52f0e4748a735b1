"""Tire models from property files, evaluated over numpy arrays."""

from __future__ import annotations

import os
from typing import Dict, Union

import numpy as np
import numpy.typing as npt

from . import _core

ArrayLike = Union[float, npt.ArrayLike]


class Tire:
    """A tire model built from a ``.tir`` property file.

    The model keeps its file's conventions inside and speaks ISO-W outside: load ``fz`` in N,
    longitudinal slip ``kappa`` (dimensionless), slip angle ``alpha`` and camber ``gamma`` in
    rad, wheel-centre speed ``vx`` in m/s, road friction multiplier ``mu``.
    """

    __slots__ = ("_inner",)

    def __init__(self, inner: _core.Tire) -> None:
        self._inner = inner

    @classmethod
    def from_tir(cls, path: Union[str, os.PathLike]) -> "Tire":
        """Read a property file; raises :class:`yawlab.TireFileError` naming the file, line,
        key and value of what is wrong."""
        return cls(_core.Tire.from_tir(os.fspath(path)))

    @property
    def model(self) -> str:
        """The model's name, e.g. ``"PAC89"`` or ``"MF 6.1"``."""
        return self._inner.model

    @property
    def nominal_load_n(self) -> float:
        """Nominal load FNOMIN, N."""
        return self._inner.nominal_load_n

    @property
    def unloaded_radius_m(self) -> float:
        """Unloaded radius, m."""
        return self._inner.unloaded_radius_m

    def mounted_on(self, side: str) -> "Tire":
        """The same tire mounted on ``"left"`` or ``"right"`` (mirrored when the file was
        measured on the other side)."""
        return Tire(self._inner.mounted_on(side))

    def evaluate(
        self,
        fz: ArrayLike,
        kappa: ArrayLike,
        alpha: ArrayLike,
        gamma: ArrayLike = 0.0,
        vx: ArrayLike = 20.0,
        mu: ArrayLike = 1.0,
        combined: bool = True,
    ) -> Dict[str, np.ndarray]:
        """Forces and moments at the inputs, broadcast against each other as numpy does.

        Returns a dict of float64 arrays of the broadcast shape: ``fx_n``, ``fy_n``,
        ``fz_n`` (N) and ``mx_nm``, ``my_nm``, ``mz_nm`` (N*m). ``combined=False`` gives
        pure slip. Raises ``ValueError`` for inputs that do not broadcast or are not finite.
        """
        arrays = np.broadcast_arrays(
            *(np.asarray(a, dtype=np.float64) for a in (fz, kappa, alpha, gamma, vx, mu))
        )
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(a.reshape(-1)) for a in arrays]
        out = self._inner.evaluate_arrays(*flat, bool(combined))
        return {name: values.reshape(shape) for name, values in out.items()}

    def __repr__(self) -> str:
        return f"Tire(model={self.model!r}, nominal_load_n={self.nominal_load_n})"
