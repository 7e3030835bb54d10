"""Well B of Aarsnes & Shor (2018) with the bit off bottom, as the peer's published code sets it up (issue 13): the
bit's stuck fraction is set by the friction law, not by the grid (docs/numerics.md, "Against the peer: creep and
the stuck fraction").

The case: 2,270 m of pipe over 230 m of collars, inclination 0 to 500 m, 60 deg at 1,600 m; side friction
mu 0.3, dynamic/static 0.65, omega_c 1.5 rad/s; a PI (38e3, 1e5) sampled every 0.01 s on a 2,900 kg.m2 top drive,
its set-point filtered to 40 RPM over 1 s; no bit inertia. The geometry is the peer's effective one: its collar
is transported at the pipe's wave speed and scattered at the joint with impedance ratio Jc*Gc/(Jp*Gp), with its
collar moment Jc as it computes it; its damping is 2*k_t*dt = 1/12 1/s at its own grid. Numbers are our
measurements (the peer's in the docs).

- Stick band: the stuck and creep fractions of start-up and the first three cycles (0-40 s) converge under
  refinement; from 10 to 5 m the error falls 15- to 35-fold, below that it stays at the few-1e-4 level that the
  controller's samples falling on different solver steps leave.
- Over 25 cycles the stuck fraction changes by under 1 % (of the time) from 10 to 5 m under either law, while
  the ramp gives about 5 % less than the band: the ramp brakes a re-sticking bit with less than C_s below omega_c,
  so its deceleration from 1 rad/s to rest lasts about a third longer.
"""
from __future__ import annotations

import numpy as np

from drillstring import _core

G_PIPE, G_COLLAR, RHO, GRAVITY = 61e9, 67e9, 7850.0, 9.81
MU, RATIO, OMEGA_C = 0.3, 0.65, 1.5
L_PIPE, L_COLLAR = 2270.0, 230.0
PIPE_OD, PIPE_ID = 0.146529, 0.123024
BHA = np.array([[48.70, 0.150473, 0.096207], [114.80, 0.187322, 0.098912],  # length, OD, ID [m]
                [56.70, 0.209550, 0.071438], [38.88, 0.247280, 0.123391]])
RPM40 = 40.0 * 2.0 * np.pi / 60.0


def well_b(cell, model):
    length, od, bore = BHA.T
    area = np.sum(length * np.pi / 4 * (od ** 2 - bore ** 2)) / length.sum()
    radius = np.sum(length * od / 2) / length.sum()
    # The peer's collar moment (it carries a factor pi), scaled by Gc/Gp: our collar at the pipe's G then has the
    # peer's wave speed and joint impedance ratio; its friction is scaled alike, so the speeds match the peer's.
    j_collar = np.pi * np.sum(length * np.pi / 32 * (od ** 4 - bore ** 4)) / length.sum() * G_COLLAR / G_PIPE
    collar_od = (32 * j_collar / np.pi + 0.07 ** 4) ** 0.25
    x_pipe = np.linspace(0.0, L_PIPE - 1e-3, 200)
    x_collar = np.linspace(L_PIPE + 1e-3, L_PIPE + L_COLLAR, 20)
    sin_inc = lambda x: np.sin(np.radians(np.interp(x, [0.0, 500.0, 1600.0], [0.0, 0.0, 60.0])))  # noqa: E731
    static = np.r_[GRAVITY * sin_inc(x_pipe) * RHO * np.pi / 4 * (PIPE_OD ** 2 - PIPE_ID ** 2) * PIPE_OD / 2 * MU,
                   GRAVITY * sin_inc(x_collar) * RHO * area * radius * MU * G_COLLAR / G_PIPE]
    profile = {"depth": list(np.r_[x_pipe, x_collar]), "static": list(static), "dynamic": list(RATIO * static)}
    sections = [{"name": "pipe", "length": L_PIPE, "outer_diameter": PIPE_OD, "inner_diameter": PIPE_ID},
                {"name": "collars", "length": L_COLLAR, "outer_diameter": collar_od, "inner_diameter": 0.07}]
    params = {"topdrive.mode": 0, "topdrive.inertia": 2900.0, "bit.model": 0, "bit.inertia": 0.0,
              "material.density": RHO, "material.shear_modulus": G_PIPE, "mud.density": 0.0,
              "side_friction.model": model, "side_friction.transition_speed": OMEGA_C,
              "damping.viscous": 1.0 / 12.0, "solver.cell_length": cell}
    return _core.Core(params, sections, profile)


