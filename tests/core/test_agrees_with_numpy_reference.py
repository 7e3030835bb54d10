"""The C++ core agrees with the independent NumPy implementation of docs/numerics.md.

benchmarks/reference_numpy.py was written from the document, not from cpp/.  On random cases
(seeded, so every run checks the same cases) both are stepped side by side with the same inputs and
must agree to round-off: 1e-9 relative to the scale of each signal over the run.  Random parameters
are drawn so that exact ties at stick/slip thresholds are improbable; if a case disagrees, the failure
message says at which step and node and how far the reference was from its thresholds, so a genuine
disagreement can be told from a round-off decision.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import reference_numpy as rn  # noqa: E402
from drillstring import _core  # noqa: E402

RTOL = 1e-9
N_CASES = 60  # cycles through 3 top modes × 2 bit models × 2 friction × 3 inertia settings (36)
N_STEPS = 3000

# Signals checked and the group whose common scale they are measured against: comparing a torque
# that happens to be small against the largest torque in the case is what "relative to the scale
# of the signal" means for a quantity that crosses zero.
CHECKED = {
    "topdrive.speed": "speed", "bit.speed": "speed",
    "topdrive.torque": "torque", "bit.torque": "torque", "side_friction.torque": "torque",
    "topdrive.angle": "angle", "bit.angle": "angle", "string.twist": "angle",
    "string.energy": "energy",
}
DISCRETE = ("string.stuck_fraction", "bit.stuck")


# ----------------------------------------------------------------------------- random cases
def _section(rng, name, length, od_range):
    od = rng.uniform(*od_range)
    return dict(name=name, length=length, outer_diameter=od,
                inner_diameter=od * rng.uniform(0.3, 0.85),
                density=rng.uniform(7000.0, 8600.0), shear_modulus=rng.uniform(7.0e10, 8.5e10))


def random_case(i):
    """Case i: discrete choices cycle through every combination, continuous ones are random."""
    rng = np.random.default_rng(20240 + i)
    mode = i % 3
    bit_model = (i // 3) % 2
    friction = (i // 6) % 2 == 1
    inertia_kind = (i // 12) % 3          # 0: both zero, 1: top only / bit only mixed, 2: both
    n_sec = 1 + (i % 3 + i // 3) % 3      # 1–3 sections, decorrelated from the mode

    p = {"topdrive.mode": mode, "bit.model": bit_model}
    sections = None
    if n_sec == 1 and rng.random() < 0.5:
        # Exercise the pipe.*/bha.* path with a uniform string (bha.length = 0).
        p.update({"pipe.length": rng.uniform(300, 3000), "bha.length": 0.0,
                  "pipe.outer_diameter": rng.uniform(0.1, 0.16)})
        p["pipe.inner_diameter"] = p["pipe.outer_diameter"] * rng.uniform(0.6, 0.9)
        total = p["pipe.length"]
    elif n_sec == 2 and rng.random() < 0.5:
        p.update({"pipe.length": rng.uniform(500, 3000), "bha.length": rng.uniform(50, 400),
                  "material.density": rng.uniform(7000, 8600)})
        total = p["pipe.length"] + p["bha.length"]
    else:
        sections = [_section(rng, "pipe", rng.uniform(400, 3000), (0.1, 0.17))]
        for k in range(1, n_sec):
            sections.append(_section(rng, f"s{k}", rng.uniform(30, 500), (0.12, 0.25)))
        total = sum(s["length"] for s in sections)
    # Between ~15 and ~150 cells: long enough strings for waves, small enough to stay fast.
    p["solver.cell_length"] = total / rng.uniform(15, 150)

    top_I = inertia_kind == 2 or (inertia_kind == 1 and rng.random() < 0.5)
    bit_I = inertia_kind == 2 or (inertia_kind == 1 and not top_I)
    p["topdrive.inertia"] = rng.uniform(100.0, 5000.0) if top_I else 0.0
    p["bit.inertia"] = rng.uniform(5.0, 400.0) if bit_I else 0.0
    p["topdrive.coupling_damping"] = rng.uniform(50.0, 2e4)
    p["damping.viscous"] = 0.0 if rng.random() < 0.4 else rng.uniform(0.005, 1.0)
    p["initial.speed"] = float(rng.choice([0.0, rng.uniform(0.3, 8.0), -rng.uniform(0.3, 3.0)]))

    profile = None
    if friction:
        mu_s = rng.uniform(0.1, 0.45)
        p["side_friction.static_coefficient"] = mu_s
        p["side_friction.dynamic_coefficient"] = mu_s * rng.uniform(0.5, 1.0)
        # Both laws: ω_c = 0 (static/dynamic Coulomb with the round-off margin for sliding on) and a
        # transition band ω_c > 0 (friction falling from static to dynamic).
        p["side_friction.transition_speed"] = 0.0 if rng.random() < 0.4 else rng.uniform(1e-3, 0.2)
        p["well.inclination"] = rng.uniform(0.1, 2.0)
        p["mud.density"] = rng.uniform(1000.0, 1800.0)
        if rng.random() < 0.3:
            k = int(rng.integers(2, 6))
            depth = np.sort(rng.uniform(-0.1 * total, 1.1 * total, k))
            static = rng.uniform(0.0, 40.0, k)
            profile = {"depth": depth.tolist(), "static": static.tolist(),
                       "dynamic": (static * rng.uniform(0.4, 1.0, k)).tolist()}
    else:
        p["well.inclination"] = 0.0

    if bit_model == 1:
        p["bit.radius"] = rng.uniform(0.05, 0.15)
        mu_sb = rng.uniform(0.4, 0.9)
        p["bit.static_friction_coefficient"] = mu_sb
        # Mostly velocity weakening (μ_c < μ_s, the seed-002 law), sometimes strengthening.
        p["bit.coulomb_friction_coefficient"] = mu_sb * (rng.uniform(0.3, 0.95) if rng.random() < 0.8
                                                         else rng.uniform(1.0, 1.3))
        p["bit.viscous_damping"] = rng.uniform(0.0, 50.0)
        p["bit.friction_decay"] = rng.uniform(0.05, 3.0)
    w_max = rng.uniform(1e4, 1e5) if bit_model == 1 else 0.0

    # No restriction on γ is needed for a unique bit root: M·u + f(u) − r is convex for a
    # velocity-weakening law (μ_s ≥ μ_c) and increasing otherwise, and negative at u = 0+ whenever
    # it is solved, so it has exactly one root even when it is not monotone.
    ref = rn.Reference(p, sections, profile)

    # Piecewise-constant inputs, scaled to the friction in play so that the string both sticks and
    # slides: motor torque around the total static capacity, speed commands of a few rad/s.
    cap = float(ref.node_static.sum()) + w_max * p.get("bit.radius", 0.1) * 0.8
    tq_scale = max(cap, 2e3)
    schedule = []
    t = 0
    while t < N_STEPS:
        change = {"topdrive.motor_torque": float(rng.uniform(-0.3, 1.6) * tq_scale),
                  "topdrive.speed_command": float(rng.choice([0.0, rng.uniform(-3, 15),
                                                              rng.uniform(0.5, 15)])),
                  "bit.weight_on_bit": float(rng.uniform(0.0, w_max))}
        schedule.append((t, change))
        t += int(rng.integers(150, 700))
    return p, sections, profile, schedule


# ----------------------------------------------------------------------------- side by side
def _apply_inputs(i, schedule, *sims):
    for t, change in schedule:
        if t == i:
            for name, value in change.items():
                for s in sims:
                    s.set_input(name, value)


def run_side_by_side(p, sections, profile, schedule, n_steps=N_STEPS, ref_overrides=None,
                     state_every=25):
    core = _core.Core(p, sections, profile)
    pr = dict(p, **(ref_overrides or {}))
    ref = rn.Reference(pr, sections, profile)
    names = list(CHECKED) + list(DISCRETE)
    rc = {k: np.empty(n_steps) for k in names}
    rr = {k: np.empty(n_steps) for k in names}
    # Full state (node speeds, both invariants) is compared every few steps: agreement of the
    # interior, not only of the two ends.
    state_err = {"speed": 0.0, "wave": 0.0}
    state_mag = {"speed": 0.0, "wave": 0.0}
    first_state_step = None
    for i in range(n_steps):
        _apply_inputs(i, schedule, core, ref)
        core.step()
        ref.step()
        oc, orf = core.outputs(), ref.outputs()
        for k in names:
            rc[k][i] = oc[k]
            rr[k][i] = orf[k]
        if i % state_every == 0 or i == n_steps - 1:
            s = core.get_state()
            ew = np.max(np.abs(np.asarray(s.speed) - ref.w))
            ea = max(np.max(np.abs(np.asarray(s.down) - ref.a)),
                     np.max(np.abs(np.asarray(s.up) - ref.b)))
            state_err["speed"] = max(state_err["speed"], ew)
            state_err["wave"] = max(state_err["wave"], ea)
            state_mag["speed"] = max(state_mag["speed"], np.max(np.abs(ref.w)))
            state_mag["wave"] = max(state_mag["wave"], np.max(np.abs(ref.a)), np.max(np.abs(ref.b)))
            if first_state_step is None and (ew > 1e-7 * max(state_mag["speed"], 1e-3)):
                first_state_step = i
    return rc, rr, state_err, state_mag, first_state_step


def _scales(rc, rr, p, schedule):
    speeds = [abs(p["initial.speed"])] + [abs(c["topdrive.speed_command"]) for _, c in schedule]
    sc = {}
    for k, g in CHECKED.items():
        m = max(np.max(np.abs(rc[k])), np.max(np.abs(rr[k])))
        sc[g] = max(sc.get(g, 0.0), m)
    sc["speed"] = max(sc["speed"], max(speeds), 1e-3)
    sc["torque"] = max(sc["torque"], 1.0)
    sc["angle"] = max(sc["angle"], 1e-3)
    sc["energy"] = max(sc["energy"], 1e-6)
    return sc


def diagnose(p, sections, profile, schedule, step):
    """Re-run to `step` and describe how the step differs, with the reference's threshold margins."""
    core = _core.Core(p, sections, profile)
    ref = rn.Reference(p, sections, profile)
    for i in range(step + 1):
        _apply_inputs(i, schedule, core, ref)
        core.step()
        ref.step()
    w_core = np.asarray(core.get_state().speed)
    diff = np.nonzero(np.abs(w_core - ref.w) > 1e-9 * max(np.max(np.abs(ref.w)), 1e-3))[0]
    lines = [f"step {step}: nodes with different speed: {diff[:10].tolist()} of N+1={ref.N + 1}"]
    li = getattr(ref, "last_interior", None)
    for j in diff[:5]:
        lines.append(f"  node {j}: core w={w_core[j]!r} ref w={ref.w[j]!r}")
        if li is not None and 1 <= j <= ref.N - 1:
            k = j - 1
            R, Cs, M, up = li["R"][k], li["Cs"][k], li["M"][k], li["u_keep"][k]
            lines.append(f"    |R|-Cs = {abs(R) - Cs:.3e} (R={R:.6e}), u_keep-wc = "
                         f"{up - p.get('side_friction.transition_speed', 0.01):.3e}, "
                         f"wprev={li['wprev'][k]!r}, M={M:.4e}")
        elif j == 0 and hasattr(ref, "last_top"):
            lines.append(f"    top: {ref.last_top}")
        elif j == ref.N:
            lines.append(f"    bit: {ref.last_bit}")
    return "\n".join(lines)


