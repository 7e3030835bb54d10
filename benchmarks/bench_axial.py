"""Cost of axial dynamics and of the coupled axial–torsional side friction. Not a timed test.

The off-bottom case of examples/off_bottom_aarsnes_shor.toml (2,500 m, 70° inclination, side friction on
every node, μ_d/μ_s = 0.5, ω_c = 0.5 rad/s), rotating at 40 RPM while the string is run in at 0.02 m/s, at
about 250 and 2,500 torsional cells. Prints ns per node-update (CPU time of the stepping thread in ``Core.step(n)`` divided by
n · (torsional + axial nodes), best of several repeats from the same state) and the real-time factor for:
torsional only, axial with independent friction laws (side_friction.coupling 0), axial with the coupled law.

    python benchmarks/bench_axial.py [--repeats 5]
"""
from __future__ import annotations

import argparse
import time

from drillstring import _core

SCENARIO = {"topdrive.mode": 1, "bit.model": 0, "pipe.length": 2100.0, "pipe.outer_diameter": 0.127,
            "pipe.inner_diameter": 0.10861, "bha.length": 400.0, "bha.outer_diameter": 0.2032,
            "bha.inner_diameter": 0.0714, "well.inclination": 1.2217304763960306,
            "side_friction.static_coefficient": 0.45, "side_friction.dynamic_coefficient": 0.225,
            "side_friction.transition_speed": 0.5, "damping.viscous": 0.005, "bit.inertia": 50.0}
INPUTS = {"topdrive.speed_command": 4.1887902047863905, "hoist.velocity": 0.02}
VARIANTS = {"torsional only": {}, "axial, independent friction": {"axial.enabled": 1, "side_friction.coupling": 0},
            "axial, coupled friction": {"axial.enabled": 1, "side_friction.coupling": 1}}


def measure(params, steps, repeats):
    core = _core.Core(params)
    for k, v in INPUTS.items():
        if k != "hoist.velocity" or params.get("axial.enabled"):
            core.set_input(k, v)
    core.advance_to(20.0)  # past the start-up
    g = core.grid()
    nodes = g["segments"] + 1 + (g["axial"]["segments"] + 1 if params.get("axial.enabled") else 0)
    start = core.get_state()  # the inputs are part of the state
    best = float("inf")
    for _ in range(repeats):
        trial = _core.Core(params)
        trial.set_state(start)
        t = time.thread_time()
        trial.step(steps)
        best = min(best, time.thread_time() - t)
    return best / (steps * nodes) * 1e9, steps * core.dt / best, nodes


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    for cell in (10.0, 1.0):
        print(f"solver.cell_length = {cell} m")
        for name, extra in VARIANTS.items():
            ns, rtf, nodes = measure({**SCENARIO, **extra, "solver.cell_length": cell}, 20000, args.repeats)
            print(f"  {name:30s} {nodes:6d} nodes  {ns:7.2f} ns/node-update  real-time factor {rtf:8.1f}")


if __name__ == "__main__":
    main()
