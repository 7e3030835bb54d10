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

Platforms: every FMU holds the binaries this installation was built with (x86-64 Linux always; x86-64
Windows and ARM Linux when their cross compilers were installed at ``pip install`` time) and the sources
(``sources/``, for any other platform). ``export(..., platforms=["x86_64-linux"])`` writes fewer;
:func:`shipped_platforms` lists what is there.

More models over the same glue: ``model="TopDriveController"`` (the top-drive controllers of
:mod:`drillstring.controllers`) and ``model="WobController"`` (the WOB law of seed 002,
``W = wob.gain·|measured.bit_speed| + wob.floor``, :class:`drillstring.reduced.WOBLaw`; see
docs/controllers.md); :func:`wob_start_values` gives the start values that make it a given ``WOBLaw``;
``model="AutoDriller"`` (the hoist controller of :class:`drillstring.controllers.AutoDriller`, whose
``fmu_start_values()`` are its start values).
"""

from __future__ import annotations

import os
import re
import shutil
import zipfile
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

from .atomic import write_atomically

# Models shipped as FMUs: the string, the top-drive controllers (drillstring.controllers) and the WOB law
# of seed 002 (drillstring.reduced.WOBLaw) and the autodriller (drillstring.controllers.AutoDriller).
MODELS: Tuple[str, ...] = ("DrillString", "TopDriveController", "WobController", "AutoDriller")
FMI_VERSIONS: Tuple[int, ...] = (2, 3)

_DATA_DIR = Path(__file__).resolve().parent / "fmu_data"

# What an FMU can hold, by FMI 3's platform names, and "sources" (the source FMU part).
PLATFORMS: Tuple[str, ...] = ("x86_64-linux", "x86_64-windows", "aarch64-linux", "sources")
# Other names accepted for them (FMI 2's folder names and common spellings).
PLATFORM_ALIASES: Dict[str, str] = {
    "linux64": "x86_64-linux", "win64": "x86_64-windows", "windows": "x86_64-windows",
    "aarch64": "aarch64-linux", "arm64": "aarch64-linux", "arm64-linux": "aarch64-linux",
    "source": "sources", "c-code": "sources",
}
# What a platform's binary needs at build time, for the message when it is missing.
_CROSS_COMPILERS: Dict[str, str] = {
    "x86_64-windows": "the mingw-w64 cross compiler (Debian/Ubuntu: apt-get install g++-mingw-w64-x86-64)",
    "aarch64-linux": "the ARM cross compiler (Debian/Ubuntu: apt-get install g++-aarch64-linux-gnu)",
    "x86_64-linux": "an x86-64 Linux build of drillstring (pip install on an x86-64 Linux machine)",
}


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


def _binary_platform(data: bytes) -> Optional[str]:
    """The platform of a shared library, from its header: ELF (x86-64 or aarch64) or PE (x86-64)."""
    if data[:4] == b"\x7fELF" and len(data) > 20:
        machine = int.from_bytes(data[18:20], "little")
        return {62: "x86_64-linux", 183: "aarch64-linux"}.get(machine)
    if data[:2] == b"MZ" and len(data) > 0x40:
        pe = int.from_bytes(data[0x3C:0x40], "little")
        if data[pe:pe + 4] == b"PE\0\0" and int.from_bytes(data[pe + 4:pe + 6], "little") == 0x8664:
            return "x86_64-windows"
    return None


def _contents(source: Path) -> Tuple[Dict[str, bytes], Dict[str, str]]:
    """The files of an FMU and the platform of each binary in it (name -> platform)."""
    with zipfile.ZipFile(source) as z:
        files = {name: z.read(name) for name in z.namelist() if not name.endswith("/")}
    binaries = {}
    for name, data in files.items():
        if name.startswith("binaries/"):
            platform = _binary_platform(data)
            if platform is not None:
                binaries[name] = platform
    return files, binaries


def platforms_in(fmu_path: Union[str, os.PathLike]) -> List[str]:
    """The platforms an FMU file holds (of :data:`PLATFORMS`), "sources" included when present."""
    files, binaries = _contents(Path(fmu_path))
    found = set(binaries.values())
    if any(name.startswith("sources/") for name in files):
        found.add("sources")
    return [p for p in PLATFORMS if p in found]


def shipped_platforms(fmi_version: int = 2, model: str = "DrillString") -> List[str]:
    """The platforms the packaged FMU holds: what :func:`export` can write by default."""
    return platforms_in(packaged_fmu(fmi_version, model))


def normalise_platforms(names: Union[str, Iterable[str]]) -> List[str]:
    """Platform names as :data:`PLATFORMS` spells them; a comma-separated string is split. ValueError for
    an unknown name."""
    items = names.split(",") if isinstance(names, str) else list(names)
    out: List[str] = []
    for item in items:
        if not isinstance(item, str):
            raise ValueError(f"platforms: names are strings, got {item!r}")
        key = item.strip()
        key = PLATFORM_ALIASES.get(key.lower(), key)
        if key not in PLATFORMS:
            raise ValueError(f"platforms: unknown platform {item!r} (known: {', '.join(PLATFORMS)}; also "
                             f"{', '.join(sorted(PLATFORM_ALIASES))})")
        if key not in out:
            out.append(key)
    if not out:
        raise ValueError("platforms: give at least one platform")
    return out


def _without_source_files(model_description: bytes) -> bytes:
    """An FMI 2 modelDescription.xml without its <SourceFiles> (for an FMU without sources/)."""
    text = model_description.decode("utf-8")
    text, n = re.subn(r"(<CoSimulation\b[^>]*?)>\s*<SourceFiles>.*?</SourceFiles>\s*</CoSimulation>",
                      r"\1/>", text, flags=re.S)
    return text.encode("utf-8") if n else model_description


def _repack(files: Dict[str, bytes], binaries: Dict[str, str], wanted: List[str], fmi_version: int) -> bytes:
    """The FMU with only the wanted platforms. FMI 2 has no ARM folder: FMPy and OpenModelica load
    binaries/linux64 on any 64-bit Linux, so the ARM binary goes there when x86-64 Linux is left out,
    else into binaries/aarch64-linux (FMI 3's name)."""
    import io

    out: Dict[str, bytes] = {}
    for name, data in files.items():
        if name in binaries:
            platform = binaries[name]
            if platform not in wanted:
                continue
            if fmi_version == 2 and platform == "aarch64-linux":
                folder = "aarch64-linux" if "x86_64-linux" in wanted else "linux64"
                name = f"binaries/{folder}/{name.rsplit('/', 1)[1]}"
            out[name] = data
        elif name.startswith("sources/"):
            if "sources" in wanted:
                out[name] = data
        else:
            out[name] = data
    if fmi_version == 2 and "sources" not in wanted:
        out["modelDescription.xml"] = _without_source_files(out["modelDescription.xml"])
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for name in sorted(out):
            info = zipfile.ZipInfo(name, (2024, 1, 1, 0, 0, 0))
            info.external_attr = 0o100644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, out[name])
    return buffer.getvalue()


