"""Case, sweep and system files a careless or hostile user may give: nested deeper than the TOML parser
can follow, not UTF-8, or a case name that climbs out of out/. Every failure to read is the one-line error
naming the file and exit code 2 (simulate, cosim, map, and load_case's CaseError); the default output
directory is always inside out/."""

from __future__ import annotations

from pathlib import Path

import pytest

from drillstring import cli
from drillstring.case import CaseError, load_case
from drillstring.cli.errors import default_out_dir

DEEP = 1000  # more than the parser's recursion allows


def run_cli(*args):
    return cli.main([str(a) for a in args])


def deep_file(tmp_path: Path, name: str, table: str) -> Path:
    p = tmp_path / name
    p.write_text(f"[{table}]\nx = " + "[" * DEEP + "]" * DEEP + "\n")
    return p


@pytest.mark.parametrize("command, table", [("simulate", "case"), ("cosim", "system"), ("map", "sweep")])
def test_a_file_nested_1000_deep_is_one_line_and_exit_code_2(tmp_path, capsys, command, table):
    path = deep_file(tmp_path, f"{command}.toml", table)
    code = run_cli(command, path, *(("--no-progress",) if command == "simulate" else ()))
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert str(path) in err and "nested too deeply" in err


def test_load_case_of_a_file_nested_1000_deep_is_a_case_error_naming_it(tmp_path):
    path = deep_file(tmp_path, "deep.toml", "case")
    with pytest.raises(CaseError, match="deep.toml: not valid TOML \\(nested too deeply"):
        load_case(path)


def test_a_file_that_is_not_utf8_is_an_error_naming_it(tmp_path, capsys):
    path = tmp_path / "latin1.toml"
    path.write_bytes('[case]\nname = "Bohrstrang für Prüfung"\n'.encode("latin-1"))
    with pytest.raises(CaseError, match="latin1.toml: not valid TOML \\(not UTF-8"):
        load_case(path)
    assert run_cli("simulate", path, "--no-progress") == 2
    err = capsys.readouterr().err
    assert str(path) in err and err.count("\n") == 1


@pytest.mark.parametrize("name, expected", [("../../x", "_.._x"), ("/etc/passwd", "_etc_passwd"), ("..", "case"),
                                            ("a/b", "a_b"), ("ok-name_1.2", "ok-name_1.2"), ("", "case")])
def test_the_default_output_directory_never_leaves_out(name, expected):
    d = default_out_dir(name)
    assert d == Path("out") / expected
    assert d.parent == Path("out") and ".." not in d.parts


def test_simulate_of_a_case_named_to_climb_out_writes_inside_out(examples_dir, tmp_path, monkeypatch):
    text = (examples_dir / "saldivar_mondie.toml").read_text()
    case = tmp_path / "work" / "climb.toml"
    case.parent.mkdir()
    case.write_text(text.replace('name = "saldivar_mondie"', 'name = "../../escaped"', 1))
    monkeypatch.chdir(case.parent)
    assert run_cli("simulate", case, "--t-end", 0.05, "--no-progress") == 0
    assert (case.parent / "out" / "_.._escaped" / "timeseries.csv").is_file()
    assert not (tmp_path / "escaped").exists() and not (tmp_path.parent / "escaped").exists()