def bit_speed(cell, model, t_end, h=0.01):
    """The bit speed at every solver step under the peer's sampled PI (its set-point filter and integrator)."""
    core = well_b(cell, model)
    setpoint = integral = 0.0
    out = [np.zeros(1)]
    for k in range(int(round(t_end / h))):
        setpoint += (RPM40 - setpoint) * h
        error = setpoint - core.get("topdrive.speed")
        core.set_input("topdrive.motor_torque", 38e3 * error + 1e5 * integral)
        integral += h * error
        out.append(np.asarray(core.run((k + 1) * h, core.dt)["bit.speed"])[1:])
    return np.abs(np.concatenate(out)), core.dt


def fractions(w):
    """Time fractions stuck (|w| < 1e-3 rad/s) and creeping (1e-3 to 1 rad/s), the issue's two measures."""
    return np.mean(w < 1e-3), np.mean((w >= 1e-3) & (w < 1.0))


def restick_durations(w, dt):
    """Time from 1 rad/s down to stuck of every slip that ends in a stick (the bit was above 1 rad/s before)."""
    band = np.where(w < 1e-3, 0, np.where(w < 1.0, 1, 2))
    edges = np.diff(np.r_[0, (band == 1).astype(int), 0])
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    return np.array([(b - a) * dt for a, b in zip(starts, ends)
                     if a > 0 and b < len(w) and band[a - 1] == 2 and band[b] == 0])


def test_stuck_and_creep_fractions_converge_under_refinement_with_the_stick_band():
    runs = {cell: fractions(bit_speed(cell, 1, 40.0)[0]) for cell in (10.0, 5.0, 2.5, 1.25)}
    ref = runs[1.25]
    assert 0.3 < ref[0] < 0.6 and ref[1] > 0.02, ref  # start-up, break-away and three stick-slip cycles
    for k, what in ((0, "stuck"), (1, "creep")):
        errors = {cell: abs(runs[cell][k] - ref[k]) for cell in (10.0, 5.0, 2.5)}
        assert max(errors[5.0], errors[2.5]) < 2e-3, (what, errors)
        assert errors[10.0] > 4.0 * max(errors[5.0], errors[2.5]), (what, errors)


def test_the_ramp_not_the_grid_gives_less_stuck_time_than_the_stick_band():
    stats = {}
    for cell in (10.0, 5.0):
        for model in (0, 1):
            w, dt = bit_speed(cell, model, 300.0)
            w = w[int(round(50.0 / dt)):]  # 25 cycles after the start-up
            stats[cell, model] = (*fractions(w), restick_durations(w, dt).mean())
    for cell in (10.0, 5.0):
        ramp, band = stats[cell, 0], stats[cell, 1]
        assert 0.36 < band[0] < 0.42, (cell, band)  # the peer's 37-39 % (docs/numerics.md)
        assert band[0] - ramp[0] > 0.03, (cell, band, ramp)
        # the ramp's friction falls from C_s at rest: below omega_c it brakes a re-sticking bit less than the band
        assert ramp[2] > 1.2 * band[2], (cell, band, ramp)
    for model in (0, 1):  # the grid moves the stuck fraction by less than the law does
        assert abs(stats[10.0, model][0] - stats[5.0, model][0]) < 0.015, (model, stats)
