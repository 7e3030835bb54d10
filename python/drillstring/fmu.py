"""The DrillString FMU: FMI 2.0 and FMI 3.0 Co-Simulation, built with the package and shipped inside it.

The FMUs wrap the same C++ core as ``drillstring.simulate`` (same variable names, units and physics); they
are self-contained (no Python, no dependency beyond the C/C++ runtime of the platform) and can be used
in fmpy, the Open Simulation Platform (libcosim) or any other FMI importer::

    import drillstring.fmu
    path = drillstring.fmu.export("DrillString.fmu", fmi_version=2)

    import fmpy
    res = fmpy.simulate_fmu(str(path), stop_time=20.0, output_interval=0.01,
                            start_values={"topdrive.mode": 1, "topdrive.speed_command": 10.0})

or from the command line: ``drillstring fmu export --fmi-version 2 --output DrillString.fmu``.
See docs/fmu.md for the variables, the time semantics, the state and the case-file parameter.

More models over the same glue: ``model="TopDriveController"`` (the top-drive controllers of
:mod:`drillstring.controllers`) and ``model="WobController"`` (the WOB law of seed 002,
``W = wob.gain·|measured.bit_speed| + wob.floor``, :class:`drillstring.reduced.WOBLaw`; see
docs/controllers.md); :func:`wob_start_values` gives the start values that make it a given ``WOBLaw``;
``model="AutoDriller"`` (the hoist controller of :class:`drillstring.controllers.AutoDriller`, whose
``fmu_start_values()`` are its start values).
"""

from __future__ import annotations

import os
import shutil
import zipfile
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

from .atomic import write_atomically

# Models shipped as FMUs: the string, the top-drive controllers (drillstring.controllers) and the WOB law
# of seed 002 (drillstring.reduced.WOBLaw) and the autodriller (drillstring.controllers.AutoDriller).
MODELS: Tuple[str, ...] = ("DrillString", "TopDriveController", "WobController", "AutoDriller")
FMI_VERSIONS: Tuple[int, ...] = (2, 3)

_DATA_DIR = Path(__file__).resolve().parent / "fmu_data"


def _check(fmi_version: Any, model: str) -> int:
    try:
        version = int(fmi_version)
    except (TypeError, ValueError):
        version = None
    if version not in FMI_VERSIONS or isinstance(fmi_version, bool):
        raise ValueError(f"fmi_version must be 2 or 3, got {fmi_version!r}")
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r} (available: {', '.join(MODELS)})")
    return version


def packaged_fmu(fmi_version: int = 2, model: str = "DrillString") -> Path:
    """The path of the FMU file inside the installed package (read-only; use :func:`export` to copy it)."""
    version = _check(fmi_version, model)
    path = _DATA_DIR / f"{model}-fmi{version}.fmu"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} is missing: this installation of drillstring was built without its FMUs "
            "(reinstall with `pip install .`; the build needs fmpy for the FMI headers)")
    return path


def available() -> List[Tuple[str, int]]:
    """(model, fmi_version) of every FMU shipped in this installation."""
    return [(m, v) for m in MODELS for v in FMI_VERSIONS if (_DATA_DIR / f"{m}-fmi{v}.fmu").is_file()]


def export(path: Union[str, os.PathLike], fmi_version: int = 2, model: str = "DrillString",
           *, overwrite: bool = True) -> Path:
    """Write the FMU to ``path`` and return the path written.

    ``path`` is a file name (``DrillString.fmu``) or an existing directory (the file is then
    ``<dir>/<model>.fmu``); missing parent directories are created. ``fmi_version`` is 2 (FMI 2.0
    Co-Simulation, binaries/linux64) or 3 (FMI 3.0 Co-Simulation, binaries/x86_64-linux).
    """
    source = packaged_fmu(fmi_version, model)
    target = Path(path)
    if target.is_dir():
        target = target / f"{model}.fmu"
    if target.exists() and not overwrite:
        raise FileExistsError(f"{target} exists (pass overwrite=True to replace it)")
    return write_atomically(target, lambda tmp: shutil.copyfile(source, tmp))


def wob_start_values(law: Any = None, *, gain: Optional[float] = None, floor: Optional[float] = None,
                     period: Optional[float] = None) -> Dict[str, float]:
    """Start values of the WobController FMU: ``{"wob.gain": ..., "wob.floor": ..., "wob.period": ...}``.

    From a :class:`drillstring.reduced.WOBLaw` (anything with ``gain``, ``floor``, ``period``)
    and/or the keywords (which override it); values are checked against the FMU's table (``ValueError``
    naming the parameter and its range), names not given are left out (the FMU's defaults apply).
    """
    from . import _core

    values: Dict[str, float] = {}
    if law is not None:
        for key in ("gain", "floor", "period"):
            if not hasattr(law, key):
                raise ValueError(f"law: needs gain, floor and period (a WOBLaw), got {type(law).__name__}")
            values[f"wob.{key}"] = getattr(law, key)
    for key, value in (("gain", gain), ("floor", floor), ("period", period)):
        if value is not None:
            values[f"wob.{key}"] = value
    checked = _core.WobLaw(values).parameters()  # the core's range checks, naming the parameter
    return {k: float(checked[k]) for k in values}


def model_description(fmi_version: int = 2, model: str = "DrillString") -> str:
    """The modelDescription.xml of the packaged FMU, as text."""
    with zipfile.ZipFile(packaged_fmu(fmi_version, model)) as z:
        return z.read("modelDescription.xml").decode("utf-8")


__all__ = ["FMI_VERSIONS", "MODELS", "available", "export", "model_description", "packaged_fmu", "wob_start_values"]
