"""One point of a sweep: its run and the metrics computed from it (``evaluate_point``, run on Dask workers)."""

from __future__ import annotations

import time
import traceback
from typing import Dict, Sequence

import numpy as np

from ..case import Case

__all__ = ["METRICS", "constant_input", "evaluate_point"]


def _needs(result, names: Sequence[str], metric: str):
    for n in names:
        if n in result.names:
            return np.asarray(result[n])
    raise ValueError(f"metric {metric!r}: needs one of the outputs {', '.join(names)} (axial dynamics), "
                     "which this build of the simulator does not have")


def _metric_functions():
    from .. import metrics as m

    return {
        "stick_slip_severity": lambda r, k: m.stick_slip_severity(r["bit.speed"][k]),
        "bit_stuck_fraction": lambda r, k: m.stuck_fraction(r["bit.speed"][k]),
        "bit_speed_mean": lambda r, k: float(np.mean(r["bit.speed"][k])),
        "bit_speed_min": lambda r, k: float(np.min(r["bit.speed"][k])),
        "bit_speed_max": lambda r, k: float(np.max(r["bit.speed"][k])),
        "surface_torque_mean": lambda r, k: float(np.mean(r["topdrive.torque"][k])),
        "string_stuck_fraction_mean": lambda r, k: float(np.mean(r["string.stuck_fraction"][k])),
        "bit_bounce_fraction": lambda r, k: float(np.mean(_needs(r, ("bit.off_bottom", "bit.bounce"),
                                                                 "bit_bounce_fraction")[k] > 0.5)),
        "rop": lambda r, k: float(np.mean(_needs(r, ("bit.rate_of_penetration", "bit.rop"), "rop")[k])),
    }


METRICS = tuple(_metric_functions().keys()) + ("growth_rate",)


def constant_input(case: Case, name: str) -> float:
    """The value of input ``name`` in ``case`` as a constant (a schedule's last value; 0 if unset)."""
    v = case.inputs.get(name, 0.0)
    if isinstance(v, dict):
        return float(v["values"][-1])
    return float(v)


def evaluate_point(base: Case, overrides: Dict[str, float], metrics: Sequence[str], start: str = "case",
                   perturbation: float = 0.05) -> dict:
    """Run one point; returns {"status": "ok", "metrics": {...}, "wall_time"} or {"status": "failed",
    "error": "..."}. Never raises for a failure of the point itself."""
    t0 = time.perf_counter()
    try:
        case = base.with_overrides(overrides)
        funcs = _metric_functions()
        if start == "case":
            res = case.run()
            from ..metrics import window_mask

            k = window_mask(res.time, case.window())
            out = {m: float(funcs[m](res, k)) for m in metrics}
        else:
            from ..analysis.stability import growth_of, perturbed_steady_state

            omega = constant_input(case, "topdrive.speed_command")
            weight = constant_input(case, "bit.weight_on_bit")
            sim, op = perturbed_steady_state(case.parameters, omega, weight, perturbation, case.sections)
            t_start = sim.time
            rec = sim._core.run(t_start + case.t_end, case.output_interval,
                                inputs={"topdrive.speed_command": omega, "bit.weight_on_bit": weight})
            tt = np.asarray(rec["time"]) - t_start
            window = case.window() or (0.0, case.t_end)
            k = (tt >= window[0] - 1e-12) & (tt <= window[1] + 1e-12)

            class _R:  # the minimal Result interface the metric functions use
                names = list(rec.keys())

                def __getitem__(self, n):
                    return np.asarray(rec[n])

            out = {}
            for m in metrics:
                out[m] = (growth_of(tt, np.asarray(rec["bit.speed"]) - op.bit_speed, kick=abs(perturbation))
                          if m == "growth_rate"
                          else float(funcs[m](_R(), k)))
        return {"status": "ok", "metrics": out, "wall_time": time.perf_counter() - t0}
    except Exception as e:  # recorded, not raised: one bad point must not lose the others
        return {"status": "failed", "error": f"{type(e).__name__}: {e}", "wall_time": time.perf_counter() - t0,
                "traceback": traceback.format_exc(limit=4)}
