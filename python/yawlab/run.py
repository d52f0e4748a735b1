"""Whole maneuvers from Python: with a Rust controller by name, or a Python policy."""

from __future__ import annotations

from typing import Any, Callable, Dict, Optional, Union

import numpy as np

from . import _core

Policy = Callable[[np.ndarray], Any]


def run_maneuver(
    name: str,
    controller: Union[str, Policy] = "none",
    vehicle: str = "seed_car",
    *,
    config: Optional[Dict[str, Any]] = None,
    control_rate_hz: float = 100.0,
    dataframe: bool = False,
    **options: Any,
) -> Dict[str, Any]:
    """Run the catalogue maneuver ``name`` on ``vehicle`` (a preset or TOML file).

    ``controller`` is a Rust controller's name (``"none"``, ``"pid"``, ``"lqr"``,
    ``"mpc"``, or ``"fmu:PATH"``, a co-simulation FMU; its parameters in ``config``) run
    by the Rust loop, or a Python policy:
    a callable taking the observation of :class:`yawlab.envs.YawControlEnv` (float64, 11)
    and returning its action (4 values in [-1, 1]), called at ``control_rate_hz``.
    ``options`` are those of ``yawlab._core.Episode`` (``speed_kmh``, ``mu``, ``split_mu``,
    ``mirrored``, ``duration_s``, ``sensors``, ``seed``, and for the sine with dwell and the
    random steering ``amplitude_factor``). A policy with a ``base_controller`` attribute
    (a residual policy, e.g. a :class:`yawlab.policies.MlpPolicy` trained with one) has
    its action added to that Rust controller's command, unless ``base_controller`` is
    given among the options.

    Returns a dict: ``ending``, ``metrics`` (the maneuver's, as dicts with name, value, unit,
    criterion, passed), ``trace`` (channel name -> array, one value per plant step; a pandas
    DataFrame with ``dataframe=True``), ``simulated_s``; for a Rust controller also its
    ``controller_statistics`` (dicts as the metrics'; an FMU's ``FMU failed at``, -1 when it
    did not), ``realtime_factor`` and ``controller_calls``. A controller's ``config`` is a
    dict of numbers, bools and strings; a dict inside it is a TOML table (the MPC's
    ``fallback_pid``, an FMU's ``inputs`` and ``outputs`` mapping).
    """
    if isinstance(controller, str):
        if options.get("base_controller") is not None:
            raise ValueError("base_controller is for a Python policy; a Rust controller runs alone")
        options.pop("base_controller", None)
        out = dict(_core.run_maneuver(name, controller, vehicle, config=config, **options))
    else:
        if config is not None:
            raise ValueError("config is for Rust controllers; a Python policy takes none")
        options.setdefault("base_controller", getattr(controller, "base_controller", None))
        episode = _core.Episode(name, vehicle, control_rate_hz=control_rate_hz, **options)
        while not episode.done:
            action = np.asarray(controller(episode.observation()), dtype=np.float64)
            episode.step(np.clip(action, -1.0, 1.0))
        out = {
            "ending": episode.ending,
            "metrics": episode.report(),
            "trace": episode.trace(),
            "simulated_s": episode.time_s,
        }
    if dataframe:
        import pandas as pd

        out["trace"] = pd.DataFrame(out["trace"])
    return out