def export(path: Union[str, os.PathLike], fmi_version: int = 2, model: str = "DrillString",
           *, platforms: Optional[Union[str, Iterable[str]]] = None, overwrite: bool = True) -> Path:
    """Write the FMU to ``path`` and return the path written.

    ``path`` is a file name (``DrillString.fmu``) or an existing directory (the file is then
    ``<dir>/<model>.fmu``); missing parent directories are created. ``fmi_version`` is 2 (FMI 2.0
    Co-Simulation) or 3 (FMI 3.0 Co-Simulation).

    ``platforms``: which binaries go in, of :data:`PLATFORMS` (``"x86_64-linux"``, ``"x86_64-windows"``,
    ``"aarch64-linux"``, ``"sources"``; FMI 2's ``"linux64"``, ``"win64"`` also do), a list or a
    comma-separated string. ``None`` (the default): everything this installation has (:func:`shipped_platforms`),
    the sources included. A platform this installation was built without is a ValueError saying what to
    install. The file gets the usual permissions of a new file (umask).
    """
    source = packaged_fmu(fmi_version, model)
    version = _check(fmi_version, model)
    target = Path(path)
    if target.is_dir():
        target = target / f"{model}.fmu"
    if target.exists() and not overwrite:
        raise FileExistsError(f"{target} exists (pass overwrite=True to replace it)")
    if platforms is None:
        return write_atomically(target, lambda tmp: shutil.copyfile(source, tmp))
    wanted = normalise_platforms(platforms)
    files, binaries = _contents(source)
    have = set(binaries.values()) | ({"sources"} if any(n.startswith("sources/") for n in files) else set())
    missing = [p for p in wanted if p not in have]
    if missing:
        needs = "; ".join(f"{p} needs {_CROSS_COMPILERS.get(p, 'a build with its sources')}" for p in missing)
        raise ValueError(
            f"platforms: this installation of drillstring has no {', '.join(missing)} binary of {model} "
            f"(it has: {', '.join(p for p in PLATFORMS if p in have)}). {needs}; then reinstall drillstring "
            f"(pip install .), whose build cross-compiles every platform whose compiler it finds. Or compile "
            f"the exported FMU's sources/ on that platform.")
    data = _repack(files, binaries, wanted, version)
    return write_atomically(target, lambda tmp: Path(tmp).write_bytes(data))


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


__all__ = ["FMI_VERSIONS", "MODELS", "PLATFORMS", "PLATFORM_ALIASES", "available", "export", "model_description",
           "normalise_platforms", "packaged_fmu", "platforms_in", "shipped_platforms", "wob_start_values"]
