"""Side friction and bit friction: convergence under grid refinement and exact stick."""
import numpy as np
import pytest

from drillstring import _core
from tests.helpers.physics import SALDIVAR_MONDIE

OFF_BOTTOM = {  # inclined well, bit off bottom, top speed ramped to 6 rad/s: off-bottom stick-slip
    "topdrive.mode": 1,
    "well.inclination": 0.6,
    "side_friction.static_coefficient": 0.35,
    "side_friction.dynamic_coefficient": 0.25,
}


def bit_speed_history(params, cell, t_end, inputs):
    core = _core.Core({**params, "solver.cell_length": cell})
    res = core.run(t_end, 0.01, inputs)
    return res["bit.speed"], res["topdrive.torque"], res["string.stuck_fraction"]


@pytest.mark.parametrize(
    "params, inputs, t_end",
    [
        (OFF_BOTTOM, {"topdrive.speed_command": ([0.0, 5.0], [0.0, 6.0])}, 20.0),
        (SALDIVAR_MONDIE, {"topdrive.speed_command": 10.0, "bit.weight_on_bit": 97347.0}, 8.0),
    ],
    ids=["side-friction", "bit-friction"],
)
def test_results_converge_under_grid_refinement(params, inputs, t_end):
    cells = [40.0, 20.0, 10.0, 5.0, 2.5]
    runs = [bit_speed_history(params, h, t_end, inputs) for h in cells + [0.625]]
    reference = runs[-1]
    assert reference[2].max() > 0.0, "the case must involve sticking"
    errors = [np.sqrt(np.mean((r[0] - reference[0]) ** 2)) for r in runs[:-1]]
    scale = np.abs(reference[0]).max()
    # Errors fall with the cell length (first order, as expected with set-valued friction) ...
    assert all(later < earlier for earlier, later in zip(errors, errors[1:])), errors
    assert errors[0] / errors[-1] > 8.0, errors
    # ... and the finest grid is close to the reference.
    assert errors[-1] < 5e-3 * scale


def test_string_below_breakaway_stops_exactly_and_bit_never_moves():
    params = {"topdrive.mode": 0, "topdrive.inertia": 1000.0, "well.inclination": 0.5,
              "side_friction.static_coefficient": 0.3, "side_friction.dynamic_coefficient": 0.2}
    core = _core.Core(params)
    dynamic_total = core.grid()["node_dynamic_torque"].sum()
    res = core.run(60.0, 0.05, {"topdrive.motor_torque": 0.5 * dynamic_total})
    assert np.all(res["bit.speed"] == 0.0)
    late = res["time"] > 40.0
    assert np.all(res["topdrive.speed"][late] == 0.0)  # exactly zero: no creep
    assert np.all(res["string.stuck_fraction"][late] == 1.0)
    assert np.ptp(res["topdrive.angle"][late]) == 0.0
    assert res["topdrive.angle"][-1] > 0.0  # the upper string did twist before sticking


def test_torque_above_breakaway_turns_the_whole_string():
    params = {"topdrive.mode": 0, "topdrive.inertia": 1000.0, "well.inclination": 0.5}
    core = _core.Core(params)
    capacity = core.grid()["total_static_capacity"]
    res = core.run(30.0, 0.05, {"topdrive.motor_torque": 1.2 * capacity})
    assert res["bit.speed"].max() > 0.0
    assert res["string.stuck_fraction"][-1] < 1.0


def test_bit_held_below_static_bit_torque_stays_stuck():
    # Velocity-weakening bit, speed command too small for the coupling torque to exceed W·R_b·μ_s.
    p = dict(SALDIVAR_MONDIE)
    w, rb, mus = 97347.0, p["bit.radius"], p["bit.static_friction_coefficient"]
    omega_hold = 0.9 * w * rb * mus / p["topdrive.coupling_damping"]
    res = _core.Core(p).run(20.0, 0.01, {"topdrive.speed_command": omega_hold, "bit.weight_on_bit": w})
    assert np.all(res["bit.speed"] == 0.0)
    assert np.all(res["bit.stuck"] == 1.0)
    # In equilibrium the rock holds the whole coupling torque.
    assert res["bit.torque"][-1] == pytest.approx(p["topdrive.coupling_damping"] * omega_hold, rel=1e-3)
