"""Benchmark of the DrillString FMU (a benchmark, not a test): prints

1. the FMU's cost per doStep beyond the physics: the same case and the same run (communication step h,
   all outputs read at every communication point) through the FMU's C API and through the core
   directly (``_core.Core.run`` with output_interval = h, whose loop is C++ too), in the same process
   run. The FMU is driven by a small C master compiled here with the system C compiler (``cc``), so no
   Python call overhead is counted; without a compiler the script says so and skips this part. Also
   with only the outputs that cost O(1) read (not the four that sum over the string) and with none;
2. the real-time factor of ``fmpy.simulate_fmu`` (a Python master) at 1 ms and 10 ms communication steps.

    python benchmarks/bench_fmu.py [--t-end 20] [--repeat 3] [--against OTHER.fmu] [--clock cpu]

``--against``: an FMI 2 DrillString FMU of another build (an earlier one, say), timed in the same run,
its runs alternating with this build's, so that both see the same load. ``--clock cpu``: the process's
CPU time instead of the wall time, steadier on a machine shared with other jobs.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

import drillstring.fmu as dfmu
from drillstring import _core

# The default 2,500 m string with side friction and the seed-002 bit law active.
PARAMS = {"topdrive.mode": 1, "well.inclination": 0.5, "side_friction.transition_speed": 0.01,
          "bit.model": 1, "bit.inertia": 89.0}
INPUTS = {"topdrive.speed_command": 10.0, "bit.weight_on_bit": 5.0e4}

C_MASTER = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s, fmi2String cat, fmi2String msg, ...) {
    (void)e; if (s >= fmi2Error) fprintf(stderr, "[%s] %s: %s\n", cat, name, msg);
}
#ifndef BENCH_CLOCK
#define BENCH_CLOCK CLOCK_MONOTONIC
#endif
static double now(void) { struct timespec t; clock_gettime(BENCH_CLOCK, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
#define LOAD(T, f) T##TYPE* f = (T##TYPE*)dlsym(lib, #f); if (!f) { fprintf(stderr, "no %s\n", #f); return 1; }

/* usage: master LIB RESOURCE_URI GUID H N READ_OUTPUTS NOUT vr... -- NPAR (vr kind value)... */
int main(int argc, char** argv) {
    void* lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 1; }
    LOAD(fmi2Instantiate, fmi2Instantiate) LOAD(fmi2SetupExperiment, fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode, fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode, fmi2ExitInitializationMode) LOAD(fmi2SetReal, fmi2SetReal)
    LOAD(fmi2SetInteger, fmi2SetInteger) LOAD(fmi2GetReal, fmi2GetReal) LOAD(fmi2DoStep, fmi2DoStep)
    LOAD(fmi2FreeInstance, fmi2FreeInstance)
    const double h = atof(argv[4]); const long n = atol(argv[5]); const int read = atoi(argv[6]);
    const int nout = atoi(argv[7]);
    fmi2ValueReference out[64]; double val[64];
    int a = 8;
    for (int i = 0; i < nout; ++i) out[i] = (fmi2ValueReference)atoi(argv[a++]);
    const int npar = atoi(argv[a++]);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2False);
    if (!c) return 1;
    if (fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) || fmi2EnterInitializationMode(c)) return 1;
    for (int i = 0; i < npar; ++i) {
        fmi2ValueReference vr = (fmi2ValueReference)atoi(argv[a++]);
        const char kind = argv[a++][0];
        const double x = atof(argv[a++]);
        if (kind == 'i') { fmi2Integer v = (fmi2Integer)x; if (fmi2SetInteger(c, &vr, 1, &v)) return 1; }
        else if (fmi2SetReal(c, &vr, 1, &x)) return 1;
    }
    if (fmi2ExitInitializationMode(c)) return 1;
    double check = 0.0;
    const double t0 = now();
    for (long k = 0; k < n; ++k) {
        if (fmi2DoStep(c, k * h, h, fmi2True)) return 1;
        if (read) { fmi2GetReal(c, out, (size_t)nout, val); check += val[0]; }
    }
    const double t1 = now();
    if (!read) fmi2GetReal(c, out, (size_t)nout, val);
    printf("%.9f %.17g %.17g\n", t1 - t0, check, val[2]);
    fmi2FreeInstance(c);
    return 0;
}
"""