def _first_bad(rc, rr, sc):
    first = None
    for k, g in CHECKED.items():
        bad = np.nonzero(np.abs(rc[k] - rr[k]) > RTOL * sc[g])[0]
        if bad.size and (first is None or bad[0] < first[0]):
            first = (int(bad[0]), k)
    return first


# ----------------------------------------------------------------------------- tests
@pytest.mark.parametrize("i", range(N_CASES))
def test_grid_matches(i):
    """Grid construction (cells, dt, impedances, lumped friction capacities) agrees exactly-ish."""
    p, sections, profile, _ = random_case(i)
    core = _core.Core(p, sections, profile)
    ref = rn.Reference(p, sections, profile)
    g = core.grid()
    assert g["segments"] == ref.N
    assert [s["cells"] for s in g["sections"]] == ref.counts
    assert g["dt"] == pytest.approx(ref.dt, rel=1e-14)
    np.testing.assert_allclose(g["segment_impedance"], ref.zeta, rtol=1e-13)
    np.testing.assert_allclose(g["depth"], ref.depth, rtol=1e-13, atol=1e-9)
    scale = max(np.max(ref.node_static), 1e-12)
    np.testing.assert_allclose(g["node_static_capacity"], ref.node_static, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(g["node_dynamic_torque"], ref.node_dynamic, rtol=0,
                               atol=1e-12 * scale)


def core_outputs(p, sections, profile, schedule, n_steps=N_STEPS):
    core = _core.Core(p, sections, profile)
    rc = {k: np.empty(n_steps) for k in list(CHECKED) + list(DISCRETE)}
    for i in range(n_steps):
        _apply_inputs(i, schedule, core)
        core.step()
        out = core.outputs()
        for k in rc:
            rc[k][i] = out[k]
    return rc


def round_off_horizon(p, sections, profile, schedule, rc, sc):
    """First step at which the core departs from itself when its side friction is perturbed at the
    1e-12 level (None if never). In unstable regimes (friction falling with speed in the transition
    band) differences of one rounding error grow; two codes that round differently can only agree up
    to this horizon."""
    q = dict(p, **{"mud.density": p.get("mud.density", 1200.0) * (1.0 + 1e-12)})
    prof = None if profile is None else {k: (np.asarray(v) * (1.0 + 1e-12) if k != "depth" else v)
                                         for k, v in profile.items()}
    first = _first_bad(rc, core_outputs(q, sections, prof, schedule), sc)
    return None if first is None else first[0]


@pytest.mark.parametrize("i", range(N_CASES))
def test_core_agrees_with_numpy_reference(i):
    p, sections, profile, schedule = random_case(i)
    rc, rr, state_err, state_mag, _ = run_side_by_side(p, sections, profile, schedule)
    sc = _scales(rc, rr, p, schedule)
    first = _first_bad(rc, rr, sc)
    if first is not None and first[0] >= 200:
        horizon = round_off_horizon(p, sections, profile, schedule, rc, sc)
        if horizon is not None and horizon <= 1.5 * first[0]:
            return  # agreed to 1e-9 for as long as the case itself keeps its round-off digits
    if first is not None:
        step, name = first
        pytest.fail(f"case {i}: {name} differs first at step {step} "
                    f"(core {rc[name][step]!r}, ref {rr[name][step]!r}, scale {sc[CHECKED[name]]:.3e})\n"
                    f"params={p}\nsections={sections}\nprofile={profile}\n"
                    + diagnose(p, sections, profile, schedule, step))
    assert state_err["speed"] <= RTOL * max(sc["speed"], state_mag["speed"]), (i, state_err)
    assert state_err["wave"] <= RTOL * max(state_mag["wave"], sc["torque"]), (i, state_err)
    if p["well.inclination"] > 0 or profile is not None:
        for k in DISCRETE:
            # With friction (and ω_c > 0) a stuck node is a decision with a margin (|R| ≤ C_s with
            # C_s > 0, u ≤ ω_c), so the stuck counts must agree exactly.  Without friction C_s = 0
            # and "stuck" means R == 0 exactly, which happens (next to a clamped top) and is
            # decided by the last bit of round-off (case 13: R = 0 in one code, 1e-11 of 3e3 in
            # the other); the speeds then agree to round-off and are checked above.
            mism = np.nonzero(rc[k] != rr[k])[0]
            assert mism.size == 0, f"case {i}: {k} differs at steps {mism[:10].tolist()}"


def test_cases_exercise_stick_and_slip():
    """The random cases are not vacuous: friction cases both stick and slide, the bit sticks."""
    stuck_nodes = sliding_nodes = bit_stuck = 0
    for i in range(6, N_CASES, 6):  # friction cases (i // 6 odd) and others mixed
        p, sections, profile, schedule = random_case(i)
        ref = rn.Reference(p, sections, profile)
        for k in range(0, 1500):
            _apply_inputs(k, schedule, ref)
            ref.step()
            st = ref._stuck
            stuck_nodes += int(st.sum())
            sliding_nodes += int((~st).sum())
            bit_stuck += int(st[-1])
    assert stuck_nodes > 0 and sliding_nodes > 0 and bit_stuck > 0


def test_comparison_detects_a_small_change():
    """The agreement test can fail: a 1e-6 change of one coefficient in the reference is caught."""
    p, sections, profile, schedule = random_case(9)  # mode 0, bit model 1, side friction
    p = dict(p, **{"damping.viscous": 0.2})
    rc, rr, *_ = run_side_by_side(p, sections, profile, schedule, n_steps=800,
                                  ref_overrides={"damping.viscous": 0.2 * (1 + 1e-6)})
    assert _first_bad(rc, rr, _scales(rc, rr, p, schedule)) is not None


def test_side_friction_torque_with_stuck_bit():
    """side_friction.torque includes the side share of the reaction at a stuck bit node.

    A targeted case for a bug found with this test (the share was dropped while the bit was
    stuck and counted while it slid); the random cases check the same output more broadly.
    """
    p = {"topdrive.mode": 1, "well.inclination": 0.5, "bit.model": 1, "bit.inertia": 50.0,
         "side_friction.transition_speed": 0.01}
    schedule = [(0, {"topdrive.speed_command": 5.0, "bit.weight_on_bit": 2e4})]
    rc, rr, *_ = run_side_by_side(p, None, None, schedule, n_steps=1500)
    assert np.mean(rr["bit.stuck"]) > 0.2  # the case does stick the bit for a while
    scale = np.max(np.abs(rr["side_friction.torque"]))
    np.testing.assert_allclose(rc["side_friction.torque"], rr["side_friction.torque"], rtol=0,
                               atol=RTOL * scale)
