"""No sublattice artifacts: the end outputs of the Courant-1 grid carry no power at the top of the band.

The full Courant-1 grid holds two interleaved solutions (j + n even, j + n odd) that only a lumped inertia
couples; with no bit inertia (the default) they drift apart in chaotic stick-slip and the bit speed and the
surface torque alternate from step to step (docs/numerics.md, "One sublattice"). The core computes one of them.
Here, on the off-bottom case of examples/off_bottom_aarsnes_shor.toml with bit.inertia 0, in sustained
stick-slip over 200 s, the power of bit.speed and topdrive.torque in the top tenth of the resolved band (the
outputs sampled at every step) stays below 1e-3 of the total for every top mode, with axial waves too, at 10, 5
and 2.5 m cells. (On the full grid it was 0.4–40 %.)
"""
from __future__ import annotations

import numpy as np
import pytest

import drillstring as ds
from drillstring import _core
from drillstring import controllers as C

RPM40 = 40.0 * 2.0 * np.pi / 60.0
OFF_BOTTOM = {
    "bit.model": 0, "bit.inertia": 0.0, "pipe.length": 2100.0, "pipe.outer_diameter": 0.127,
    "pipe.inner_diameter": 0.10861, "bha.length": 400.0, "bha.outer_diameter": 0.2032, "bha.inner_diameter": 0.0714,
    "material.density": 7850.0, "material.shear_modulus": 79.3e9, "mud.density": 1200.0,
    "well.inclination": 1.2217304763960306, "side_friction.static_coefficient": 0.45,
    "side_friction.dynamic_coefficient": 0.225, "side_friction.transition_speed": 0.5, "damping.viscous": 0.005,
    "initial.speed": RPM40,
}
T_END, SETTLE = 200.0, 20.0


def top_band_fraction(x, skip):
    """Power in the top tenth of the resolved band over the total (mean removed, Hann window)."""
    x = np.asarray(x[skip:], float)
    x = x - x.mean()
    power = np.abs(np.fft.rfft(x * np.hanning(len(x)))) ** 2
    return power[int(0.9 * len(power)):].sum() / power.sum()


def run(mode, cell, axial):
    p = dict(OFF_BOTTOM, **{"solver.cell_length": cell, "topdrive.mode": mode})
    if axial:  # running in at 0.1 m/s: axial waves and friction coupled to the rotation
        p.update({"axial.enabled": 1, "side_friction.coupling": 1})
    if mode == 0:  # a stiff PI (Aarsnes & Shor's tuning) on a 2,900 kg·m² top drive, every solver step
        p["topdrive.inertia"] = 2900.0
        zeta = ds.sections_of(p)[0]["impedance"]
        ctrl = C.StiffPI(zeta, 2900.0, kp=38e3, ki=1e5, sample_period=0.01)
        res = C.closed_loop(ctrl, p, t_end=T_END, setpoint=RPM40,
                            inputs={"hoist.velocity": 0.1} if axial else None)
        dt = res.time[1] - res.time[0]
        return {k: np.asarray(res[k]) for k in ("bit.speed", "topdrive.torque", "bit.stuck")}, dt
    if mode == 2:
        p["topdrive.coupling_damping"] = 20e3
    core = _core.Core(p)
    core.set_input("topdrive.speed_command", RPM40)
    if axial:
        core.set_input("hoist.velocity", 0.1)
    return core.run(T_END, core.dt), core.dt


CASES = [(mode, cell, False) for mode in (0, 1, 2) for cell in (10.0, 5.0, 2.5)]
CASES += [(1, cell, True) for cell in (10.0, 5.0)]  # coupled axial friction is slow at 2.5 m (benchmarks/)


@pytest.mark.parametrize("mode,cell,axial", CASES)
def test_end_outputs_have_no_power_at_the_top_of_the_band(mode, cell, axial):
    res, dt = run(mode, cell, axial)
    skip = int(SETTLE / dt)
    stuck = np.mean(np.asarray(res["bit.stuck"])[skip:])
    assert 0.02 < stuck < 0.98, f"not stick-slip (bit stuck {stuck:.0%} of the time)"
    for name in ("bit.speed", "topdrive.torque"):
        fraction = top_band_fraction(res[name], skip)
        assert fraction < 1e-3, f"{name}: {fraction:.2e} of the power in the top tenth of the band"
