"""Rig data in: measured time series from CSV files and LAS 2.0 logs, in SI, channel by channel.

>>> import drillstring as ds
>>> rig = ds.data.load_csv("rig.csv", columns={"SRPM": "topdrive.speed", "STOR": "topdrive.torque"})  # doctest: +SKIP
>>> rig["topdrive.torque"].time, rig["topdrive.torque"].values, rig.issues                        # doctest: +SKIP
>>> aligned = rig.resample(0.2, "zoh")                                                              # doctest: +SKIP

Every channel keeps its own time stamps; :meth:`RigData.resample` aligns them on demand (docs/estimation.md).
"""

from .loading import DataError, load, load_csv, load_las, split_header
from .rigdata import METHODS, Channel, Resampled, RigData, channel_from_samples
from .synthetic import Recording, rig_record, write_rig_csv
from .units import pint_expression, to_si

__all__ = ["Channel", "DataError", "METHODS", "Resampled", "RigData", "channel_from_samples", "load", "load_csv",
           "load_las", "pint_expression", "Recording", "rig_record", "split_header", "to_si", "write_rig_csv"]
