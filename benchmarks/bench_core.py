"""Benchmark of the C++ core against the NumPy reference. Not a timed test.

For the default string (variable-table defaults: 2,300 m pipe + 200 m BHA) at 100, 1,000 and 10,000
cells, with side friction active and the string sticking and slipping, this prints, measured in the
same run:

  * ns per cell-update of the C++ core (CPU time of the stepping thread in ``Core.step(n)`` / (n · cells), best of
    several repeats, each repeat started from the same state),
  * the real-time factor (simulated seconds per wall second),
  * the same for the NumPy reference (benchmarks/reference_numpy.py) and the ratio of the two.

and, in the same run, the axial cases of benchmarks/bench_axial.py (ns per node-update, torsional + axial nodes)
and the public ``simulate`` path against the bare core at 1,000 cells (benchmarks/bench_simulate.py).

Times are the CPU time of the thread that steps (``time.thread_time``), best of the repeats: on a shared
machine wall time also counts the time the process waits for a core.

Targets reported against (not asserted): ≤ 0.35 ns per cell-update at 1,000 and 10,000 cells on one core,
≥ 30× the NumPy implementation at 1,000 cells; axial with independent friction ≤ 1 ns and with coupled
friction ≤ 3 ns per node-update; ``simulate`` recording what is asked within 15 % of the bare core.

    python benchmarks/bench_core.py [--cells 100,1000,10000] [--repeats 7] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import reference_numpy as rn  # noqa: E402
from drillstring import _core  # noqa: E402

TARGET_NS = 0.35
TARGET_AXIAL_NS = {"axial, independent friction": 1.0, "axial, coupled friction": 3.0}
TARGET_RATIO = 30.0

# The scenario: default geometry in a 0.5 rad inclined well (side friction on every node), driven
# through the viscous coupling (topdrive.mode 2, default c_a) at the seed-002 operating point that
# produces stick-slip (Ω = 10 rad/s, W = 97,347 N, velocity-weakening bit, I_B = 89 kg·m²).  The
# limit cycle is sustained for the whole timed window (checked up to 1,000 s simulated): the bit is
# stuck about half of the time and up to ~15 % of the string nodes stick, so both branches of the
# friction law and the bit's Newton solve are exercised.
SCENARIO = {"well.inclination": 0.5, "topdrive.mode": 2, "bit.model": 1, "bit.inertia": 89.0}
INPUTS = {"topdrive.speed_command": 10.0, "bit.weight_on_bit": 97347.0}
WARMUP_S = 1.0          # simulated seconds before timing, to leave the start-up transient
STRING_LENGTH = 2500.0  # default pipe + BHA: cell_length = 2500 / cells gives exactly `cells` cells


def machine_info():
    info = {"cpu": platform.processor() or "?", "cores": os.cpu_count(),
            "python": platform.python_version(), "numpy": np.__version__,
            "platform": platform.platform()}
    try:
        text = Path("/proc/cpuinfo").read_text()
        fields = {}
        for line in text.splitlines():
            if ":" in line:
                k, v = (s.strip() for s in line.split(":", 1))
                fields.setdefault(k, v)
        info["cpu"] = fields.get("model name", info["cpu"])
        info["cpu_family_model"] = f"{fields.get('cpu family', '?')}/{fields.get('model', '?')}"
        info["cpu_mhz"] = fields.get("cpu MHz")
        flags = set(fields.get("flags", "").split())
        # Which clone of the target_clones dispatch can be chosen depends on these.
        info["simd"] = " ".join(f for f in ("sse4_2", "avx", "avx2", "fma", "avx512f") if f in flags)
        info["hypervisor"] = "hypervisor" in flags
    except OSError:
        pass
    try:
        info["affinity_cpus"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    return info


def make_params(cells):
    return dict(SCENARIO, **{"solver.cell_length": STRING_LENGTH / cells})


def bench_core(params, repeats, min_time):
    core = _core.Core(params)
    for k, v in INPUTS.items():
        core.set_input(k, v)
    core.advance_to(WARMUP_S)
    start = core.get_state()
    n_warm = core.step_count
    cells = core.grid()["segments"]
    # Calibrate n so that one repeat takes at least min_time (timer resolution and call overhead
    # become negligible).
    n = 1000
    while True:
        core.set_state(start)
        t0 = time.thread_time()
        core.step(n)
        el = time.thread_time() - t0
        if el >= min_time:
            break
        n = int(n * max(2.0, 1.2 * min_time / max(el, 1e-6)))
    best = el
    for _ in range(repeats - 1):
        core.set_state(start)
        t0 = time.thread_time()
        core.step(n)
        best = min(best, time.thread_time() - t0)
    # Stuck fraction over the timed window (untimed pass), to show that friction is exercised.
    core.set_state(start)
    fractions, bit_stuck = [], []
    for _ in range(200):
        core.step(max(1, n // 200))
        o = core.outputs()
        fractions.append(o["string.stuck_fraction"])
        bit_stuck.append(o["bit.stuck"])
    return dict(cells=cells, dt=core.dt, steps=n, wall=best,
                ns_per_cell_update=best / (n * cells) * 1e9,
                realtime_factor=n * core.dt / best,
                stuck_fraction_min=min(fractions), stuck_fraction_max=max(fractions),
                bit_stuck_share=float(np.mean(bit_stuck)),
                n_warm=n_warm, start=start)


def bench_reference(params, repeats, min_time, n_warm, core_start_speed):
    ref = rn.Reference(params)
    for k, v in INPUTS.items():
        ref.set_input(k, v)
    ref.step(n_warm)
    # The reference and the core, run from rest through the same warm-up, must be in the same state:
    # the benchmark would otherwise compare two different computations.
    agreement = float(np.max(np.abs(ref.w - core_start_speed)))
    saved = (ref.a.copy(), ref.b.copy(), ref.w.copy(), ref.top_wave, ref.bit_wave,
             ref.top_angle, ref.bit_angle, ref.n)

    def restore():
        (ref.a, ref.b, ref.w, ref.top_wave, ref.bit_wave, ref.top_angle, ref.bit_angle,
         ref.n) = (saved[0].copy(), saved[1].copy(), saved[2].copy(), *saved[3:])

    n = 20
    while True:
        restore()
        t0 = time.thread_time()
        ref.step(n)
        el = time.thread_time() - t0
        if el >= min_time:
            break
        n = int(n * max(2.0, 1.2 * min_time / max(el, 1e-6)))
    best = el
    for _ in range(repeats - 1):
        restore()
        t0 = time.thread_time()
        ref.step(n)
        best = min(best, time.thread_time() - t0)
    return dict(steps=n, wall=best, ns_per_cell_update=best / (n * ref.N) * 1e9,
                realtime_factor=n * ref.dt / best, warmup_speed_difference=agreement)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cells", default="100,1000,10000")
    ap.add_argument("--repeats", type=int, default=7, help="repeats of the C++ timing (best taken)")
    ap.add_argument("--ref-repeats", type=int, default=3, help="repeats of the NumPy timing")
    ap.add_argument("--min-time", type=float, default=0.25, help="seconds per C++ repeat, at least")
    ap.add_argument("--ref-min-time", type=float, default=0.5, help="seconds per NumPy repeat")
    ap.add_argument("--json", metavar="PATH", help="also write the results as JSON")
    args = ap.parse_args(argv)

    info = machine_info()
    print("drillstring core benchmark")
    print(f"  CPU      : {info['cpu']} (family/model {info.get('cpu_family_model', '?')}, "
          f"{info.get('cpu_mhz', '?')} MHz{', virtualised' if info.get('hypervisor') else ''})")
    print(f"  cores    : {info['cores']} logical (affinity {info.get('affinity_cpus', '?')}); "
          f"C++ core runs on one thread")
    print(f"  SIMD     : {info.get('simd', '?')}")
    print(f"  Python {info['python']}, numpy {info['numpy']}, {info['platform']}")
    print(f"  scenario : default string, {SCENARIO}, inputs {INPUTS}, warm-up {WARMUP_S} s simulated")
    # Other processes on a small machine (or SMT siblings under a hypervisor) slow the timings down;
    # the load average says whether the figures were taken on a quiet machine.
    print(f"  load avg : {' '.join(f'{x:.2f}' for x in os.getloadavg())} (before)")
    print()

    rows = []
    for cells in (int(c) for c in args.cells.split(",")):
        params = make_params(cells)
        c = bench_core(params, args.repeats, args.min_time)
        w_start = np.asarray(c["start"].speed)
        r = bench_reference(params, args.ref_repeats, args.ref_min_time, c["n_warm"], w_start)
        row = {k: v for k, v in c.items() if k != "start"}
        row["numpy"] = r
        row["ratio"] = r["ns_per_cell_update"] / c["ns_per_cell_update"]
        rows.append(row)

    hdr = (f"{'cells':>6} {'dt [s]':>10} {'C++ ns/cell':>11} {'real-time x':>11} {'NumPy ns/cell':>13} "
           f"{'NumPy RT x':>10} {'C++/NumPy':>9} {'stuck %':>9} {'bit stuck':>9} {'|Δω| warm-up':>12}")
    print(hdr)
    print("-" * len(hdr))
    for row in rows:
        r = row["numpy"]
        print(f"{row['cells']:>6} {row['dt']:>10.3e} {row['ns_per_cell_update']:>11.3f} "
              f"{row['realtime_factor']:>11.0f} {r['ns_per_cell_update']:>13.1f} "
              f"{r['realtime_factor']:>10.2f} {row['ratio']:>8.0f}x "
              f"{100 * row['stuck_fraction_min']:>4.0f}-{100 * row['stuck_fraction_max']:<3.0f} "
              f"{100 * row['bit_stuck_share']:>8.0f}% "
              f"{r['warmup_speed_difference']:>12.1e}")
    print("stuck % = min-max of string.stuck_fraction over the timed window; bit stuck = share of "
          "samples with the bit stuck;\n|Δω| warm-up = max node-speed difference C++ vs NumPy after the "
          "common warm-up (same computation).")
    print()
    print(f"targets: C++ <= {TARGET_NS} ns per cell-update at >= 1,000 cells; "
          f">= {TARGET_RATIO:.0f}x NumPy at 1,000 cells")
    for row in rows:
        if row["cells"] >= 1000:
            ok = row["ns_per_cell_update"] <= TARGET_NS
            print(f"  {row['cells']:>6} cells: {row['ns_per_cell_update']:.3f} ns "
                  f"-> {'met' if ok else 'MISSED'}")
        if row["cells"] == 1000:
            ok = row["ratio"] >= TARGET_RATIO
            print(f"  {row['cells']:>6} cells: {row['ratio']:.0f}x NumPy -> {'met' if ok else 'MISSED'}")
    print()
    import bench_axial  # noqa: E402  (the axial scenarios, same run)

    axial_rows = []
    print("axial dynamics (examples/off_bottom_aarsnes_shor.toml run in at 0.02 m/s), ns per node-update:")
    for cell in (10.0, 1.0):
        for name, extra in bench_axial.VARIANTS.items():
            ns, rtf, nodes = bench_axial.measure({**bench_axial.SCENARIO, **extra, "solver.cell_length": cell},
                                                 20000, 3)
            target = TARGET_AXIAL_NS.get(name)
            verdict = "" if target is None else f"  target <= {target} ns -> {'met' if ns <= target else 'MISSED'}"
            print(f"  {cell:5.1f} m  {name:30s} {nodes:6d} nodes  {ns:7.2f} ns  real-time x {rtf:8.1f}{verdict}")
            axial_rows.append(dict(cell=cell, variant=name, nodes=nodes, ns_per_node_update=ns, realtime_factor=rtf))
    print()
    import bench_simulate  # noqa: E402  (the public simulate path against the bare core, same run)

    sim_row = bench_simulate.measure(1000)
    bench_simulate.report(sim_row)
    print(f"load avg : {' '.join(f'{x:.2f}' for x in os.getloadavg())} (after)")
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": info, "scenario": SCENARIO,
                                               "inputs": INPUTS, "results": rows, "axial": axial_rows,
                                               "simulate": sim_row}, indent=2))
        print(f"results written to {args.json}")


if __name__ == "__main__":
    main()
