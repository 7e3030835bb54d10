"""Side friction coupled between rotation and axial motion (axial.enabled = 1, side_friction.coupling = 1):
the friction opposes the resultant contact velocity (r·ω, v), so a string run in while rotating carries the
torque C_d·rΩ/|u| and the drag F_d·v/|u|; rotating frees a string that friction holds; with the coupling
off the two laws act independently; a string that hangs still leaves the torsional results bit for bit."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

import drillstring as ds
from drillstring import _core

INCLINATION, MU_S, MU_D = 0.5, 0.3, 0.25
STRING = {"topdrive.mode": 1, "well.inclination": INCLINATION, "bit.model": 0, "axial.enabled": 1,
          "pipe.length": 1000.0, "bha.length": 0.0, "mud.density": 1200.0,
          "side_friction.static_coefficient": MU_S, "side_friction.dynamic_coefficient": MU_D,
          "damping.viscous": 0.5, "damping.axial_viscous": 0.5}


def string_constants(params):
    """Contact radius r, axial buoyed weight W, dynamic drag F_d and static F_s of the uniform string."""
    (sec,) = ds.sections_of(params)
    area = math.pi / 4 * (sec["outer_diameter"] ** 2 - sec["inner_diameter"] ** 2)
    per_metre = (sec["density"] - params["mud.density"]) * 9.80665 * area
    normal = per_metre * math.sin(INCLINATION) * sec["length"]
    return (sec["outer_diameter"] / 2, per_metre * math.cos(INCLINATION) * sec["length"],
            params["side_friction.dynamic_coefficient"] * normal, params["side_friction.static_coefficient"] * normal)


def steady(params, inputs, t_end=90.0):
    res = _core.Core(params).run(t_end, 0.1, inputs)
    return {k: v[-1] for k, v in res.items() if len(v)}


@pytest.mark.parametrize("v, omega", [(0.3, 10.0), (0.05, 10.0), (-0.3, 4.0), (0.5, 1.0)])
def test_running_in_while_rotating_splits_friction_by_the_direction_cosines(v, omega):
    r, _, drag_d, _ = string_constants(STRING)
    out = steady(STRING, {"topdrive.speed_command": omega, "hoist.velocity": v})
    speed = math.hypot(r * omega, v)
    assert out["bit.speed"] == pytest.approx(omega, rel=1e-3)
    assert out["bit.rate_of_penetration"] == pytest.approx(v, rel=1e-3)
    assert out["side_friction.torque"] == pytest.approx(drag_d * r * (r * omega / speed), rel=1e-6)
    assert out["side_friction.axial_force"] == pytest.approx(drag_d * v / speed, rel=1e-6)


def test_without_the_other_motion_each_component_keeps_the_full_dynamic_friction():
    r, _, drag_d, _ = string_constants(STRING)
    turning = steady(STRING, {"topdrive.speed_command": 10.0, "hoist.velocity": 0.0})
    assert turning["side_friction.torque"] == pytest.approx(drag_d * r, rel=1e-6)
    assert abs(turning["side_friction.axial_force"]) < 1e-6 * drag_d
    running_in = steady(STRING, {"topdrive.speed_command": 0.0, "hoist.velocity": 0.3})
    assert running_in["side_friction.axial_force"] == pytest.approx(drag_d, rel=1e-6)
    assert running_in["side_friction.torque"] == 0.0


def test_with_the_coupling_off_the_two_laws_act_independently():
    r, _, drag_d, _ = string_constants(STRING)
    out = steady({**STRING, "side_friction.coupling": 0}, {"topdrive.speed_command": 10.0, "hoist.velocity": 0.3})
    assert out["side_friction.torque"] == pytest.approx(drag_d * r, rel=1e-3)
    assert out["side_friction.axial_force"] == pytest.approx(drag_d, rel=1e-3)


@pytest.mark.parametrize("share", [0.5, 0.8])
def test_rotation_frees_a_string_that_friction_holds(share):
    # Hook force W − q·F_d (below the weight by less than the static drag): at rest friction holds the string.
    # Rotating at Ω the drag F_d·v/|u| must carry q·F_d, so the string slides down at v = rΩ·q/sqrt(1 − q²).
    params = {**STRING, "axial.top_mode": 1, "damping.axial_viscous": 0.0}
    r, weight, drag_d, _ = string_constants(params)
    hook = {"hook.force": weight - share * drag_d}
    omega = 10.0
    held = steady(params, {**hook, "topdrive.speed_command": 0.0}, t_end=20.0)
    assert held["bit.rate_of_penetration"] == 0.0
    independent = steady({**params, "side_friction.coupling": 0}, {**hook, "topdrive.speed_command": omega}, 20.0)
    assert independent["bit.rate_of_penetration"] == 0.0
    freed = steady(params, {**hook, "topdrive.speed_command": omega}, t_end=120.0)
    assert freed["bit.rate_of_penetration"] == pytest.approx(r * omega * share / math.sqrt(1 - share ** 2), rel=1e-6)
    assert freed["side_friction.axial_force"] == pytest.approx(share * drag_d, rel=1e-6)
    assert freed["side_friction.torque"] == pytest.approx(drag_d * r * math.sqrt(1 - share ** 2), rel=1e-6)


def test_the_transition_speed_acts_on_the_resultant_contact_speed():
    # Within the transition band the friction magnitude is f(s) = F_d + (F_s − F_d)(1 − s/(r·ω_c)), s = |u|.
    wc = 2.0
    params = {**STRING, "side_friction.transition_speed": wc, "damping.viscous": 2.0, "damping.axial_viscous": 2.0}
    r, _, drag_d, drag_s = string_constants(params)
    v, omega = 0.04, 1.0
    out = steady(params, {"topdrive.speed_command": omega, "hoist.velocity": v})
    s = math.hypot(r * omega, v)
    assert s < r * wc  # in the band
    f = drag_d + (drag_s - drag_d) * (1 - s / (r * wc))
    assert out["side_friction.torque"] == pytest.approx(f * r * (r * omega / s), rel=1e-6)
    assert out["side_friction.axial_force"] == pytest.approx(f * v / s, rel=1e-6)


@pytest.mark.parametrize("coupling", [0, 1])
def test_a_string_hanging_still_leaves_the_torsional_results_bit_for_bit(coupling):
    params = {"topdrive.mode": 1, "well.inclination": 0.5, "bit.model": 0}
    inputs = {"topdrive.speed_command": 6.0}
    base = _core.Core(params).run(5.0, 0.01, inputs)
    axial = _core.Core({**params, "axial.enabled": 1, "side_friction.coupling": coupling}).run(5.0, 0.01, inputs)
    for name in ("bit.speed", "topdrive.torque", "side_friction.torque"):
        np.testing.assert_array_equal(base[name], axial[name])


def test_running_in_smooths_off_bottom_stick_slip():
    # Seed 000's coupling seen from the torsion: while the string also slides axially the contact is always
    # sliding, so the side friction loses its velocity weakening and the torque its stick phases.
    case = ds.load_case(Path(__file__).resolve().parents[2] / "examples" / "off_bottom_aarsnes_shor.toml")
    axial = dataclasses.replace(case, parameters={**case.parameters, "axial.enabled": 1})
    still = axial.run()
    running_in = dataclasses.replace(axial, inputs={**axial.inputs, "hoist.velocity": 0.05}).run()
    window = still["time"] > 60.0
    assert np.mean(still["bit.speed"][window] == 0.0) > 0.2  # stick-slip without axial motion
    assert running_in["bit.speed"][window].min() > 2.0  # no sticking while running in


def test_state_round_trips_in_a_coupled_transient():
    params = {**STRING, "side_friction.transition_speed": 0.5, "damping.viscous": 0.0,
              "damping.axial_viscous": 0.0}
    sim = ds.Simulator(params)
    sim.set_inputs({"topdrive.speed_command": 4.0, "hoist.velocity": 0.2})
    sim.advance_to(3.0)
    blob = sim.serialize_state()
    sim.advance_to(6.0)
    a = sim.outputs()
    other = ds.Simulator(params)
    other.set_inputs({"topdrive.speed_command": 4.0, "hoist.velocity": 0.2})
    other.deserialize_state(blob)
    other.advance_to(6.0)
    assert other.outputs() == a
    assert a["side_friction.axial_force"] != 0.0 and a["bit.speed"] != 0.0


def test_a_string_of_pipe_over_collars_splits_friction_exactly_at_every_node():
    # The joint node's two half-cells keep their own contact radii, so the steady torque and drag are the
    # sums over the sections of C_d·r·rΩ/|u| and F_d·v/|u|, |u| with each section's radius, at any cell length.
    params = {"topdrive.mode": 1, "well.inclination": INCLINATION, "bit.model": 0, "axial.enabled": 1,
              "damping.viscous": 0.5, "damping.axial_viscous": 0.5, "mud.density": 1200.0,
              "bha.outer_diameter": 0.2032}
    v, omega = 0.3, 10.0
    torque = drag = 0.0
    for sec in ds.sections_of(params):
        area = math.pi / 4 * (sec["outer_diameter"] ** 2 - sec["inner_diameter"] ** 2)
        f_d = 0.25 * (sec["density"] - 1200.0) * 9.80665 * area * math.sin(INCLINATION) * sec["length"]
        r = sec["outer_diameter"] / 2
        speed = math.hypot(r * omega, v)
        torque += f_d * r * (r * omega / speed)
        drag += f_d * v / speed
    for cell in (10.0, 7.0):
        out = steady({**params, "solver.cell_length": cell}, {"topdrive.speed_command": omega, "hoist.velocity": v})
        assert out["side_friction.torque"] == pytest.approx(torque, rel=1e-9)
        assert out["side_friction.axial_force"] == pytest.approx(drag, rel=1e-9)
