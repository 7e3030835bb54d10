"""The hot loops' vector paths (AVX-512, AVX2, portable; chosen at run time, cpp/src/clones.hpp) give the same bits.

Each path runs in its own process (the choice is fixed at the first call), asked for by the environment
variable DRILLSTRING_ISA; every output at every sampled step and the final serialised state must be identical.
The cases cover every dispatched kernel: uniform friction with and without a transition band, per-node friction
(a profile), the stick band, the coupled axial-torsional law and a well's tension-dependent capacities.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import pytest

from tests.helpers.platforms import ISA_ORDER, machine_isa

RUNNER = r"""
import hashlib, json, sys
import numpy as np
import drillstring as d
from drillstring import _core
profile = {"depth": [0.0, 800.0, 1600.0, 2500.0], "static": [30.0, 55.0, 20.0, 70.0], "dynamic": [20.0, 40.0, 12.0, 50.0]}
cases = {
    "uniform_ramp": ({"well.inclination": 0.5, "topdrive.mode": 2, "bit.model": 1, "bit.inertia": 89.0,
                      "solver.cell_length": 5.0}, {"topdrive.speed_command": 10.0, "bit.weight_on_bit": 97347.0}, {}),
    "coulomb_paired": ({"well.inclination": 0.5, "topdrive.mode": 1, "side_friction.transition_speed": 0.0,
                        "solver.cell_length": 1.0}, {"topdrive.speed_command": 4.0}, {}),
    "profile": ({"topdrive.mode": 1, "solver.cell_length": 10.0}, {"topdrive.speed_command": 3.0},
                {"side_friction_profile": profile}),
    "stick_band": ({"well.inclination": 0.5, "topdrive.mode": 0, "side_friction.model": 1,
                    "side_friction.transition_speed": 1.0, "solver.cell_length": 10.0},
                   {"topdrive.motor_torque": 15000.0}, {}),
    "coupled_axial": ({"well.inclination": 0.5, "topdrive.mode": 1, "axial.enabled": 1, "side_friction.coupling": 1,
                       "solver.cell_length": 10.0}, {"topdrive.speed_command": 4.0}, {}),
    "well_axial": ({"topdrive.mode": 1, "axial.enabled": 1, "solver.cell_length": 10.0}, {"topdrive.speed_command": 4.0},
                   {"well": {"survey": [[0.0, 0.0, 0.0], [500.0, 0.0, 0.0], [1500.0, 60.0, 30.0], [2500.0, 60.0, 30.0]]}}),
}
out = {"isa": _core.vector_isa()}
for name, (params, inputs, extra) in cases.items():
    sim = d.Simulator(params, **extra)
    sim.set_inputs(inputs)
    h = hashlib.sha256()
    for k in range(1, 401):
        sim.advance_to(k * 0.02)
        o = sim.outputs()
        h.update(np.array([o[key] for key in sorted(o)], dtype=float).tobytes())
    h.update(bytes(sim.serialize_state()))
    out[name] = h.hexdigest()
json.dump(out, sys.stdout)
"""



def run_with(isa: str | None) -> dict:
    env = dict(os.environ)
    env.pop("DRILLSTRING_ISA", None)
    if isa is not None:
        env["DRILLSTRING_ISA"] = isa
    done = subprocess.run([sys.executable, "-c", RUNNER], env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def best() -> dict:
    return run_with(None)


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64") or not os.path.exists("/proc/cpuinfo"),
                    reason="the CPU's flags are read from /proc/cpuinfo on x86-64 Linux")
def test_the_default_path_is_the_best_the_machine_has(best):
    assert best["isa"] == machine_isa()


@pytest.mark.parametrize("isa", ["portable", "avx2", "avx512"])
def test_every_vector_path_gives_the_same_bits(best, isa):
    got = run_with(isa)
    # A path above what the machine supports gives the best it has.
    expected_isa = ISA_ORDER[min(ISA_ORDER.index(isa), ISA_ORDER.index(best["isa"]))]
    assert got["isa"] == expected_isa
    for name in best:
        if name != "isa":
            assert got[name] == best[name], f"{name}: {isa} differs from {best['isa']}"
