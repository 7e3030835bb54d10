"""The regenerative bit (bit.model 2) and the reduced models, in figures.

    python examples/regenerative_bit.py [output_dir]

1. regenerative_bit_cases.png: bit speed and weight on bit for steady drilling, on-bottom stick-slip at a
   lower rotary speed, and bit bouncing at a larger axial gain (cutter ratio), default string.
2. lumped_vs_distributed.png: |ω_bit/ω_top| of the distributed string (transfer matrices, clamped top) against
   lumped 1-, 2- and 10-DOF chains built from the same string description (seed 000: "lumped models have
   limited applicability").
3. neutral_vs_distributed.png: the neutral-type delay model of seed 002 beside the distributed solver at the
   seed-002 stick-slip case.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import drillstring as ds  # noqa: E402
from drillstring import _core  # noqa: E402
from drillstring.reduced import NeutralModel, lumped_chain  # noqa: E402

BASE = {"topdrive.mode": 1, "axial.enabled": 1, "bit.model": 2, "damping.viscous": 0.5,
        "damping.axial_viscous": 0.5, "bit.cutter_ratio": 0.1}
# Seed 002 (Saldivar & Mondié), as in examples/saldivar_mondie.toml.
SALDIVAR_MONDIE = {"topdrive.mode": 2, "topdrive.coupling_damping": 2000.0, "pipe.length": 1172.0,
                   "bha.length": 0.0, "pipe.outer_diameter": 0.127, "pipe.inner_diameter": 0.108568,
                   "material.density": 7983.193277, "bit.inertia": 89.0, "bit.model": 1, "bit.radius": 0.155575,
                   "bit.viscous_damping": 0.03, "bit.coulomb_friction_coefficient": 0.5,
                   "bit.static_friction_coefficient": 0.8, "bit.friction_decay": 0.9, "solver.cell_length": 2.0}


def distributed_speed_response(sections, omega, bit_inertia=0.0):
    """ω_bit/ω_top of the distributed string with the top speed prescribed, by transfer matrices."""
    out = np.empty(len(omega), dtype=complex)
    for i, w in enumerate(omega):
        s = 1j * w
        m = np.eye(2, dtype=complex)  # [τ, ω](x) = m·[τ, ω](0)
        for sec in sections:
            z, t = sec["impedance"], sec["travel_time"]
            m = np.array([[np.cosh(s * t), -z * np.sinh(s * t)], [-np.sinh(s * t) / z, np.cosh(s * t)]]) @ m
        # bit: τ(L) = I_B·s·ω(L); unknown τ(0) with ω(0) = 1
        a = m[0, 0] - bit_inertia * s * m[1, 0]
        b = m[0, 1] - bit_inertia * s * m[1, 1]
        tau0 = -b / a
        out[i] = m[1, 0] * tau0 + m[1, 1]
    return out


def main(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    cases = [("steady: 10 rad/s, ζ = 0.1", {}, 10.0), ("stick-slip: 3 rad/s", {}, 3.0),
             ("bouncing: ζ = 1.0", {"bit.cutter_ratio": 1.0}, 10.0)]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for label, extra, w0 in cases:
        res = _core.Core({**BASE, "initial.speed": w0, **extra}).run(
            40.0, 0.005, {"hoist.velocity": 0.005, "topdrive.speed_command": w0})
        axes[0].plot(res["time"], res["bit.speed"], lw=0.8, label=label)
        axes[1].plot(res["time"], res["bit.weight"] / 1e3, lw=0.8, label=label)
    axes[0].set_ylabel("bit speed [rad/s]")
    axes[1].set_ylabel("weight on bit [kN]")
    axes[1].set_yscale("symlog", linthresh=10.0)
    axes[1].set_xlabel("time [s]")
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle("Regenerative bit (bit.model 2): default string, v0 = 5 mm/s")
    fig.tight_layout()
    fig.savefig(out_dir / "regenerative_bit_cases.png", dpi=120)

    secs = ds.sections_of({})
    omega = np.linspace(0.05, 40.0, 2000)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.semilogy(omega, np.abs(distributed_speed_response(secs, omega)), "k", lw=1.5, label="distributed")
    for n in (1, 2, 10):
        chain = lumped_chain({}, n)
        ax.semilogy(omega, np.abs(chain.speed_response(omega, damping=0.0)) + 1e-12, lw=0.9, label=f"lumped {n}-DOF")
    ax.set_ylim(1e-3, 1e3)
    ax.set_xlabel("angular frequency [rad/s]")
    ax.set_ylabel("|ω_bit / ω_top|")
    ax.set_title("Default string, clamped top, undamped")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "lumped_vs_distributed.png", dpi=120)

    neutral = NeutralModel.from_parameters(SALDIVAR_MONDIE).simulate(60.0, 10.0, 97347.0, steps_per_round_trip=1200,
                                                                      output_interval=0.005)
    dist = _core.Core(SALDIVAR_MONDIE).run(60.0, 0.005, {"topdrive.speed_command": 10.0, "bit.weight_on_bit": 97347.0})
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(dist["time"], dist["bit.speed"], "k", lw=1.2, label="distributed (2 m cells)")
    ax.plot(neutral["time"], neutral["bit.speed"], "r--", lw=0.8, label="neutral-type model (h = 2T/1200)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("bit speed [rad/s]")
    ax.set_title("Seed 002 stick-slip: W = 97,347 N, Ω = 10 rad/s")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "neutral_vs_distributed.png", dpi=120)
    print("wrote", *(str(out_dir / f) for f in ("regenerative_bit_cases.png", "lumped_vs_distributed.png",
                                               "neutral_vs_distributed.png")))


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("examples") / "figures")
