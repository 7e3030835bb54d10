"""The rule of the co-simulation master for Booleans and integers holds for the project's own parameters
too (drillstring.simulate, Simulator, case files): a 0/1 switch takes True/False (Python or TOML), an
Integer parameter refuses a non-integral value instead of truncating it, an enumeration refuses a bool."""

from __future__ import annotations

import pytest

import drillstring as ds

SHORT = {"pipe.length": 500.0, "bha.length": 0.0, "solver.cell_length": 50.0}


@pytest.mark.parametrize("flag, expected", [(True, 1), (False, 0), (1, 1), (0.0, 0)])
def test_a_switch_takes_a_bool_or_0_and_1(flag, expected):
    sim = ds.Simulator({**SHORT, "side_friction.coupling": flag})
    assert sim.parameters["side_friction.coupling"] == expected
    res = ds.simulate({**SHORT, "axial.enabled": flag}, t_end=0.01)
    assert res.samples > 0


@pytest.mark.parametrize("params, words", [
    ({"topdrive.mode": True}, "topdrive.mode: must be an integer number in [0, 2] (true/false only for 0/1 switches)"),
    ({"topdrive.mode": 1.5}, "topdrive.mode: must be an integer in [0, 2], got 1.5"),
    ({"bit.blades": 2.7}, "bit.blades: must be an integer in [1, 100], got 2.7"),
    ({"pipe.length": True}, "pipe.length: must be a number, got True"),
])
def test_integers_refuse_what_they_would_truncate_and_reals_refuse_bools(params, words):
    with pytest.raises(ValueError) as err:
        ds.Simulator({**SHORT, **params})
    assert words in str(err.value)


def test_a_case_file_takes_toml_true_for_a_switch(tmp_path):
    case = tmp_path / "switch.toml"
    case.write_text('[case]\nname = "switch"\nt_end = 0.01\noutput_interval = 0.005\n\n[parameters]\n'
                    '"pipe.length" = 500.0\n"bha.length" = 0.0\n"solver.cell_length" = 50.0\n'
                    '"side_friction.coupling" = true\n')
    assert ds.load_case(case).parameters["side_friction.coupling"] == 1
    bad = tmp_path / "bad.toml"
    bad.write_text(case.read_text().replace('"side_friction.coupling" = true', '"topdrive.mode" = 0.5'))
    with pytest.raises(ValueError, match=r"topdrive.mode: must be an integer in \[0, 2\], got 0.5"):
        ds.load_case(bad)
