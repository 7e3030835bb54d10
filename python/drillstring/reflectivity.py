"""Top-drive reflectivity (seeds 000/001): analytic, plotted, and measured in simulation.

The top drive seen from the string is an impedance ``Z_L(s) = C(s) + I_TD·s`` (``−τ(0)/ω_TD`` for small
motions about the set-point); a torsional wave coming up the pipe (impedance ``ζ_p``) is reflected
with the coefficient ``(Z_L − ζ_p)/(Z_L + ζ_p)``, and the reflectivity is its modulus

    R(ω) = |(Z_L(jω) − ζ_p) / (Z_L(jω) + ζ_p)|.

Seed 001 concludes that R predicts how well a controller removes stick-slip: a stiff speed controller
reflects everything (R ≈ 1), the tuned PI (SoftTorque) has a minimum |K_p − ζ_p|/(K_p + ζ_p) at its
tuning frequency, ZTorque keeps R low over a wide band, limited by its high-pass (tracking) and by the
low-pass and delay of the torque measurement.

- :func:`reflectivity` — R(f) of a controller including its filters, delay and sampling (the discrete
  controller by its fundamental response through the zero-order hold), or the analog limit.
- :func:`plot_reflectivity` — R(f) of several controllers on one axis.
- :func:`measure_reflectivity` — the same quantity from a simulation: a long uniform pipe with a
  matched (non-reflecting) bit end carries a sinusoidal wave up to the top drive; the top torque and
  speed are split into the up-going ``β = τ − ζ_p·ω`` and down-going ``α = τ + ζ_p·ω`` waves, and R is
  the ratio of their amplitudes at the excitation frequency once the controller has settled.
"""

from __future__ import annotations

import math
from typing import Mapping, Optional, Sequence

import numpy as np

from .controllers import Controller, as_controller


def reflectivity(controller: Controller, frequency, continuous: bool = False) -> np.ndarray:
    """R at ``frequency`` [Hz] (scalar or array) of a core controller."""
    if not isinstance(controller, Controller):
        raise ValueError(f"controller: the analytic reflectivity needs a drillstring.controllers controller, "
                         f"got {type(controller).__name__} (measure_reflectivity works for any controller)")
    f = np.asarray(frequency, dtype=float)
    if np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("frequency: must be finite and > 0 [Hz]")
    return controller.reflectivity(f, continuous)


def plot_reflectivity(controllers: Mapping[str, Controller], frequency: Optional[Sequence[float]] = None, *,
                      ax=None, path=None, continuous: bool = False, measured: Optional[Mapping[str, tuple]] = None):
    """Plots R(f) of ``{label: controller}`` (log frequency axis); ``measured`` optionally adds points
    ``{label: (frequencies, values)}`` from :func:`measure_reflectivity`. Returns the axis; writes
    ``path`` if given."""
    import matplotlib
    if ax is None and path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    f = np.logspace(-2, 1, 400) if frequency is None else np.asarray(frequency, dtype=float)
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, c in controllers.items():
        line, = ax.semilogx(f, reflectivity(c, f, continuous), label=label)
        if measured and label in measured:
            fm, rm = measured[label]
            ax.semilogx(fm, rm, "o", color=line.get_color(), label=f"{label} (simulated)")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("reflectivity R")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    if path is not None:
        (fig or ax.figure).savefig(path, dpi=120, bbox_inches="tight")
    return ax


def _fit_amplitude(t: np.ndarray, x: np.ndarray, omega: float) -> complex:
    """Complex amplitude of ``x`` at ``omega`` by least squares on [cos, sin, 1, t]."""
    A = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t), t - t.mean()])
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    return complex(coef[0], -coef[1])


