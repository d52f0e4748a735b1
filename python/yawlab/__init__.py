"""yawlab: tire models, a four-wheel vehicle and standard maneuvers, stepping in Rust.

- :class:`Tire`: a ``.tir`` property file's model (PAC89, PAC2002, MF 5.2 / 6.1 / 6.2),
  evaluated over numpy arrays with broadcasting.
- ``gymnasium.make("yawlab/YawControl-v0")`` (:class:`yawlab.envs.YawControlEnv`): keep a
  car a driver steers through a maneuver on its yaw-rate reference with per-wheel torques;
  ``"yawlab/YawControl-v1"`` (:class:`yawlab.envs.YawControlEnvV1`): mirrored episodes and
  a reward on what FMVSS 126 judges, stability and lateral response.
- ``gymnasium.make("yawlab/LaneChange-v0")`` (:class:`yawlab.lane_change.LaneChangeEnv`):
  drive the ISO 3888-1 lane change, steering and per-wheel torques, without hitting a cone.
- :mod:`yawlab.sb3`: Stable-Baselines3's ``VecEnv`` over the native vector env (imports
  Stable-Baselines3, which the rest of yawlab does not).
- :class:`Vehicle`: the presets and TOML vehicle files, their parameters and tires.
- :func:`run_maneuver`: a whole catalogue maneuver with a Rust controller by name or a
  Python policy; its metrics and trace.
- :func:`bench`: every controller (Rust ones by name, Python policies) on every maneuver
  under each condition, as the ``bench`` command's report.
- :class:`YawlabError` and its subclasses :class:`TireFileError`,
  :class:`VehicleFileError`: what goes wrong with yawlab's inputs.

Units are SI, axes ISO 8855 / ISO-W (x forward, y left, z up), angles in radians.
"""

from __future__ import annotations

import gymnasium

from ._core import TireFileError, VehicleFileError, YawlabError, __version__
from .bench import bench
from .run import run_maneuver
from .tire import Tire
from .vehicle import Vehicle

__all__ = [
    "Tire",
    "Vehicle",
    "TireFileError",
    "VehicleFileError",
    "YawlabError",
    "__version__",
    "bench",
    "run_maneuver",
]

gymnasium.register(
    id="yawlab/YawControl-v0",
    entry_point="yawlab.envs:YawControlEnv",
    vector_entry_point="yawlab.envs:YawControlVectorEnv",
)
gymnasium.register(
    id="yawlab/YawControl-v1",
    entry_point="yawlab.envs:YawControlEnvV1",
    vector_entry_point="yawlab.envs:YawControlVectorEnvV1",
)
gymnasium.register(id="yawlab/LaneChange-v0", entry_point="yawlab.lane_change:LaneChangeEnv")
