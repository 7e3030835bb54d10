"""The FMUs' Windows and ARM binaries run: the x86-64 Windows DLL under Wine and the ARM Linux binary
under qemu-aarch64, each loaded by our own C master (tests/fmu/platform_master.c, cross-compiled for that
platform) through the FMI 2 and FMI 3 APIs. Their results equal the x86-64 Linux binary's to 1e-12
relative (the code is the same, compiled without fused multiply-adds; in practice the bits are equal) on
the seed-002 stick-slip case and an axial case; the serialized states have the same layout and bytes (but
for round-off in a double or two) on every platform and restore across platforms.

A third-party importer runs the DLL too: fmpy's own remoting (simulate_fmu(..., remote_platform="win64"):
fmpy's client in place of the Linux binary, its server_tcp.exe loading our DLL under Wine, FMI 2 only)
gives the Linux binary's fmpy results, DrillString over 20 s and the top-drive controller, bit for bit
here (tolerance 1e-12 relative): the DLL sets 64-bit x87 precision in every FMI call, without which its
x87 math under the server's 53-bit precision drifted from 2.4 s on (docs/fmu.md). It needs one workaround (tests/helpers/fmpy_remoting.py): fmpy's server stops itself
0.5-1 s after it starts, because under Wine its check for a live client (can it open the client's lock
file for writing?) always says "gone", and the client then waits for ever; with TMPDIR longer than
MAX_PATH the server cannot open the lock file and runs until the client ends it. Each run is a child
process with a timeout, so a stall fails, never hangs."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest
from numpy.lib.recfunctions import structured_to_unstructured

import drillstring.fmu as dfmu
from tests.helpers.fmpy_remoting import simulate_remotely, wine64_directory
from tests.helpers.platforms import (ISA_ORDER, Unpacked, build_master, machine_isa, max_relative_difference, require, run,
                                     wine_environment)
from tests.helpers.physics import SALDIVAR_MONDIE

CROSS = ("x86_64-windows", "aarch64-linux")
RELATIVE_TOLERANCE = 1e-12

# Seed 002 (Saldivar & Mondié): full stick-slip at W = 97,347 N and 10 rad/s, 5 m cells.
SEED_002 = ({**SALDIVAR_MONDIE, "solver.cell_length": 5.0, "topdrive.speed_command": 10.0,
             "bit.weight_on_bit": 97347.0},
            ["topdrive.speed", "topdrive.torque", "bit.speed", "bit.torque", "string.twist", "string.energy"])
# The axial model on: a hanging string, turning, lowered by the hoist.
AXIAL = ({"axial.enabled": 1, "topdrive.mode": 1, "mud.density": 1300.0, "topdrive.speed_command": 6.0,
          "hoist.velocity": 0.05},
         ["bit.speed", "topdrive.torque", "string.twist", "hook.load", "bit.depth", "axial.energy"])
CASES = {"seed-002": SEED_002, "axial": AXIAL}


@pytest.fixture(scope="module")
def masters(tmp_path_factory):
    d = tmp_path_factory.mktemp("masters")
    return {p: build_master(p, d) for p in ("x86_64-linux", *CROSS)}


@pytest.fixture(scope="module")
def wine_env(tmp_path_factory):
    wine = require("wine")
    env = wine_environment(tmp_path_factory.mktemp("wineprefix"))
    # Make the prefix once, before any test (the first Wine start builds it: tens of seconds). No pipes:
    # Wine's helper processes outlive the command and would hold them open.
    subprocess.run([wine, "cmd", "/c", "exit"], env=env, check=True, stdin=subprocess.DEVNULL,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=900)
    return env


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return {(m, v): Unpacked(dfmu.packaged_fmu(v, m), tmp_path_factory.mktemp(f"{m}{v}"))
            for m in dfmu.MODELS for v in dfmu.FMI_VERSIONS}


def run_on(platform, masters, wine_env, fmu, *args, **kwargs):
    env = wine_env if platform == "x86_64-windows" else None
    return run(masters[platform], platform, fmu, *args, env=env, **kwargs)


@pytest.mark.parametrize("platform", CROSS)
@pytest.mark.parametrize("version", dfmu.FMI_VERSIONS)
@pytest.mark.parametrize("case", CASES)
def test_cross_binary_gives_the_linux_results(case, version, platform, masters, wine_env, fmus):
    values, outputs = CASES[case]
    fmu = fmus["DrillString", version]
    linux = run_on("x86_64-linux", masters, wine_env, fmu, 0.01, 1000, values, outputs)
    other = run_on(platform, masters, wine_env, fmu, 0.01, 1000, values, outputs)
    assert linux.shape == (1000, 1 + len(outputs))
    assert np.ptp(linux[:, 1:], axis=0).min() > 0  # every output moves: the comparison means something
    assert max_relative_difference(other, linux) <= RELATIVE_TOLERANCE


@pytest.mark.parametrize("platform", CROSS)
@pytest.mark.parametrize("version", dfmu.FMI_VERSIONS)
def test_state_bytes_are_the_same_everywhere_and_restore_across_platforms(version, platform, masters, wine_env,
                                                                          fmus, tmp_path):
    values, outputs = SEED_002
    fmu = fmus["DrillString", version]
    straight = run_on("x86_64-linux", masters, wine_env, fmu, 0.01, 600, values, outputs)
    saved = {}
    for p in ("x86_64-linux", platform):
        saved[p] = tmp_path / f"{p}.state"
        run_on(p, masters, wine_env, fmu, 0.01, 300, values, outputs, save=saved[p])
    # Same layout and, but for the last bits of a double or two, the same bytes: glibc's exp takes an FMA
    # variant on x86-64 CPUs that have FMA, so the bit law's friction can differ by 1 ulp from the ARM
    # binary's (here: one double of the look-ahead step); Wine's msvcrt gives the x86-64 bits.
    a, b = saved[platform].read_bytes(), saved["x86_64-linux"].read_bytes()
    assert len(a) == len(b) and a[:64] == b[:64]
    assert sum(x != y for x, y in zip(a, b)) <= len(a) // 100
    # Restored in the other platform's binary, each continues as the straight run did.
    for writer, reader in (("x86_64-linux", platform), (platform, "x86_64-linux")):
        rest = run_on(reader, masters, wine_env, fmu, 0.01, 300, values, outputs, load=saved[writer], start=3.0)
        assert max_relative_difference(rest, straight[300:]) <= RELATIVE_TOLERANCE, (writer, reader)


@pytest.mark.parametrize("platform", CROSS)
@pytest.mark.parametrize("model", [m for m in dfmu.MODELS if m != "DrillString"])
def test_every_other_model_runs_on_every_platform(model, platform, masters, wine_env, fmus):
    for version in dfmu.FMI_VERSIONS:
        fmu = fmus[model, version]
        inputs = {v.name: 1.0 + 0.5 * i for i, v in enumerate(fmu.md.modelVariables)
                  if v.causality == "input" and v.type in ("Real", "Float64")}
        linux = run_on("x86_64-linux", masters, wine_env, fmu, 0.01, 200, inputs, fmu.outputs)
        other = run_on(platform, masters, wine_env, fmu, 0.01, 200, inputs, fmu.outputs)
        assert max_relative_difference(other, linux) <= RELATIVE_TOLERANCE


# The x86-64 binaries choose their vector path at run time (cpp/src/clones.hpp: function pointers picked from
# the CPU's features, in every binary format, zig's and mingw's builds included); DRILLSTRING_ISA asks for a
# lower one. Every path gives the same bits, and the FMU's log says which one ran.




@pytest.mark.parametrize("platform", ("x86_64-linux", "x86_64-windows"))
@pytest.mark.parametrize("version", dfmu.FMI_VERSIONS)
def test_x86_binaries_dispatch_to_the_best_vector_path_and_every_path_gives_the_same_bits(
        version, platform, masters, wine_env, fmus):
    values, outputs = SEED_002
    fmu = fmus["DrillString", version]
    best = machine_isa()
    runs = {}
    for isa in (None, *ISA_ORDER):
        env = dict(wine_env if platform == "x86_64-windows" else os.environ)
        env.pop("DRILLSTRING_ISA", None)
        if isa is not None:
            env["DRILLSTRING_ISA"] = isa
        log = []
        runs[isa] = run(masters[platform], platform, fmu, 0.01, 300, values, outputs, env=env, log=log)
        chosen = [line.split("vector path: ", 1)[1].strip() for line in log if "vector path: " in line]
        expected = best if isa is None else ISA_ORDER[min(ISA_ORDER.index(isa), ISA_ORDER.index(best))]
        assert chosen == [expected], (isa, log[-5:])
    assert np.ptp(runs[None][:, 1:], axis=0).min() > 0
    for isa in ISA_ORDER:
        assert np.array_equal(runs[isa], runs[None]), f"{platform}: the {isa} path differs from the default"


# fmpy's remoting: a seed-002-like run (prescribed top-drive speed, velocity-weakening bit friction, a
# lumped bit inertia, an inclined well) long enough for the bit to break free and slip (20 s), and the
# top-drive controller (SoftTorque); the outputs that must move, so the comparison means something. fmpy's
# server keeps Windows' 53-bit x87 precision, under which MinGW's libm drifted from the Linux results from
# 2.4 s on before every FMI call set 64-bit precision (fmu/src/fmi/x87_precision.hpp).
REMOTING = {
    "DrillString": ({"topdrive.mode": 1, "topdrive.speed_command": 10.0, "bit.model": 1, "bit.inertia": 89.0,
                     "bit.weight_on_bit": 5e4, "well.inclination": 0.5},
                    20.0, ("topdrive.torque", "bit.torque", "side_friction.torque", "bit.speed")),
    "TopDriveController": ({"setpoint.speed": 10.0, "measured.speed": 9.0, "measured.torque": 5000.0,
                            "controller.type": 1, "controller.tuning_frequency": 0.5}, 2.0, ("motor_torque",)),
}


@pytest.mark.parametrize("model", REMOTING)
def test_fmpys_own_wine_remoting_gives_the_linux_results(model, wine_env, tmp_path):
    from fmpy import simulate_fmu

    if wine64_directory() is None:
        require("wine64")  # fmpy starts wine64 by name
    values, stop_time, moving = REMOTING[model]
    fmu = dfmu.packaged_fmu(2, model)
    linux = simulate_fmu(str(fmu), start_values=values, stop_time=stop_time, output_interval=0.01,
                         remote_platform=None)
    remote = simulate_remotely(fmu, values, stop_time, 0.01, wine_env, tmp_path, timeout=120.0)
    assert remote.dtype.names == linux.dtype.names and len(linux) == round(stop_time / 0.01) + 1
    assert all(np.ptp(linux[name]) > 0 for name in moving)
    a, b = (structured_to_unstructured(r, dtype=np.float64) for r in (remote, linux))
    assert max_relative_difference(a, b) <= RELATIVE_TOLERANCE
