"""Synthetic rig records for the replay and calibration tests, made by the model from known parameters.

The string is examples/synthetic_rig/truth.toml (2,500 m off bottom, 20 m cells: a 150 s run takes
well under a second); the records carry the defects of docs/estimation.md (5 Hz jittered surface
channels logged 0.2 s late, 1 % torque noise, 0.5 RPM steps, a 1 Hz downhole bit speed).
"""

import dataclasses
from functools import cache
from pathlib import Path

import drillstring as ds
from drillstring.data.synthetic import Recording, rig_record

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "synthetic_rig"
MU_S, MU_D = "side_friction.static_coefficient", "side_friction.dynamic_coefficient"
DAMPING = "damping.viscous"
SURFACE_DELAY = 0.2
RPM = ds.metrics.rad_per_s(1.0)
STICK_BAND_TIMES = [0, 15, 60, 65, 95, 100, 130, 135, 450]
STICK_BAND_RPM = [0, 120, 120, 240, 240, 120, 120, 30, 30]


def truth_case(times, rpm, **parameters) -> ds.Case:
    """truth.toml with the top-drive programme ``times`` [s] -> ``rpm`` and parameters overridden."""
    case = ds.load_case(EXAMPLE / "truth.toml")
    params = dict(case.parameters)
    params.update(parameters)
    return dataclasses.replace(case, parameters=params, t_end=float(times[-1]), analysis_window=None,
                               inputs={"topdrive.speed_command": {"times": list(map(float, times)),
                                                                  "values": [r * RPM for r in rpm]}}).validate()


@cache
def record(kind: str, seed: int = 11):
    """``(truth case, RigData with the surface delay removed)`` of a named programme.

    ``plateaus``: start-up to 120 RPM, 120 and 160 RPM plateaus (steady rotation: no stick-slip);
    ``stick_slip``: start-up to 40 RPM (stick-slip, k_t = 0.05 1/s) for 200 s, then 120 RPM;
    ``stick_band``: the seeds' stick-band law (side_friction.model 1, k_t = 0.1 1/s): start-up to 120 RPM,
    steady plateaus at 240 and again 120 RPM, then 30 RPM, where the string sticks and slips (cycles of
    about 25 s), to 450 s.
    """
    if kind == "plateaus":
        case = truth_case([0, 15, 70, 75, 110], [0, 120, 120, 160, 160])
    elif kind == "stick_slip":
        case = truth_case([0, 10, 200, 205, 300], [0, 40, 40, 120, 120], **{DAMPING: 0.05})
    elif kind == "stick_band":
        case = truth_case(STICK_BAND_TIMES, STICK_BAND_RPM, **{"side_friction.model": 1})
    else:
        raise ValueError(kind)
    rig = rig_record(case.run(), Recording(gap=(60.0, 62.0)), seed=seed, source=kind)
    delays = {n: SURFACE_DELAY for n in ("topdrive.speed", "topdrive.torque", "hook.load")}
    return case, rig.shifted(delays)
