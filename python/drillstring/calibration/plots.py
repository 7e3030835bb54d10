"""Figures of replay and calibration: measured against simulated, and the misfit against each parameter.

Speeds are shown in RPM and torques in kN·m (the package's plotting convention); the data stay SI.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from .. import metrics
from ..table import variable


def _display(name: str, values: np.ndarray):
    unit = variable(name).unit
    if unit == "rad/s":
        return metrics.rpm(values), "rpm"
    if unit in ("N.m", "N"):
        return np.asarray(values) / 1e3, "k" + unit
    return np.asarray(values), unit


def _figure(rows: int, sharex: bool = True):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, 1, figsize=(10, 2.8 * rows + 0.6), sharex=sharex, squeeze=False)
    return plt, fig, axes[:, 0]


def plot_replay(rep, path: Path, title: str = "replay") -> Path:
    """Measured and simulated for each compared channel, with the features of both in the legend."""
    names = list(rep.comparisons)
    plt, fig, axes = _figure(len(names))
    sev = rep.severity()
    for ax, name in zip(axes, names):
        c = rep.comparisons[name]
        m, unit = _display(name, c.measured)
        mask = (rep.result.time >= rep.window[0]) & (rep.result.time <= rep.window[1])
        s, _ = _display(name, rep.result[name][mask])  # the run at its own resolution, not at the stamps
        ax.plot(c.time, m, ".", ms=2, color="0.4", label="measured")
        noise = c.noise_rms / max(np.sqrt(np.mean(c.measured ** 2)), 1e-300)
        ax.plot(rep.result.time[mask], s, "-", lw=1.0, color="C3",
                label=f"simulated (rms misfit {c.rms_relative * 100:.2g} %, noise {noise * 100:.2g} %)")
        ax.set_ylabel(f"{name} [{unit}]")
        ax.legend(loc="upper left", fontsize=8)
        ax.grid(alpha=0.3)
    sev_text = ", ".join(f"{k} {v:.2f}" for k, v in sev.items() if v is not None)
    axes[0].set_title(f"{title}: stick-slip severity {sev_text}" if sev_text else title)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def plot_misfit_profiles(names: Sequence[str], profiles: dict, fitted: dict, path: Path) -> Path:
    """Misfit (sum of squared scaled residuals) along each parameter through the fit, the others fixed."""
    plt, fig, axes = _figure(len(names), sharex=False)
    for ax, name in zip(axes, names):
        xs, costs = profiles[name]
        ax.plot(xs, costs, "o-", ms=3)
        ax.axvline(fitted[name], color="C3", lw=1, label=f"fitted {fitted[name]:.4g}")
        ax.set_ylabel("misfit")
        ax.set_xlabel(f"{name} [{variable(name).unit}]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
