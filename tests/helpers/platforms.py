"""Shared helpers of the tests of the FMUs' platforms (tests/fmu/test_platforms*.py): the tools each
platform's test needs (missing: a skip on a developer's machine, a failure in CI, where
tests/install_toolchains.sh installs them), our C master (tests/fmu/platform_master.c) built for every
platform, and one run of a binary through it."""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
MASTER_SOURCE = HERE.parent / "fmu" / "platform_master.c"

# What each platform's tests need, and the Debian package that brings it (tests/install_toolchains.sh).
TOOLS = {
    "x86_64-w64-mingw32-gcc": "g++-mingw-w64-x86-64",
    "x86_64-w64-mingw32-objdump": "binutils-mingw-w64-x86-64",
    "aarch64-linux-gnu-gcc": "g++-aarch64-linux-gnu",
    "wine": "wine64",
    "qemu-aarch64": "qemu-user",
    "objdump": "binutils",
    "cc": "gcc",
}
ARM_SYSROOT = Path("/usr/aarch64-linux-gnu")


def require(tool: str) -> str:
    """The path of ``tool``; missing: a skip naming the package, which fails under CI like every skip
    (tests/helpers/skip_policy.py)."""
    path = shutil.which(tool)
    if path:
        return path
    message = (f"{tool} is not installed (apt-get install {TOOLS.get(tool, tool)}, or run "
               "tests/install_toolchains.sh as root)")
    pytest.skip(message)
    raise AssertionError  # not reached


def fmi_headers() -> Path:
    import fmpy

    return Path(fmpy.__file__).resolve().parent / "c-code"


def build_master(platform: str, out_dir: Path) -> List[str]:
    """Our C master compiled for ``platform``; returns the command prefix that runs it here."""
    include = f"-I{fmi_headers()}"
    flags = ["-O1", "-Wall", "-Wextra", "-Werror", include, str(MASTER_SOURCE)]
    if platform == "x86_64-linux":
        exe = out_dir / "master-x86_64-linux"
        subprocess.run([require("cc"), *flags, "-o", str(exe), "-ldl"], check=True)
        return [str(exe)]
    if platform == "x86_64-windows":
        exe = out_dir / "master.exe"
        subprocess.run([require("x86_64-w64-mingw32-gcc"), *flags, "-static", "-o", str(exe)], check=True)
        return [require("wine"), str(exe)]
    if platform == "aarch64-linux":
        exe = out_dir / "master-aarch64-linux"
        subprocess.run([require("aarch64-linux-gnu-gcc"), *flags, "-o", str(exe), "-ldl"], check=True)
        return [require("qemu-aarch64"), "-L", str(ARM_SYSROOT), str(exe)]
    raise ValueError(platform)


def wine_environment(prefix: Path) -> Dict[str, str]:
    """Wine headless and quiet, in a prefix of the test session's own."""
    env = dict(os.environ)
    env.update({"WINEPREFIX": str(prefix), "WINEDEBUG": "-all", "WINEDLLOVERRIDES": "mscoree,mshtml=",
                "DISPLAY": ""})
    return env


def native_path(platform: str, path: Path) -> str:
    """A path as the binary of ``platform`` sees it (Wine maps / to the drive Z:)."""
    if platform == "x86_64-windows":
        return "Z:" + str(path).replace("/", "\\")
    return str(path)


def bits(x: float) -> str:
    """A double as the 16 hex digits of its bits (how the master takes exact values)."""
    return format(struct.unpack("<Q", struct.pack("<d", float(x)))[0], "016x")


def from_bits(text: str) -> float:
    return struct.unpack("<d", struct.pack("<Q", int(text, 16)))[0]


