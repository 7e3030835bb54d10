"""Replay and offline calibration against measured rig records (docs/estimation.md).

>>> import drillstring as ds
>>> case = ds.load_case("examples/synthetic_rig/case.toml")                             # doctest: +SKIP
>>> rig = ds.data.load("examples/synthetic_rig/record.csv")                              # doctest: +SKIP
>>> ds.replay(case, rig, drive="topdrive.speed", compare="topdrive.torque").summary()   # doctest: +SKIP
>>> fit = ds.calibrate(case, rig, fit=["side_friction.dynamic_coefficient"], window=(0, 120))  # doctest: +SKIP
"""

from . import features
from .calibrate import CalibrationResult, FitParameter, calibrate, fit_parameters
from .replay import Comparison, ReplayResult, replay

__all__ = ["CalibrationResult", "Comparison", "FitParameter", "ReplayResult", "calibrate", "features",
           "fit_parameters", "replay"]
