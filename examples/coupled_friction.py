"""Side friction coupled between rotation and axial motion (side_friction.coupling), in figures.

    python examples/coupled_friction.py [output_dir] [--quick]

With ``axial.enabled = 1`` and ``side_friction.coupling = 1`` (the default) the side friction at a contact
opposes the resultant sliding velocity u = (r·ω, v) of the pipe surface, so its magnitude is shared between
the circumferential and the axial direction (docs/numerics.md, "Axial side friction, coupled to the
torsional one"). Writes into output_dir (default out/coupled_friction):

1. coupled_friction_drag_torque.png: a 2,000 m string of 5 in drill pipe run into a 0.8 rad (46 deg) well at
   0.1 and 0.3 m/s while rotating at a prescribed 0-120 RPM. Simulated steady axial drag
   (side_friction.axial_force) and side-friction torque (points) beside the resultant-velocity law
   F_d·v/|u| and C_d·r|Ω|/|u|, |u| = sqrt((rΩ)² + v²) (lines), and the independent laws of
   side_friction.coupling 0 (full F_d and C_d, dashed). This is the well-known effect that rotating the pipe
   reduces the axial drag while running in or pulling out, at the price of the torque.
   Prints the largest relative difference between simulated and analytic values (round-off level).
2. coupled_friction_stick_slip.png: the off-bottom stick-slip case examples/off_bottom_aarsnes_shor.toml with
   axial dynamics, the string held still or run in at 0.02 and 0.05 m/s, for coupling 1 and 0. While the
   string slides axially the contact speed never falls to zero, so the velocity weakening of the side
   friction (static -> dynamic over r·ω_c, ω_c = side_friction.transition_speed) is lost and the torsional
   stick-slip dies out once v exceeds about r·ω_c (0.032 m/s on the drill pipe, 0.051 m/s on the
   collars). With coupling 0 the axial motion does not touch the torsion. Prints stuck fraction and
   severity over 60-120 s.

``--quick`` runs fewer points and shorter runs (a few seconds; used by tests/examples/test_coupled_friction_script.py).
Everything is SI inside; RPM appears only on figure axes and in printed tables.

A string of several sections (pipe over collars) follows the same law per section; there the simulated
values differ from the section-wise analytic sums by about 1e-3 (the node at the section boundary), so the
comparison here uses a uniform string.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

import drillstring as ds  # noqa: E402
from drillstring import _core  # noqa: E402

HERE = Path(__file__).resolve().parent
G = 9.80665  # m/s², as in the core

# Figure 1: uniform 5 in drill pipe, prescribed top speed and hoist velocity, bit off bottom.
INCLINATION = 0.8  # rad
DRAG_STRING = {"topdrive.mode": 1, "axial.enabled": 1, "axial.top_mode": 0, "bit.model": 0,
               "well.inclination": INCLINATION, "pipe.length": 2000.0, "bha.length": 0.0,
               "pipe.outer_diameter": 0.127, "pipe.inner_diameter": 0.10861, "mud.density": 1200.0,
               "side_friction.static_coefficient": 0.3, "side_friction.dynamic_coefficient": 0.25,
               "damping.viscous": 0.5, "damping.axial_viscous": 0.5}
RUN_IN_SPEEDS = (0.1, 0.3)  # m/s, downward positive
RPM_FULL = (0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 120.0)
RPM_QUICK = (0.0, 15.0, 60.0, 120.0)

# Figure 2: the off-bottom stick-slip case with axial dynamics.
STICK_SLIP_CASE = HERE / "off_bottom_aarsnes_shor.toml"
HOIST_SPEEDS = (0.0, 0.02, 0.05)  # m/s


def string_constants(params):
    """Contact radius r [m], dynamic axial drag capacity F_d [N] and dynamic torque C_d = F_d·r [N·m]."""
    p = {**ds.defaults(), **params}
    (sec,) = ds.sections_of(params)
    area = math.pi / 4 * (sec["outer_diameter"] ** 2 - sec["inner_diameter"] ** 2)
    normal = (sec["density"] - p["mud.density"]) * G * area * math.sin(p["well.inclination"]) * sec["length"]
    r = sec["outer_diameter"] / 2
    drag_d = p["side_friction.dynamic_coefficient"] * normal
    return r, drag_d, drag_d * r


def analytic_drag_torque(r, drag_d, v, omega):
    """Resultant-velocity law: drag F_d·v/|u| [N] (upward positive for v > 0) and torque C_d·r|Ω|/|u| [N·m]."""
    u = np.hypot(r * np.asarray(omega, dtype=float), v)
    return drag_d * v / u, drag_d * r * r * np.abs(omega) / u


def steady_drag_torque(params, v, omega, t_end):
    """Last sample of side_friction.axial_force [N] and side_friction.torque [N·m] after t_end [s]."""
    res = _core.Core({**params, "initial.speed": omega}).run(
        t_end, 0.1, {"topdrive.speed_command": omega, "hoist.velocity": v})
    return float(res["side_friction.axial_force"][-1]), float(res["side_friction.torque"][-1])


def drag_torque_sweep(quick=False):
    """Simulate the steady drag and torque for coupling 1 and 0; compare coupling 1 with the analytic law.

    Returns a dict with rpm, omega [rad/s], per run-in speed v the simulated arrays ``drag[c][v]``,
    ``torque[c][v]`` (c = coupling 1, 0), the constants r, F_d, C_d and ``max_relative_difference``
    (largest |sim − analytic|/|analytic| of coupling 1; where the analytic value is 0 — the torque at
    0 RPM — |sim| relative to C_d).
    """
    rpm = np.array(RPM_QUICK if quick else RPM_FULL)
    omega = ds.metrics.rad_per_s(rpm)
    t_end = 50.0 if quick else 60.0
    r, drag_d, torque_d = string_constants(DRAG_STRING)
    drag = {1: {}, 0: {}}
    torque = {1: {}, 0: {}}
    worst = 0.0
    for v in RUN_IN_SPEEDS:
        for coupling in (1, 0):
            params = {**DRAG_STRING, "side_friction.coupling": coupling}
            sim = np.array([steady_drag_torque(params, v, w, t_end) for w in omega])
            drag[coupling][v], torque[coupling][v] = sim[:, 0], sim[:, 1]
        a_drag, a_torque = analytic_drag_torque(r, drag_d, v, omega)
        for s, a, scale in ((drag[1][v], a_drag, drag_d), (torque[1][v], a_torque, torque_d)):
            den = np.where(np.abs(a) > 0.0, np.abs(a), scale)
            worst = max(worst, float(np.max(np.abs(s - a) / den)))
    return {"rpm": rpm, "omega": omega, "drag": drag, "torque": torque, "r": r, "drag_d": drag_d,
            "torque_d": torque_d, "max_relative_difference": worst, "t_end": t_end}


def plot_drag_torque(sweep, out_dir: Path) -> Path:
    r, drag_d, torque_d = sweep["r"], sweep["drag_d"], sweep["torque_d"]
    rpm_line = np.linspace(0.0, max(sweep["rpm"]), 400)
    omega_line = ds.metrics.rad_per_s(rpm_line)
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(11, 4.8))
    colours = {RUN_IN_SPEEDS[0]: "tab:blue", RUN_IN_SPEEDS[1]: "tab:red"}
    independent_marker = {RUN_IN_SPEEDS[0]: "x", RUN_IN_SPEEDS[1]: "+"}
    for v in RUN_IN_SPEEDS:
        c = colours[v]
        a_drag, a_torque = analytic_drag_torque(r, drag_d, v, omega_line)
        for ax, analytic, key, scale in ((ax_d, a_drag, "drag", 1e3), (ax_t, a_torque, "torque", 1e3)):
            ax.plot(rpm_line, analytic / scale, color=c, lw=1.3)
            ax.plot(sweep["rpm"], sweep[key][1][v] / scale, "o", color=c, ms=5, mfc="none")
            ax.plot(sweep["rpm"], sweep[key][0][v] / scale, ls="--", marker=independent_marker[v], color="0.25",
                    ms=6, lw=0.9)
    handles = [Line2D([], [], color=colours[v], lw=4, label=f"v = {v:g} m/s") for v in RUN_IN_SPEEDS]
    common = [Line2D([], [], color="k", ls="none", marker="o", mfc="none", label="simulated, coupling 1"),
              Line2D([], [], color="0.25", ls="--", marker="x", label="simulated, coupling 0 (x, +)")]
    legends = {ax_d: handles + [Line2D([], [], color="k", lw=1.3, label="analytic F_d·v/|u|")] + common,
               ax_t: handles + [Line2D([], [], color="k", lw=1.3, label="analytic C_d·r|Ω|/|u|")] + common}
    ax_d.set_ylim(0.0, 1.12 * drag_d / 1e3)
    ax_t.set_ylim(0.0, 1.12 * torque_d / 1e3)
    ax_d.set_ylabel("axial drag, side_friction.axial_force [kN]")
    ax_t.set_ylabel("side-friction torque [kN·m]")
    sec = ax_d.secondary_yaxis("right", functions=(lambda y: 100.0 * y * 1e3 / drag_d,
                                                   lambda p: p * drag_d / 1e3 / 100.0))
    sec.set_ylabel("% of the non-rotating drag F_d")
    sec_t = ax_t.secondary_yaxis("right", functions=(lambda y: 100.0 * y * 1e3 / torque_d,
                                                     lambda p: p * torque_d / 1e3 / 100.0))
    sec_t.set_ylabel("% of the torque without axial motion C_d")
    for ax in (ax_d, ax_t):
        ax.set_xlabel("top-drive speed [RPM]")
        ax.set_xlim(-2.0, max(sweep["rpm"]) + 2.0)
        ax.grid(alpha=0.3)
    ax_d.legend(handles=legends[ax_d], fontsize=7.5, loc="upper right", bbox_to_anchor=(1.0, 0.87))
    ax_t.legend(handles=legends[ax_t], fontsize=7.5, loc="lower right")
    ax_d.set_title("Running in: rotation reduces the axial drag", fontsize=10)
    ax_t.set_title("... and running in reduces the rotating torque", fontsize=10)
    L = DRAG_STRING["pipe.length"]
    fig.suptitle(f"{L:,.0f} m of 5 in drill pipe, inclination {INCLINATION:g} rad "
                 f"({math.degrees(INCLINATION):.0f}°), μ_d = {DRAG_STRING['side_friction.dynamic_coefficient']:g}: "
                 f"F_d = {drag_d / 1e3:.1f} kN, C_d = {torque_d / 1e3:.2f} kN·m;  |u| = sqrt((rΩ)² + v²), "
                 f"r = {r:.4f} m", fontsize=10)
    fig.tight_layout()
    path = out_dir / "coupled_friction_drag_torque.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def stick_slip_runs(quick=False):
    """Run the off-bottom case with axial dynamics for each hoist speed and coupling.

    Returns (runs, rows, window): runs[(coupling, v)] the Result, rows the table entries (dicts with
    coupling, hoist_velocity, bit_stuck_fraction, stick_slip_severity, bit_speed_min/mean_rpm) over the
    window (60-120 s; 30-60 s in quick mode, where the runs end at 60 s).
    """
    case = ds.load_case(STICK_SLIP_CASE)
    t_end = 60.0 if quick else case.t_end
    window = (30.0, 60.0) if quick else tuple(case.analysis_window)
    base = dataclasses.replace(case, t_end=t_end, parameters={**case.parameters, "axial.enabled": 1},
                               profile_times=None)
    runs, rows = {}, []
    for coupling in (1, 0):
        for v in HOIST_SPEEDS:
            c = dataclasses.replace(base, parameters={**base.parameters, "side_friction.coupling": coupling},
                                    inputs={**base.inputs, "hoist.velocity": v})
            res = c.run()
            s = res.summary(window)
            runs[(coupling, v)] = res
            rows.append({"coupling": coupling, "hoist_velocity": v, "bit_stuck_fraction": s["bit_stuck_fraction"],
                         "stick_slip_severity": s["stick_slip_severity"],
                         "bit_speed_min_rpm": s["bit_speed_min_rpm"], "bit_speed_mean_rpm": s["bit_speed_mean_rpm"]})
    return runs, rows, window


def plot_stick_slip(runs, rows, window, out_dir: Path) -> Path:
    case = ds.load_case(STICK_SLIP_CASE)
    wc = case.parameters["side_friction.transition_speed"]
    band = " / ".join(f"{sec['outer_diameter'] / 2 * wc:.3f} m/s ({sec['name']})"
                      for sec in ds.sections_of(case.parameters))
    fig, axes = plt.subplots(len(HOIST_SPEEDS), 2, figsize=(11, 7), sharex=True, sharey=True)
    by_key = {(row["coupling"], row["hoist_velocity"]): row for row in rows}
    for j, coupling in enumerate((1, 0)):
        for i, v in enumerate(HOIST_SPEEDS):
            ax = axes[i, j]
            res = runs[(coupling, v)]
            row = by_key[(coupling, v)]
            ax.plot(res.time, ds.metrics.rpm(res["topdrive.speed"]), color="0.6", lw=0.8, ls="--",
                    label="top drive")
            ax.plot(res.time, ds.metrics.rpm(res["bit.speed"]), color="tab:blue" if coupling else "tab:orange",
                    lw=0.8, label="bit")
            ax.axvspan(*window, color="0.92", zorder=0)
            state = "still" if v == 0.0 else f"run in at {v:g} m/s"
            ax.set_title(f"coupling {coupling}, string {state}: stuck {100 * row['bit_stuck_fraction']:.0f} %, "
                         f"severity {row['stick_slip_severity']:.2f}", fontsize=9)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel("speed [RPM]")
            if i == len(HOIST_SPEEDS) - 1:
                ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    fig.suptitle("Off-bottom stick-slip (examples/off_bottom_aarsnes_shor.toml, 40 RPM) with axial dynamics: "
                 f"running in removes it with coupled side friction\n"
                 f"velocity weakening over contact speeds up to r·ω_c = {band}; "
                 f"metrics over the shaded window {window[0]:g}-{window[1]:g} s", fontsize=10)
    fig.tight_layout()
    path = out_dir / "coupled_friction_stick_slip.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def run(out_dir: Path, quick=False) -> dict:
    """Make both figures in out_dir, print the tables; returns the numbers (see the two sweeps)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    sweep = drag_torque_sweep(quick)
    fig1 = plot_drag_torque(sweep, out_dir)
    print(f"Figure 1: F_d = {sweep['drag_d']:.1f} N, C_d = {sweep['torque_d']:.1f} N·m, r = {sweep['r']:.4f} m; "
          f"steady values after {sweep['t_end']:g} s")
    print(f"{'v [m/s]':>8} {'RPM':>6} {'drag c1 [kN]':>13} {'drag c0 [kN]':>13} {'torque c1 [kN·m]':>17} "
          f"{'torque c0 [kN·m]':>17}")
    for v in RUN_IN_SPEEDS:
        for k, rpm in enumerate(sweep["rpm"]):
            print(f"{v:8.2f} {rpm:6.0f} {sweep['drag'][1][v][k] / 1e3:13.3f} {sweep['drag'][0][v][k] / 1e3:13.3f} "
                  f"{sweep['torque'][1][v][k] / 1e3:17.4f} {sweep['torque'][0][v][k] / 1e3:17.4f}")
    print(f"max relative difference simulated vs analytic (coupling 1): {sweep['max_relative_difference']:.2e}")
    runs, rows, window = stick_slip_runs(quick)
    fig2 = plot_stick_slip(runs, rows, window, out_dir)
    print(f"\nFigure 2: off-bottom stick-slip, window {window[0]:g}-{window[1]:g} s")
    print(f"{'coupling':>8} {'hoist v [m/s]':>13} {'stuck [%]':>9} {'severity':>9} {'min [RPM]':>10} "
          f"{'mean [RPM]':>10}")
    for row in rows:
        print(f"{row['coupling']:8d} {row['hoist_velocity']:13.2f} {100 * row['bit_stuck_fraction']:9.1f} "
              f"{row['stick_slip_severity']:9.3f} {row['bit_speed_min_rpm']:10.2f} {row['bit_speed_mean_rpm']:10.2f}")
    print(f"\nwrote {fig1} {fig2} ({time.perf_counter() - t0:.1f} s)")
    return {"max_relative_difference": sweep["max_relative_difference"], "sweep": sweep, "stick_slip": rows,
            "window": window, "figures": [fig1, fig2]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output_dir", nargs="?", type=Path, default=Path("out") / "coupled_friction")
    ap.add_argument("--quick", action="store_true", help="fewer points and shorter runs (a few seconds)")
    args = ap.parse_args(argv)
    run(args.output_dir, quick=args.quick)
    return 0


if __name__ == "__main__":
    sys.exit(main())
