"""The autodriller: the hoist controller that holds a weight on bit (WOB) or a rate of penetration (ROP).

Written once in the C++ core (``cpp/src/autodriller.cpp``) and used here and in the ``AutoDriller`` FMU.
Every sample period the autodriller measures

- the WOB as a rig computes it, ``W = H_off − H`` (the off-bottom hook load less the hook load; ``H_off``
  taken from the first sample unless ``autodriller.off_bottom_hook_load`` is given), or the downhole
  ``measured.weight_on_bit`` with ``autodriller.wob_source = 1``;
- the ROP as the bit depth difference over the sample period; and the surface torque;

low-pass filters them (``autodriller.filter_time``) and lets each active loop propose a block velocity
``K_p·e + R``, a PI whose reset ``R`` is the velocity actually applied, lagged by the loop's integral time
``K_p/K_i`` (external reset feedback). The most restrictive proposal wins (the WOB loop in mode 0, the
ROP loop in mode 1, the other set-point as a limit when it is > 0, the torque limiter when
``autodriller.torque_limit`` > 0), then the velocity limits and the rate limit apply. No loop winds up,
and a loop far from its limit proposes far above the applied velocity, so the noise of its measurement is
not selected.

:meth:`AutoDriller.for_string` tunes the gains from the string's axial stiffness ``k = EA/L`` and the
loop's delays (the axial round trip ``2L/c_a``, the bit's blade delay ``t_N = 2π/(N·ω)``, the sample
period and the filter), see :func:`tuning_for_string` and docs/controllers.md.

``step(t, measurements) -> hoist.velocity`` takes the names of the FMU's inputs (:data:`MEASUREMENTS`),
so an :class:`AutoDriller` runs in :func:`drillstring.controllers.closed_loop` (``autodriller=``) and in
``drillstring.cosim`` (``System.add_autodriller``). Errors are ``ValueError`` naming the parameter.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Optional

from . import _core
from .core_types import TableRowDict

# The AutoDriller's inputs, in table order (measured.weight_on_bit only with autodriller.wob_source 1).
MEASUREMENTS = ("setpoint.weight_on_bit", "setpoint.rate_of_penetration", "measured.hook_load", "measured.torque",
                "measured.bit_depth", "measured.weight_on_bit")
# Where each measurement comes from on the DrillString (its output names).
STRING_OUTPUTS = {"measured.hook_load": "hook.load", "measured.torque": "topdrive.torque",
                  "measured.bit_depth": "bit.depth", "measured.weight_on_bit": "bit.weight"}
OUTPUT = "hoist.velocity"
MODES = {0: "WOB", 1: "ROP"}
LOOPS = {-1: "none", 0: "WOB", 1: "ROP", 2: "torque"}
PREFIX = "autodriller."


def autodriller_variables() -> List[TableRowDict]:
    """The autodriller's variables (the AutoDriller FMU's table): name, causality, type, unit, description,
    start, min, max, min_inclusive."""
    return [TableRowDict(**v) for v in _core.autodriller_variables()]


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name}: must be a number, got bool")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None


def tuning_for_string(parameters: Optional[dict] = None, sections=None, *, rotary_speed: Optional[float] = None,
                      closed_loop_time: Optional[float] = None, sample_period: float = 0.1,
                      filter_time: float = 5.0) -> Dict[str, float]:
    """Gains for the string of ``parameters``/``sections`` (described as for ``drillstring.simulate``).

    The plant from block velocity to WOB is the string's axial spring ``k = 1/Σ L_i/(E_i·A_i)`` feeding
    the regenerative bit, which drills at ``V = (W − σal)/K_b`` with ``K_b = 2π·aζε/ω`` [N·s/m]: a first
    order lag ``W = K_b/(τ_b·s + 1)·v`` with ``τ_b = K_b/k``. The gains are Skogestad's SIMC rules for
    it with a closed-loop time ``τ_c``: ``wob_kp = τ_b/(K_b·τ_c) = 1/(k·τ_c)``, ``wob_ki =
    wob_kp/min(τ_b, 4τ_c)``; the ROP loop (``V = v/(τ_b·s + 1)``) ``rop_kp = τ_b/τ_c``, ``rop_ki =
    rop_kp/min(τ_b, 4τ_c)``; the torque limiter the WOB gains times ``2ζ/a`` (``dW/dτ`` of the cutting law).

    ω = ``rotary_speed`` [rad/s] (default ``initial.speed``, at least 1 rad/s); ``τ_c`` defaults to
    ``10·max(t_a, t_N, sample_period, filter_time)`` with ``t_a = Σ 2·L_i/c_i`` the axial round trip (the
    hook load sees the bit that late) and ``t_N = 2π/(N·ω)`` the blade delay. Returns the
    ``autodriller.*`` gains with ``sample_period`` and ``filter_time``, and (without the prefix)
    ``axial_stiffness`` k, ``bit_gain`` K_b, ``bit_time`` τ_b, ``axial_round_trip``, ``blade_delay`` and
    ``closed_loop_time``.
    """
    from .table import check_parameters, defaults
    from .geometry import sections_of

    params = check_parameters(parameters)
    full = {**defaults(), **params}
    compliance, round_trip = 0.0, 0.0
    for s in sections_of(params, sections):
        e = float(s.get("youngs_modulus") or 0.0) or float(full["material.youngs_modulus"])
        area = math.pi / 4.0 * (s["outer_diameter"] ** 2 - s["inner_diameter"] ** 2)
        compliance += s["length"] / (e * area)
        round_trip += 2.0 * s["length"] / math.sqrt(e / s["density"])
    k = 1.0 / compliance
    w = float(full["initial.speed"]) if rotary_speed is None else _number(rotary_speed, "rotary_speed")
    w = max(abs(w), 1.0)
    blade_delay = 2.0 * math.pi / (float(full["bit.blades"]) * w)
    a, zeta, eps = (float(full[n]) for n in ("bit.radius", "bit.cutter_ratio", "bit.specific_energy"))
    bit_gain = 2.0 * math.pi * a * zeta * eps / w
    bit_time = bit_gain / k
    tau = closed_loop_time
    if tau is None:
        tau = 10.0 * max(round_trip, blade_delay, sample_period, filter_time)
    tau = _number(tau, "closed_loop_time")
    if not (math.isfinite(tau) and tau > 0.0):
        raise ValueError(f"closed_loop_time: must be > 0, got {tau!r}")
    integral_time = min(bit_time, 4.0 * tau)
    kp = 1.0 / (k * tau)
    rop_kp = bit_time / tau
    to_torque = 2.0 * zeta / a
    return {PREFIX + "wob_kp": kp, PREFIX + "wob_ki": kp / integral_time, PREFIX + "rop_kp": rop_kp,
            PREFIX + "rop_ki": rop_kp / integral_time, PREFIX + "torque_kp": kp * to_torque,
            PREFIX + "torque_ki": kp / integral_time * to_torque,
            PREFIX + "sample_period": float(sample_period), PREFIX + "filter_time": float(filter_time),
            "axial_stiffness": k, "bit_gain": bit_gain, "bit_time": bit_time, "axial_round_trip": round_trip,
            "blade_delay": blade_delay, "closed_loop_time": tau}


class AutoDriller:
    """The autodriller of the core. ``AutoDriller(parameters, **keywords)``: ``parameters`` by their
    ``autodriller.*`` names (:func:`autodriller_variables`), keywords by the names without the prefix
    (``mode=1``, ``torque_limit=8e3``, ``mode="ROP"``); ``start_time`` [s] starts the sample grid."""

    def __init__(self, parameters: Optional[Mapping[str, float]] = None, *, start_time: float = 0.0,
                 **keywords: Any):
        params = dict(parameters or {})
        for key, value in keywords.items():
            if key == "mode" and isinstance(value, str):
                names = {v: k for k, v in MODES.items()}
                if value.upper() not in names:
                    raise ValueError(f"autodriller.mode: must be 0, 1, 'WOB' or 'ROP', got {value!r}")
                value = names[value.upper()]
            params[PREFIX + key] = value
        self._start_time = _number(start_time, "start_time")
        self._core = _core.AutoDriller(params, self._start_time)

    @classmethod
    def for_string(cls, parameters: Optional[dict] = None, sections=None, *, rotary_speed: Optional[float] = None,
                   closed_loop_time: Optional[float] = None, start_time: float = 0.0, **keywords: Any) -> AutoDriller:
        """The autodriller with the gains of :func:`tuning_for_string` for that string (keywords given here,
        e.g. ``wob_kp`` or ``sample_period``, win)."""
        t = tuning_for_string(parameters, sections, rotary_speed=rotary_speed, closed_loop_time=closed_loop_time,
                              sample_period=keywords.get("sample_period", 0.1),
                              filter_time=keywords.get("filter_time", 5.0))
        gains = {k[len(PREFIX):]: v for k, v in t.items() if k.startswith(PREFIX)}
        return cls(start_time=start_time, **{**gains, **keywords})

    # --- the controller interface --------------------------------------------------------------------
    def step(self, t: float, measurements: Mapping[str, float]) -> float:
        """Takes the sample instants ≤ ``t`` and returns the held block velocity [m/s], downward positive.
        ``measurements`` maps the names of :data:`MEASUREMENTS` (the set-points default to 0, so does
        ``measured.weight_on_bit``)."""
        values = []
        for name in MEASUREMENTS:
            try:
                value = measurements[name]
            except KeyError:
                if name.startswith("setpoint.") or name == "measured.weight_on_bit":
                    value = 0.0
                else:
                    raise ValueError(f"measurements: missing '{name}' (give {', '.join(MEASUREMENTS)})") from None
            except TypeError:
                raise ValueError(f"measurements: must be a mapping of {', '.join(MEASUREMENTS)}") from None
            values.append(_number(value, name))
        return self._core.step(_number(t, "time"), *values)

    def __call__(self, t: float, measurements: Mapping[str, float]) -> float:
        return self.step(t, measurements)

    @property
    def output(self) -> float:
        """The held block velocity [m/s]."""
        return self._core.output

    def outputs(self) -> Dict[str, float]:
        """Every output of the FMU's table: ``hoist.velocity``, the filtered ``autodriller.weight_on_bit``,
        ``autodriller.rate_of_penetration``, ``autodriller.torque`` and ``autodriller.loop`` (-1 none
        yet, 0 WOB, 1 ROP, 2 torque) of the last sample."""
        return dict(self._core.outputs())

    @property
    def loop(self) -> str:
        """The loop that set the block velocity at the last sample: "none", "WOB", "ROP" or "torque"."""
        return LOOPS[int(self._core.outputs()["autodriller.loop"])]

    @property
    def samples(self) -> int:
        return int(self._core.samples)

    @property
    def off_bottom_hook_load(self) -> float:
        """H_off in use [N] (the first sample's hook load unless the parameter was given)."""
        return float(self._core.off_bottom_hook_load)

    @property
    def parameters(self) -> Dict[str, float]:
        """Every ``autodriller.*`` parameter in use (defaults included)."""
        return dict(self._core.parameters())

    @property
    def start_time(self) -> float:
        return self._start_time

    def reset(self, start_time: Optional[float] = None) -> None:
        if start_time is not None:
            self._start_time = _number(start_time, "start_time")
        self._core.reset(self._start_time)

    def serialize_state(self) -> bytes:
        return bytes(self._core.serialize_state())

    def deserialize_state(self, data: bytes) -> None:
        self._core.deserialize_state(bytes(data))

    def copy(self) -> AutoDriller:
        twin = AutoDriller(self.parameters, start_time=self._start_time)
        twin.deserialize_state(self.serialize_state())
        return twin

    def fmu_start_values(self) -> Dict[str, float]:
        """Start values that make the AutoDriller FMU this autodriller (the FMU's grid starts at the
        experiment's start time: give it this autodriller's ``start_time``)."""
        return self.parameters

    def __repr__(self) -> str:
        p = self.parameters
        return (f"<AutoDriller mode={MODES[int(p[PREFIX + 'mode'])]} torque_limit={p[PREFIX + 'torque_limit']:.6g} "
                f"T={p[PREFIX + 'sample_period']:.4g} s>")


__all__ = ["AutoDriller", "MEASUREMENTS", "OUTPUT", "STRING_OUTPUTS", "autodriller_variables", "tuning_for_string"]