def build_master(workdir: Path, cpu_clock=False):
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if cc is None:
        return None
    import fmpy
    headers = Path(fmpy.__file__).parent / "c-code"
    src = workdir / "master.c"
    src.write_text(C_MASTER)
    exe = workdir / "master"
    clock = ["-DBENCH_CLOCK=CLOCK_PROCESS_CPUTIME_ID"] if cpu_clock else []
    subprocess.run([cc, "-O2", "-std=c99", "-D_POSIX_C_SOURCE=199309L", *clock, f"-I{headers}", str(src), "-o",
                    str(exe), "-ldl"], check=True, capture_output=True)
    return exe


def master_run(exe, so, guid, uri, h, n, read, out_vrs, param_args):
    cmd = [str(exe), str(so), uri, guid, repr(h), str(n), "1" if read else "0", str(len(out_vrs)),
           *map(str, out_vrs), str(len(param_args)), *[str(x) for p in param_args for x in p]]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"C master failed: {res.stderr}")
    wall, check, bit_speed = res.stdout.split()
    return float(wall), float(check), float(bit_speed)


CLOCK = time.perf_counter  # or time.process_time (--clock cpu)


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = CLOCK()
        out = f()
        times.append(CLOCK() - t0)
    return min(times), out


# The outputs that sum over the string (OutputSums in simulator.hpp, O(N) each); the FMU computes them
# only once asked for.
SUMMED = ("side_friction.torque", "string.stuck_fraction", "string.energy", "axial.energy")


