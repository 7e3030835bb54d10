"""Compatibility information of the FMUs, in the layout of the FMI cross-check (whose successor the FMI
community asks exporting tools for): for every model and FMI version a folder

    <DIR>/<2.0|3.0>/cs/<platform>/drillstring/<version>/<Model>/
        <Model>.fmu        the exported FMU (every platform this installation has, and the sources)
        <Model>_in.csv     the inputs over time (models with inputs)
        <Model>_ref.csv    the reference result: at most 10 outputs, from fmpy on this machine
        <Model>_ref.opt    StartTime, StopTime, StepSize (communication step), RelTol
        ReadMe.md          what the run is and how it was made

The run uses the FMU's default parameters (the cross-check sets none) and smooth inputs: a start-up from
rest, free of any limit cycle whose phase would drift between importers. ``<platform>`` is this machine's
(linux64 / x86_64-linux); the same FMU holds the other platforms' binaries, listed in the ReadMe.
``drillstring fmu compat --out DIR`` writes it; needs fmpy (``pip install drillstring[cosim]``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable, Dict, List, Union

from . import fmu

STOP_TIME = 10.0
STEP_SIZE = 0.01
REL_TOL = 1e-4
MAX_OUTPUTS = 10


def _ramp(t0: float, t1: float, v0: float, v1: float) -> Callable[[float], float]:
    """A signal from v0 to v1 between t0 and t1, smooth (half a cosine), constant outside."""
    import math

    def signal(t: float) -> float:
        if t <= t0:
            return v0
        if t >= t1:
            return v1
        return v0 + (v1 - v0) * 0.5 * (1.0 - math.cos(math.pi * (t - t0) / (t1 - t0)))

    return signal


# Inputs of the known models' runs; an input not named here (and any model not named here, such as a new
# one) is held at its start value.
SCENARIOS: Dict[str, Dict[str, Callable[[float], float]]] = {
    # Motor torque raised smoothly to 2 kN.m: the string spins up from rest (top drive in torque mode).
    "DrillString": {"topdrive.motor_torque": _ramp(0.5, 3.0, 0.0, 2000.0)},
    # The controller's loop opened: the set point raised to 10 rad/s, the measured speed following later.
    "TopDriveController": {"setpoint.speed": _ramp(0.5, 2.0, 0.0, 10.0),
                           "measured.speed": _ramp(1.0, 4.0, 0.0, 10.0)},
    # The measured bit speed raised to 10 rad/s: the weight on bit follows the law.
    "WobController": {"measured.bit_speed": _ramp(0.5, 3.0, 0.0, 10.0)},
    # A WOB set point of 50 kN while the measured hook load falls from its off-bottom value (taken at the
    # first sample) by 40 kN: the block velocity rises under its rate limit, then eases off.
    "AutoDriller": {"setpoint.weight_on_bit": _ramp(0.5, 3.0, 0.0, 5.0e4),
                    "measured.hook_load": _ramp(1.0, 6.0, 1.0e6, 9.6e5)},
}


def _platform_folder(fmi_version: int) -> str:
    import platform as _platform

    arm = _platform.machine().lower() in {"aarch64", "arm64"}
    if fmi_version == 2:
        return "linux64"
    return "aarch64-linux" if arm else "x86_64-linux"


def write_model_folder(out: Union[str, os.PathLike[str]], model: str, fmi_version: int) -> Path:
    """Write the compatibility folder of one model and FMI version below ``out``; returns the folder."""
    import numpy as np
    from fmpy import read_model_description, simulate_fmu
    from fmpy.util import write_csv

    from . import __version__

    folder = (Path(out) / f"{fmi_version}.0" / "cs" / _platform_folder(fmi_version) / "drillstring" / __version__
              / model)
    folder.mkdir(parents=True, exist_ok=True)
    fmu_path = fmu.export(folder / f"{model}.fmu", fmi_version=fmi_version, model=model)
    md = read_model_description(str(fmu_path))
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type in ("Real", "Float64")]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"
               and v.type in ("Real", "Float64")][:MAX_OUTPUTS]
    times = np.round(np.arange(0.0, STOP_TIME + 0.5 * STEP_SIZE, STEP_SIZE), 12)
    signal_in = None
    if inputs:
        scenario = SCENARIOS.get(model, {})
        dtype = [("time", np.float64)] + [(v.name, np.float64) for v in inputs]
        signal_in = np.zeros(len(times), dtype=dtype)
        signal_in["time"] = times
        for v in inputs:
            f = scenario.get(v.name)
            start = float(v.start) if v.start is not None else 0.0
            signal_in[v.name] = [f(t) for t in times] if f else start
        write_csv(folder / f"{model}_in.csv", signal_in)
    result = simulate_fmu(str(fmu_path), start_time=0.0, stop_time=STOP_TIME, step_size=STEP_SIZE,
                          output_interval=STEP_SIZE, input=signal_in, output=outputs)
    write_csv(folder / f"{model}_ref.csv", result)
    (folder / f"{model}_ref.opt").write_text(
        f"StartTime,0.0\nStopTime,{STOP_TIME}\nStepSize,{STEP_SIZE}\nRelTol,{REL_TOL}\n")
    inside = ", ".join(fmu.platforms_in(fmu_path))
    (folder / "ReadMe.md").write_text(
        f"# {model} (FMI {fmi_version}.0 Co-Simulation), drillstring {__version__}\n\n"
        f"{md.description}\n\n"
        f"The FMU holds: {inside} (binaries/ and sources/; documentation/index.html lists every variable).\n\n"
        f"Reference run: default parameters, start 0 s, stop {STOP_TIME} s, communication step {STEP_SIZE} s"
        f"{', inputs from ' + model + '_in.csv (smooth ramps, then constant)' if inputs else ''}; "
        f"the reference is fmpy's result on this machine ({model}_ref.csv: time and {len(outputs)} outputs).\n"
        "Made by `drillstring fmu compat`; license MIT.\n")
    return folder


def write_compatibility_information(out: Union[str, os.PathLike[str]]) -> List[Path]:
    """Write the folders of every model and FMI version this installation ships; returns them."""
    try:
        import fmpy  # noqa: F401
    except ImportError as e:
        raise ValueError("drillstring fmu compat needs fmpy: pip install fmpy (or drillstring[cosim])") from e
    return [write_model_folder(out, model, version) for model, version in fmu.available()]


__all__ = ["MAX_OUTPUTS", "SCENARIOS", "STEP_SIZE", "STOP_TIME", "write_compatibility_information",
           "write_model_folder"]