class Unpacked:
    """An FMU unpacked: its binaries by platform, its token and its variables' value references."""

    def __init__(self, fmu_path: Path, where: Path):
        from fmpy import read_model_description

        with zipfile.ZipFile(fmu_path) as z:
            z.extractall(where)
        self.root = where
        self.md = read_model_description(str(fmu_path))
        self.fmi = int(self.md.fmiVersion[0])
        self.token = self.md.guid if self.fmi == 2 else self.md.instantiationToken
        self.model = self.md.coSimulation.modelIdentifier
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"
                        and v.type in ("Real", "Float64")]

    def binary(self, platform: str) -> Path:
        folders = {2: {"x86_64-linux": "linux64", "x86_64-windows": "win64", "aarch64-linux": "aarch64-linux"},
                   3: {p: p for p in ("x86_64-linux", "x86_64-windows", "aarch64-linux")}}
        ext = ".dll" if platform == "x86_64-windows" else ".so"
        return self.root / "binaries" / folders[self.fmi][platform] / f"{self.model}{ext}"


def run(master: Sequence[str], platform: str, fmu: Unpacked, step: float, steps: int,
        values: Dict[str, float], outputs: Sequence[str], *, env: Optional[Dict[str, str]] = None,
        load: Optional[Path] = None, start: float = 0.0, save: Optional[Path] = None,
        log: Optional[List[str]] = None) -> np.ndarray:
    """One run of ``fmu``'s ``platform`` binary by our master: rows of (time, outputs...) after each step.
    With ``log`` (a list) the FMU logs, and its messages are appended to it."""
    cmd = [*master, str(fmu.fmi), native_path(platform, fmu.binary(platform)), fmu.token, bits(step), str(steps),
           "--out", ",".join(str(fmu.vr[n]) for n in outputs)]
    for name, value in values.items():
        if fmu.types[name] in ("Integer", "Int32"):
            cmd += ["--int", f"{fmu.vr[name]}={int(value)}"]
        else:
            cmd += ["--real", f"{fmu.vr[name]}={bits(value)}"]
    if load is not None:
        cmd += ["--load", native_path(platform, load), "--start", bits(start)]
    if save is not None:
        cmd += ["--save", native_path(platform, save)]
    if log is not None:
        cmd += ["--log"]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    if log is not None:
        log.extend(proc.stderr.splitlines())
    assert proc.returncode == 0, f"{platform} master failed ({proc.returncode}): {proc.stderr[-2000:]}"
    rows = [[from_bits(x) for x in line.split()] for line in proc.stdout.splitlines() if line.strip()]
    return np.array(rows)


def max_relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    assert a.shape == b.shape
    scale = np.maximum(np.abs(a), np.abs(b))
    diff = np.abs(a - b)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(scale > 0, diff / scale, 0.0)
    return float(rel.max()) if rel.size else 0.0


def elf_symbols(path: Path) -> Tuple[List[str], List[str]]:
    """(exported function names, GLIBC versions needed) of an ELF shared library, from objdump -T."""
    out = subprocess.run([require("objdump"), "-T", str(path)], check=True, capture_output=True, text=True).stdout
    exported, versions = [], set()
    table = out.split("DYNAMIC SYMBOL TABLE:", 1)[-1]
    for line in table.splitlines():
        parts = line.split()
        if "GLIBC_" in line:
            for p in parts:
                p = p.strip("()")
                if p.startswith("GLIBC_") and p[6:7].isdigit():
                    versions.add(p)
        # address, flags (g = global, w = weak; l = local, e.g. section symbols), section, ..., name
        if len(parts) >= 4 and "*UND*" not in line and parts[1] in ("g", "w", "u"):
            exported.append(parts[-1])
    return exported, sorted(versions, key=lambda v: tuple(int(x) for x in v[6:].split(".")))


ISA_ORDER = ("portable", "avx2", "avx512")


def machine_isa() -> str:
    """The best vector path the CPU offers, from the kernel's view of its flags (x86-64 Linux)."""
    flags: set = set()
    with open("/proc/cpuinfo") as info:
        for line in info:
            if line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
                break
    return "avx512" if "avx512f" in flags else "avx2" if "avx2" in flags else "portable"
