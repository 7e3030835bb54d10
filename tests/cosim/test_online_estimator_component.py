"""The online estimator as a Python component of drillstring.cosim, next to the DrillString FMU."""

import pytest

import drillstring as ds
import drillstring.fmu as dfmu
from drillstring import cosim
from drillstring.estimation import OnlineEstimator

MU_D = "side_friction.dynamic_coefficient"
STRING = {"topdrive.mode": 1, "pipe.length": 1000.0, "bha.length": 0.0, "solver.cell_length": 25.0,
          "bit.inertia": 100.0, "bit.model": 0, "well.inclination": 0.8, "damping.viscous": 0.1,
          "side_friction.static_coefficient": 0.35, MU_D: 0.25}


def test_estimator_in_the_loop_with_the_string_fmu_finds_its_friction():
    case = ds.Case(name="estimator_model", t_end=60.0, parameters={**STRING, MU_D: 0.2})
    est = OnlineEstimator(case, [MU_D], members=8, window=5.0, seed=2)
    s = cosim.System()
    s.add_fmu("string", dfmu.packaged_fmu(2), STRING)
    s.add_controller("est", est, inputs=OnlineEstimator.COSIM_INPUTS, output="estimate")
    s.connect("string.topdrive.speed", "est.measured.speed")
    s.connect("string.topdrive.torque", "est.measured.torque")
    s.set_input("string.topdrive.speed_command", ([0.0, 10.0], [0.0, 10.0]))
    res = s.simulate(stop_time=60.0, step=0.1, record=["est.estimate", "string.topdrive.torque"])
    assert res["est.estimate"][1] == pytest.approx(0.2, rel=0.1)  # the prior, after the first step
    assert res["est.estimate"][-1] == pytest.approx(0.25, rel=0.03)
    assert abs(est.estimates[MU_D] - 0.25) <= 3 * est.sigma[MU_D] + 0.005
