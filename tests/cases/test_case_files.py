"""Case files: loading, validation with named errors, and the TOML round trip."""

import dataclasses

import pytest

import drillstring as ds

FULL_CASE = """
[case]
name = "full"
source = "a test, with \\"quotes\\" and unicode: Mondié"
description = "every table"
t_end = 2.0
output_interval = 0.05
analysis_window = [1.0, 2.0]

[parameters]
"topdrive.mode" = 1
"bit.model" = 1
"solver.cell_length" = 50.0

[inputs]
"topdrive.speed_command" = { times = [0.0, 1.0], values = [0.0, 5.0] }
"bit.weight_on_bit" = 20000.0

[[sections]]
name = "pipe"
length = 800.0
outer_diameter = 0.127
inner_diameter = 0.10861

[[sections]]
name = "collars"
length = 150.0
outer_diameter = 0.1715
inner_diameter = 0.0714
density = 7900.0
shear_modulus = 80e9

[side_friction_profile]
depth = [0.0, 950.0]
static = [2.0, 4.0]
dynamic = [1.5, 3.0]

[output]
profile_times = [0.5, 1.5]
"""


def write(tmp_path, text, name="case.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_full_case_loads_into_typed_fields(tmp_path):
    case = ds.load_case(write(tmp_path, FULL_CASE))
    assert case.name == "full" and "Mondié" in case.source
    assert case.t_end == 2.0 and case.analysis_window == (1.0, 2.0)
    assert case.parameters == {"topdrive.mode": 1, "bit.model": 1, "solver.cell_length": 50.0}
    assert isinstance(case.parameters["topdrive.mode"], int)
    assert case.inputs["topdrive.speed_command"] == {"times": [0.0, 1.0], "values": [0.0, 5.0]}
    assert [s.name for s in case.sections] == ["pipe", "collars"]
    assert isinstance(case.sections[1], ds.Section) and case.sections[1].density == 7900.0
    assert case.sections[0].density is None  # falls back to material.density
    assert case.side_friction_profile["static"] == [2.0, 4.0]
    assert case.profile_times == [0.5, 1.5]


def test_round_trip_through_toml(tmp_path):
    case = ds.load_case(write(tmp_path, FULL_CASE))
    saved = case.save(tmp_path / "again.toml")
    again = ds.load_case(saved)
    assert again == case
    assert again.to_toml() == case.to_toml()


def test_examples_load_cite_sources_and_round_trip(example_cases, tmp_path):
    for path in example_cases:
        case = ds.load_case(path)
        assert case.name == path.stem, "case name should match its file name"
        assert len(case.source) > 40, f"{path.name} must cite where its numbers come from"
        assert ds.load_case(case.save(tmp_path / path.name)) == case


def test_case_runs_with_its_sections_and_profile(tmp_path):
    case = ds.load_case(write(tmp_path, FULL_CASE))
    res = case.run()
    assert [s["name"] for s in res.grid["sections"]] == ["pipe", "collars"]
    assert res.grid["depth"][-1] == pytest.approx(950.0)
    assert res.profiles.speed.shape[0] == 2
    assert res.time[-1] == pytest.approx(2.0)
    assert res["bit.weight_on_bit"][-1] == 20000.0


@pytest.mark.parametrize("edit, message", [
    (lambda t: t + "\n[outputs]\nx = 1\n", r"unknown table 'outputs'"),
    (lambda t: t.replace("t_end = 2.0", "t_end = 2.0\ncolour = 1"), r"unknown key 'case.colour'"),
    (lambda t: t.replace('"topdrive.mode" = 1', '"topdrive.moda" = 1'), r"topdrive\.moda.*topdrive\.mode"),
    (lambda t: t.replace('"topdrive.mode" = 1', '"topdrive.mode" = 7'), r"topdrive\.mode"),
    (lambda t: t.replace('"bit.weight_on_bit" = 20000.0', '"bit.weight_on_bit" = -1.0'), r"bit\.weight_on_bit"),
    (lambda t: t.replace('"bit.weight_on_bit" = 20000.0', '"bit.wob" = 1.0'), r"unknown input 'bit\.wob'"),
    (lambda t: t.replace("values = [0.0, 5.0]", "values = [0.0]"), r"topdrive\.speed_command"),
    (lambda t: t.replace("times = [0.0, 1.0]", "times = [1.0, 0.0]"), r"topdrive\.speed_command\.times"),
    (lambda t: t.replace("density = 7900.0", "colour = 1"), r"unknown key 'sections\[1\]\.colour'"),
    (lambda t: t.replace("inner_diameter = 0.0714", "inner_diameter = 0.2"), r"inner_diameter"),
    (lambda t: t.replace("static = [2.0, 4.0]", "static = [2.0]"), r"side_friction[._]profile"),
    (lambda t: t.replace("dynamic = [1.5, 3.0]", "dyn = [1.5, 3.0]"), r"side_friction_profile\.dyn"),
    (lambda t: t.replace("analysis_window = [1.0, 2.0]", "analysis_window = [1.0, 5.0]"), r"analysis_window"),
    (lambda t: t.replace("profile_times = [0.5, 1.5]", "profile_times = [0.5, 9.0]"), r"profile_times"),
    (lambda t: t.replace('name = "full"\n', ""), r"case\.name"),
    (lambda t: t.replace("t_end = 2.0", "t_end = -2.0"), r"t_end"),
    (lambda t: t.replace("[case]", "[case"), r"not valid TOML"),
])
def test_bad_case_files_name_file_and_key(tmp_path, edit, message):
    path = write(tmp_path, edit(FULL_CASE))
    with pytest.raises(ds.CaseError, match=message) as info:
        ds.load_case(path)
    assert str(path) in str(info.value)
    assert isinstance(info.value, ValueError)


def test_missing_file_is_a_case_error(tmp_path):
    with pytest.raises(ds.CaseError, match="no such case file"):
        ds.load_case(tmp_path / "nope.toml")


def test_overrides_set_parameters_and_constant_inputs(tmp_path):
    case = ds.load_case(write(tmp_path, FULL_CASE))
    changed = case.with_overrides({"bit.model": 0.0, "topdrive.speed_command": 3.0})
    assert changed.parameters["bit.model"] == 0 and isinstance(changed.parameters["bit.model"], int)
    assert changed.inputs["topdrive.speed_command"] == 3.0
    assert case.inputs["topdrive.speed_command"] != 3.0, "the original case is not modified"
    with pytest.raises(ValueError, match="bit.speed"):
        case.with_overrides({"bit.speed": 1.0})
    with pytest.raises(ValueError, match="pipe.length"):
        case.with_overrides({"pipe.length": -5.0})


def test_case_built_in_python_saves_and_loads(tmp_path):
    case = ds.Case(name="py", t_end=1.0, source="unit test", parameters={"topdrive.mode": 2},
                   inputs={"topdrive.speed_command": 4.0},
                   sections=[ds.Section("only", 500.0, 0.127, 0.10861, density=8000.0)])
    again = ds.load_case(case.save(tmp_path / "py.toml"))
    assert again == dataclasses.replace(case)
    assert again.sections[0].density == 8000.0