def measure_reflectivity(controller, frequency: float, *, topdrive_inertia: Optional[float] = None,
                         pipe_outer_diameter: float = 0.127, pipe_inner_diameter: float = 0.10861,
                         settle_time: float = 20.0, window: float = 8.0, amplitude: float = 1000.0,
                         cell_length: float = 10.0, return_details: bool = False):
    """R at ``frequency`` [Hz] measured in a simulation of ``controller`` (any controller: a core one,
    an object with ``step``, a callable) on top of a uniform pipe.

    The pipe is long enough that the wave train lasts ``settle_time + window`` seconds at the top; the
    bit end is a viscous damper equal to the pipe impedance, so nothing comes back down. The string
    starts with an up-going wave ``β = amplitude·sin(2πf t)`` (smoothly ramped in over two periods)
    heading for the top, the controller holds set-point 0. R is |α̂|/|β̂| over whole periods of the
    window after ``settle_time``. The top-drive inertia defaults to the controller's
    ``controller.topdrive_inertia``. Returns R (and a dict of the series with ``return_details``).
    """
    from .controllers import closed_loop
    from .geometry import sections_of
    from .simulator import Simulator

    f = float(frequency)
    if not (math.isfinite(f) and f > 0):
        raise ValueError(f"frequency: must be finite and > 0 [Hz], got {frequency!r}")
    ctrl = as_controller(controller)
    if isinstance(ctrl, Controller):  # a fresh copy: the measurement starts the controller from rest
        ctrl = ctrl.copy()
        ctrl.reset()
    if topdrive_inertia is None:
        if not isinstance(ctrl, Controller):
            raise ValueError("topdrive_inertia: give it for a controller that is not a drillstring controller")
        topdrive_inertia = ctrl.parameters["controller.topdrive_inertia"]
    omega = 2.0 * math.pi * f
    periods = max(1, int(math.ceil(window * f)))
    duration = settle_time + periods / f
    geometry = {"pipe.outer_diameter": pipe_outer_diameter, "pipe.inner_diameter": pipe_inner_diameter,
                "bha.length": 0.0}
    sec = sections_of({**geometry, "pipe.length": 1000.0})[0]
    zeta, c = sec["impedance"], sec["wave_speed"]
    length = c * (duration + 1.0)
    if length > 1e5:
        raise ValueError(f"settle_time + window = {duration:.3g} s needs a pipe of {length:.3g} m (at most 1e5 m): "
                         "shorten them")
    params = {**geometry, "topdrive.mode": 0, "topdrive.inertia": float(topdrive_inertia), "pipe.length": length,
              "bit.model": 1, "bit.viscous_damping": zeta, "bit.inertia": 0.0, "well.inclination": 0.0,
              "solver.cell_length": cell_length}
    sim = Simulator(params)
    dt = sim.dt
    state = sim.get_state()
    nseg = len(state.up)
    arrival = (np.arange(nseg) + 1) * dt  # b[j] reaches the top after j + 1 steps
    ramp = np.clip(arrival * f / 2.0, 0.0, 1.0)
    envelope = 0.5 - 0.5 * np.cos(np.pi * ramp)
    up = amplitude * envelope * np.sin(omega * arrival)
    sim.set_state(state.with_waves(down=np.zeros(nseg), up=up, speed=np.zeros(len(state.speed))))
    res = closed_loop(ctrl, simulator=sim, t_end=duration, setpoint=0.0)
    t = res.time
    tau, w = res["topdrive.torque"], res["topdrive.speed"]
    alpha, beta = tau + zeta * w, tau - zeta * w
    t_end = t[-1]
    mask = t >= t_end - periods / f
    a = _fit_amplitude(t[mask], alpha[mask], omega)
    b = _fit_amplitude(t[mask], beta[mask], omega)
    r = abs(a) / abs(b)
    if return_details:
        return r, {"time": t, "alpha": alpha, "beta": beta, "reflection": a / b, "incident": b, "reflected": a,
                   "pipe_impedance": zeta, "dt": dt}
    return r


__all__ = ["measure_reflectivity", "plot_reflectivity", "reflectivity"]
