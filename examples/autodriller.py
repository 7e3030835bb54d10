"""The autodriller on the regenerative bit, in one figure (docs/controllers.md).

    python examples/autodriller.py [output_dir]

Runs examples/cosim/autodriller_soft_torque.toml (DrillString + TopDriveController SoftTorque + AutoDriller
FMUs, the default undamped string at 30 RPM holding 50 kN) and, for contrast, the same string fed at a
prescribed 30 m/h, and writes autodriller.png: weight on bit, rate of penetration, rotary speed and
surface torque against time. Prints the means over the second half of the run.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import drillstring as ds  # noqa: E402
from drillstring import cosim  # noqa: E402
from drillstring.tomlfile import read_toml  # noqa: E402

HERE = Path(__file__).resolve().parent
SYSTEM = HERE / "cosim" / "autodriller_soft_torque.toml"
RPM = 30.0 / np.pi  # rad/s → RPM
MPH = 3600.0        # m/s → m/h


def running_mean(x, n):
    """Mean over the last n samples (the first n−1 over what there is)."""
    c = np.cumsum(np.insert(np.asarray(x, dtype=float), 0, 0.0))
    k = np.arange(1, len(x) + 1)
    lo = np.maximum(0, k - n)
    return (c[k] - c[lo]) / (k - lo)


def main(out_dir="."):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    system, sim = cosim.load_system(SYSTEM)
    sim.pop("output", None)
    res = system.simulate(**sim)
    t = res.time
    doc = read_toml(SYSTEM, "system file")
    string = {**next(f for f in doc["fmu"] if f["name"] == "string")["start_values"], "topdrive.mode": 1}
    fed = ds.simulate(string, t_end=float(t[-1]), output_interval=0.05,
                      inputs={"hoist.velocity": 30.0 / MPH, "topdrive.speed_command": np.pi})

    window = int(round(10.0 / (t[1] - t[0])))  # 10 s running means
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    wob = res["string.bit.weight"]
    ax[0].plot(t, wob / 1e3, color="0.8", lw=0.5, label="bit (instantaneous)")
    ax[0].plot(t, running_mean(wob, window) / 1e3, color="C0", label="bit, 10 s mean")
    ax[0].plot(t, res["driller.autodriller.weight_on_bit"] / 1e3, color="C2", lw=0.8,
               label="rig measure H_off − H, filtered")
    ax[0].plot(fed["time"], running_mean(fed["bit.weight"], 200) / 1e3, color="C3", ls="--",
               label="prescribed feed 30 m/h, 10 s mean")
    ax[0].axhline(50.0, color="k", lw=0.8, ls=":", label="set-point")
    ax[0].set_ylim(0, 250)
    ax[0].set_ylabel("WOB [kN]")
    ax[0].legend(fontsize=8, loc="upper left", ncol=2)
    ax[1].plot(t, running_mean(res["string.bit.rate_of_penetration"], window) * MPH, color="C0",
               label="bit ROP, 10 s mean")
    ax[1].plot(t, res["driller.hoist.velocity"] * MPH, color="C1", lw=0.8, label="block velocity (autodriller)")
    ax[1].set_ylabel("ROP [m/h]")
    ax[1].legend(fontsize=8, loc="upper left")
    ax[2].plot(t, res["string.bit.speed"] * RPM, color="C0", lw=0.5, label="bit")
    ax[2].plot(t, res["string.topdrive.speed"] * RPM, color="C1", lw=0.8, label="top drive (SoftTorque)")
    ax[2].set_ylabel("speed [RPM]")
    ax[2].legend(fontsize=8, loc="upper left")
    ax[3].plot(t, res["string.topdrive.torque"] / 1e3, color="C0", lw=0.5, label="surface torque")
    ax[3].plot(t, res["driller.autodriller.torque"] / 1e3, color="C2", lw=0.8, label="filtered (autodriller)")
    ax[3].axhline(8.0, color="k", lw=0.8, ls=":", label="torque limit")
    ax[3].set_ylabel("torque [kN·m]")
    ax[3].set_xlabel("time [s]")
    ax[3].legend(fontsize=8, loc="upper left")
    fig.suptitle("Autodriller holding 50 kN on the regenerative bit, default string at 30 RPM")
    fig.tight_layout()
    fig.savefig(out / "autodriller.png", dpi=80)
    late = t > t[-1] / 2
    fed_late = fed["time"] > t[-1] / 2
    print(f"second half: WOB {wob[late].mean() / 1e3:.1f} kN (set-point 50), "
          f"ROP {res['string.bit.rate_of_penetration'][late].mean() * MPH:.1f} m/h, "
          f"bit off bottom {res['string.bit.off_bottom'][late].mean():.0%}, "
          f"prescribed feed: WOB {fed['bit.weight'][fed_late].mean() / 1e3:.0f} kN")
    print(f"wrote {out / 'autodriller.png'}")


if __name__ == "__main__":
    main(*sys.argv[1:])
