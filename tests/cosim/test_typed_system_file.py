"""``drillstring cosim SYSTEM.toml`` with the test FMUs: TOML true for a Boolean input, a rounding
connection, an early termination ending with a note and exit status 0, an FMU error exiting 1 with the
points before it written, bad wiring refused at load naming both variables, and CSV at full precision."""

from __future__ import annotations

import numpy as np
import pytest

from drillstring import cosim
from drillstring.cli import main

SYSTEM = """
[simulation]
stop_time = 1.0
step = 0.1
output = "out.csv"

[[fmu]]
name = "a"
path = "{types2}"
start_values = {{ "r_in" = 0.3, "gain" = 1.0, "terminate_at" = {terminate_at} }}

[[fmu]]
name = "b"
path = "{types3}"

[[connection]]
from = "a.r_out"
to = "b.f64_in"

[[connection]]
from = "b.f64_out"
to = "a.i_in"
convert = "round"

[inputs]
"a.b_in" = true
"b.bool_in" = 1
"a.e_in" = {{ times = [0.0, 0.5], values = [1, 3] }}
"""


def write(tmp_path, test_fmu, terminate_at=1e300, **replace):
    text = SYSTEM.format(types2=test_fmu("types2"), types3=test_fmu("types3"), terminate_at=terminate_at)
    for old, new in replace.items():
        text = text.replace(old, new)
    path = tmp_path / "system.toml"
    path.write_text(text)
    return path


def test_a_typed_system_file_runs_and_writes_full_precision(tmp_path, test_fmu):
    res = cosim.run_system(write(tmp_path, test_fmu))
    assert res["a.b_out"].tolist() == [0.0] * 11 and res["b.bool_out"].tolist() == [0.0] * 11
    assert res["a.e_out"].tolist() == [1] * 6 + [3] * 5  # types2 updates its outputs in doStep
    table = np.loadtxt(tmp_path / "out.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(table[:, 1 + res.names.index("a.r_out")], res["a.r_out"])  # %.17g reads back


def test_an_early_termination_ends_with_a_note_and_exit_0(tmp_path, test_fmu, capsys):
    path = write(tmp_path, test_fmu, terminate_at=0.35)
    assert main(["cosim", str(path), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "note: a asked to end the simulation (fmi2Terminated (doStep returned Discard) at t = 0.35 s)" in err
    assert np.loadtxt(tmp_path / "out.csv", delimiter=",", skiprows=1)[-1, 0] == 0.35


def test_an_fmu_error_exits_1_and_writes_the_points_before_it(tmp_path, test_fmu, capsys):
    path = write(tmp_path, test_fmu, **{"values = [1, 3]": "values = [1, 4]"})  # 4 is no item of e_in
    assert main(["cosim", str(path), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "a: set e_in = 4 returned Error at t = 0.5 s: e_in must be 1, 2 or 3" in err
    assert "wrote the 5 points before the failure" in err
    assert np.loadtxt(tmp_path / "out.csv", delimiter=",", skiprows=1).shape[0] == 5


@pytest.mark.parametrize("source, destination, words", [
    ("b.str_out", "a.r_in", "connection b.str_out → a.r_in: cannot connect String to Real"),
    ("b.arr_out", "a.r_in", "connection b.arr_out → a.r_in: cannot connect Float64[2,3] to Real"),
    ("b.nothing", "a.r_in", "connection b.nothing → a.r_in: 'b.nothing': 'nothing' is not an output of b"),
])
def test_bad_wiring_in_a_system_file_fails_at_load_naming_both_variables(tmp_path, test_fmu, source, destination,
                                                                         words):
    path = write(tmp_path, test_fmu, **{'from = "a.r_out"\nto = "b.f64_in"': f'from = "{source}"\nto = "{destination}"'})
    with pytest.raises(ValueError) as err:
        cosim.load_system(path)
    assert str(path) in str(err.value) and words in str(err.value)
