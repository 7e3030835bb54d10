"""Compare the three top-drive controllers of seeds 000/001 on the same string, in one command.

    python examples/compare_controllers.py                       # the off-bottom side-friction case
    python examples/compare_controllers.py --case examples/off_bottom_aarsnes_shor.toml --rpm 60 \
        --out out/compare --measure

Runs stiff PI, tuned PI (SoftTorque, f_c = the string's fundamental frequency) and ZTorque against the
string of the case file (its top drive made an inertia, topdrive.mode 0, driven by each controller's
motor torque; the set-point ramps to --rpm in 10 s) and writes into --out:

- compare_controllers.png: bit speed [RPM] and surface torque [kN·m] per controller over time, and the
  reflectivity R(f) of each (``--measure`` adds points measured in simulation);
- severity.csv and severity.md: stick-slip severity, bit stuck fraction and mean bit speed per controller
  over the last 80 s of the run (the second half if it is shorter than 160 s).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

import drillstring as ds
from drillstring import controllers as C
from drillstring import reflectivity as R

HERE = Path(__file__).resolve().parent


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", type=Path, default=HERE / "off_bottom_aarsnes_shor.toml")
    ap.add_argument("--rpm", type=float, default=40.0, help="set-point [RPM] (default 40)")
    ap.add_argument("--t-end", type=float, default=None, help="simulated time [s] (default: max(case, 240))")
    ap.add_argument("--sample-period", type=float, default=0.01, help="controller sample period [s]")
    ap.add_argument("--out", type=Path, default=Path("out/compare_controllers"))
    ap.add_argument("--measure", action="store_true", help="also measure R in simulation at a few frequencies")
    args = ap.parse_args(argv)

    case = ds.load_case(args.case)
    params = dict(case.parameters)
    params["topdrive.mode"] = 0
    t_end = args.t_end or max(case.t_end, 240.0)
    window = (t_end - 80.0, t_end) if t_end >= 160.0 else (t_end / 2, t_end)  # after ZTorque's slow start
    setpoint = ([0.0, 10.0], [0.0, ds.metrics.rad_per_s(args.rpm)])
    kw = dict(sections=case.sections, side_friction_profile=case.side_friction_profile)
    controllers = {
        "stiff PI": C.StiffPI.for_string(params, case.sections, sample_period=args.sample_period),
        "SoftTorque": C.SoftTorque.for_string(params, case.sections, sample_period=args.sample_period),
        "ZTorque": C.ZTorque.for_string(params, case.sections, sample_period=args.sample_period),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    runs, rows = {}, []
    for name, c in controllers.items():
        res = C.closed_loop(c.copy(), params, t_end=t_end, setpoint=setpoint, communication_step=args.sample_period,
                            **kw)
        runs[name] = res
        s = res.summary(window)
        rows.append({"controller": name, "kp": c.tuning["kp"], "ki": c.tuning["ki"],
                     "stick_slip_severity": s["stick_slip_severity"], "bit_stuck_fraction": s["bit_stuck_fraction"],
                     "bit_speed_mean_rpm": ds.metrics.rpm(s["bit_speed_mean"]),
                     "surface_torque_mean": s["surface_torque_mean"]})
        print(f"{name:>10}: severity {s['stick_slip_severity']:.3f}, bit stuck {100 * s['bit_stuck_fraction']:.1f} %",
              file=sys.stderr)

    measured = None
    if args.measure:
        measured = {}
        for name, c in controllers.items():
            fs = [0.1, 0.3, 1.0]
            measured[name] = (fs, [R.measure_reflectivity(c, f, topdrive_inertia=c.parameters["controller.topdrive_inertia"],
                                                          pipe_outer_diameter=params.get("pipe.outer_diameter", 0.127),
                                                          pipe_inner_diameter=params.get("pipe.inner_diameter", 0.10861))
                                   for f in fs])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 10))
    for name, res in runs.items():
        axes[0].plot(res.time, ds.metrics.rpm(res["bit.speed"]), lw=0.8, label=name)
        axes[1].plot(res.time, res["topdrive.torque"] / 1e3, lw=0.8, label=name)
    axes[0].set_ylabel("bit speed [RPM]")
    axes[1].set_ylabel("surface torque [kN·m]")
    axes[1].set_xlabel("time [s]")
    for ax in axes[:2]:
        ax.axvspan(*window, color="0.9", zorder=0)
        ax.legend(fontsize="small", loc="upper right")
        ax.grid(alpha=0.3)
    f1 = C.Controller.string_properties(params, case.sections)["fundamental_frequency"]
    R.plot_reflectivity(controllers, np.logspace(-2, np.log10(0.5 / args.sample_period), 400), ax=axes[2],
                        measured=measured)
    axes[2].axvline(f1, color="0.5", ls=":", lw=1)
    axes[2].set_title(f"reflectivity (dotted: fundamental frequency {f1:.3f} Hz)", fontsize="small")
    fig.suptitle(f"{case.name}: three top-drive controllers at {args.rpm:g} RPM", fontsize="medium")
    fig.tight_layout()
    fig.savefig(args.out / "compare_controllers.png", dpi=120)

    keys = list(rows[0])
    with open(args.out / "severity.csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(str(r[k]) if isinstance(r[k], str) else f"{r[k]:.6g}" for k in keys) + "\n")
    md = [f"| controller | stick-slip severity | bit stuck | mean bit speed [RPM] |", "|---|---:|---:|---:|"]
    md += [f"| {r['controller']} | {r['stick_slip_severity']:.3f} | {100 * r['bit_stuck_fraction']:.1f} % | "
           f"{r['bit_speed_mean_rpm']:.1f} |" for r in rows]
    (args.out / "severity.md").write_text(f"Window {window[0]:g}-{window[1]:g} s, {case.name}\n\n" + "\n".join(md) + "\n")
    print("\n".join(md))
    print(json.dumps({"figure": str(args.out / "compare_controllers.png"), "table": str(args.out / "severity.csv")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