def unpack_fmu(fmu: Path, into: Path):
    """(binary, GUID, resource URI) of an FMI 2 DrillString FMU, unzipped into `into`."""
    with zipfile.ZipFile(fmu) as z:
        z.extractall(into)
    guid = (into / "modelDescription.xml").read_text().split('guid="', 1)[1].split('"', 1)[0]
    return into / "binaries" / "linux64" / "DrillString.so", guid, (into / "resources").as_uri()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--t-end", type=float, default=20.0, help="simulated time per run [s] (default 20)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure, best taken (default 3)")
    ap.add_argument("--against", type=Path, help="an FMI 2 DrillString FMU of another build, timed alongside")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="wall time (default) or the process's CPU time")
    args = ap.parse_args(argv)
    t_end, repeat = args.t_end, args.repeat
    global CLOCK
    CLOCK = time.process_time if args.clock == "cpu" else time.perf_counter

    core = _core.Core(PARAMS)
    dt, cells = core.dt, core.grid()["segments"]
    table = {v["name"]: v for v in _core.variable_table()}
    outputs = [v["name"] for v in _core.variable_table() if v["causality"] == "output"]
    print(f"case: default 2,500 m string, {cells} cells, dt = {dt * 1e3:.4f} ms, side friction and bit law on; "
          f"{t_end:g} s simulated, best of {repeat}, {args.clock} time")

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        fmu = dfmu.export(tmp / "DrillString.fmu", fmi_version=2)
        builds = {"this build": unpack_fmu(fmu, tmp / "unzipped")}
        if args.against:
            builds[f"against {args.against.name}"] = unpack_fmu(args.against, tmp / "against")

        print("\n1. Cost per doStep beyond the physics (C master over the FMI 2 API vs the core's own loop,"
              " all outputs read at every communication point)")
        exe = None
        try:
            exe = build_master(tmp, cpu_clock=args.clock == "cpu")
        except subprocess.CalledProcessError as e:  # pragma: no cover - depends on the machine
            print(f"   (could not compile the C master: {e.stderr.decode(errors='replace')[:200]})")
        if exe is None:
            print("   skipped: no C compiler (cc) on PATH")
        else:
            params = [(table[n]["value_reference"], "i" if table[n]["type"] == "Integer" else "r", v)
                      for n, v in {**PARAMS, **INPUTS}.items()]
            out_vrs = [table[n]["value_reference"] for n in outputs]
            o1_vrs = [table[n]["value_reference"] for n in outputs if n not in SUMMED]
            print("   physics = the core's internal steps of the run, timed alone (Core.step(n) in one C++ loop);")
            print("   FMU = the FMU's run, all outputs read at every point; beyond = (FMU - physics) / doSteps: the")
            print("   glue, the outputs at each point (interpolated between internal steps), the look-ahead step's")
            print(f"   state copy; O(1) outs = only the {len(o1_vrs)} outputs that do not sum over the string read;")
            print("   no get = no output read; core.run = the core's own sampled run")
            print(f"   {'comm. step':>10} {'doSteps':>8} {'steps':>6} {'physics':>8} {'FMU':>8} {'beyond':>8} "
                  f"{'O(1) outs':>10} {'beyond':>8} {'no get':>8} {'core.run':>9}   [ns per doStep]")
            for label, h in (("1 ms", 1e-3), ("dt", dt), ("7 ms", 7e-3), ("10 ms", 1e-2), ("100 ms", 1e-1)):
                n = int(round(t_end / h))
                steps = int(np.floor(n * h / dt + 1e-9))
                sims = [_core.Core(PARAMS) for _ in range(repeat)]
                for c in sims:
                    for name, value in INPUTS.items():
                        c.set_input(name, value)
                t_phys = min(best(lambda c=c: c.step(steps), 1)[0] for c in sims)
                t_run, ref = best(lambda: _core.Core(PARAMS).run(n * h, h, inputs=INPUTS), repeat)
                # The builds' runs alternate, so that a change of the machine's load falls on all of them.
                runs = {b: {"all": [], "o1": [], "none": []} for b in builds}
                for _ in range(repeat):
                    for b, (so, guid, uri) in builds.items():
                        runs[b]["all"].append(master_run(exe, so, guid, uri, h, n, True, out_vrs, params))
                        runs[b]["o1"].append(master_run(exe, so, guid, uri, h, n, True, o1_vrs, params))
                        runs[b]["none"].append(master_run(exe, so, guid, uri, h, n, False, out_vrs, params))
                # The same run gives the same answer (the core also samples t = 0).
                want = float(np.sum(ref[outputs[0]][1:]))
                per = 1e9 / n
                for b in builds:
                    for kind in ("all", "o1"):
                        got = runs[b][kind][0][1]
                        assert abs(got - want) <= 1e-9 * max(1.0, abs(want)), (b, kind, got, want)
                    t_fmu, t_o1, t_noget = (min(r[0] for r in runs[b][kind]) for kind in ("all", "o1", "none"))
                    print(f"   {label:>10} {n:>8} {steps:>6} {t_phys * per:>8.0f} {t_fmu * per:>8.0f} "
                          f"{(t_fmu - t_phys) * per:>8.0f} {t_o1 * per:>10.0f} {(t_o1 - t_phys) * per:>8.0f} "
                          f"{t_noget * per:>8.0f} {t_run * per:>9.0f}" + (f"   {b}" if len(builds) > 1 else ""))

        print("\n2. fmpy.simulate_fmu (Python master, every output recorded), real-time factor = simulated / "
              f"{args.clock} time")
        import fmpy
        for version in (2, 3):
            path = dfmu.export(tmp / f"DS{version}.fmu", fmi_version=version)
            for h in (1e-3, 1e-2):
                wall, res = best(lambda: fmpy.simulate_fmu(str(path), start_values={**PARAMS, **INPUTS},
                                                           stop_time=t_end, output_interval=h, output=outputs),
                                 repeat)
                print(f"   FMI {version}, communication step {h * 1e3:>4g} ms: {wall:6.3f} s {args.clock}, "
                      f"real-time factor {t_end / wall:8.1f}  ({len(res) - 1} doSteps, {wall / (len(res) - 1) * 1e6:.1f} "
                      f"us each)")
        t_core, _ = best(lambda: _core.Core(PARAMS).run(t_end, 1e-3, inputs=INPUTS), repeat)
        print(f"   for scale: drillstring core run, 1 ms samples: real-time factor {t_end / t_core:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
